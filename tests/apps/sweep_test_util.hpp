#pragma once
// Helpers of the sweep tests (test_sweep*.cpp): tiny cases that break bonds within a few thousand
// steps, and reading the tables back.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "simulate_test_util.hpp"

namespace sweep_test {

namespace fs = std::filesystem;
using tridem_test::TempDir;

inline const fs::path& cache_dir() {
  static const TempDir dir("sweep-assembly-cache");
  return dir.path;
}

// Tiny cases that break bonds within a few thousand steps: ~0.2 s of DEM each.
inline std::string tiny_settings() {
  return "--set particles=300 --set cover-thickness=10 --set steps=4000 --set slip-per-step=1e-3 "
         "--set 'frames=[1000,2000,4000]' --set 'windows=[\"1000_2000\"]' --set tip-every=250 "
         "--set 'assembly-cache=\"" +
         cache_dir().string() + "\"'";
}

inline std::string tiny_sweep(const fs::path& out) {
  // Fits cut down to what a test needs (the fit library's own tests check its accuracy).
  return "sweep --breaking-strain 0.02,0.1 --dip 45 " + tiny_settings() +
         " --fit-arg=--evaluations=200 --fit-arg=--starts=1 --fit-arg=--map=0 --jobs 2 --quiet -o "
         "'" +
         out.string() + "'";
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.push_back(cur), cur.clear();
    else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

inline std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  FAIL("no column " << name);
  return 0;
}

inline long count_occurrences(const std::string& text, const std::string& what) {
  long n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace sweep_test
