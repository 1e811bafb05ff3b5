#include "io/assembly_cache.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "common/atomic_file.hpp"
#include "config/dem_params.hpp"
#include "io/run_file.hpp"

#ifndef TRIDEM_DATA_DIR
#define TRIDEM_DATA_DIR "data"
#endif

namespace tridem::app {

namespace fs = std::filesystem;

fs::path default_assembly_cache_dir() {
  if (const char* dir = std::getenv("TRIDEM_ASSEMBLY_CACHE"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return fs::path(xdg) / "tridem" / "assemblies";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".cache" / "tridem" / "assemblies";
  return fs::path(".tridem-cache") / "assemblies";
}

fs::path shipped_assembly_dir() {
  return fs::path(TRIDEM_DATA_DIR) / "assemblies";
}

std::string deposition_fingerprint() {
  // The deposition code itself can change (dem/src/assembly.cpp) while the Params stay the same;
  // a cache keyed by Params alone would then serve stale packings. A tiny deposition, run once
  // per process (milliseconds), fingerprints the algorithm: any change of its numbers changes
  // every cache key.
  static const std::string fingerprint = [] {
    dem::Params tiny;
    tiny.particles = 24;
    tiny.cover_thickness = 3.0;
    tiny.seed = 20030101;
    const dem::Assembly a = dem::build_assembly(tiny);
    std::string bytes(reinterpret_cast<const char*>(a.position.data()),
                      sizeof(double) * a.position.size());
    bytes.append(reinterpret_cast<const char*>(a.radius.data()), sizeof(double) * a.radius.size());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes)));
    return std::string(hex);
  }();
  return fingerprint;
}

std::string assembly_cache_key(const dem::Params& p) {
  return assembly_key_text(p) + " deposition=" + deposition_fingerprint();
}

std::string assembly_file_name(const dem::Params& p) {
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(fnv1a64(assembly_cache_key(p))));
  return "assembly-n" + std::to_string(p.particles) + "-seed" + std::to_string(p.seed) + "-" +
         hash + ".h5";
}

void store_assembly(const fs::path& path, const dem::Params& p, const dem::Assembly& a) {
  AtomicOutput(path, "--assembly-cache").write([&](const fs::path& temp) {
    write_assembly_file(temp, AssemblyFile{assembly_cache_key(p), a.position, a.radius, a.width,
                                           a.thickness, a.seed});
  });
}

namespace {

// The cached copy if it exists and was made for exactly these Params; a stale or damaged file is
// treated as absent (it is rebuilt and, in the writable cache, replaced).
bool try_load(const fs::path& path, const dem::Params& p, dem::Assembly& out) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  try {
    AssemblyFile f = read_assembly_file(path, "--assembly-cache");
    if (f.key != assembly_cache_key(p) || f.position.cols() != p.particles) return false;
    out.position = std::move(f.position);
    out.radius = std::move(f.radius);
    out.width = f.width;
    out.thickness = f.thickness;
    out.seed = f.seed;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

dem::Assembly load_or_build_assembly(const dem::Params& p, const AssemblyCacheOptions& options) {
  if (options.directory == "none") return dem::build_assembly(p);
  const fs::path cache_dir =
      options.directory.empty() ? default_assembly_cache_dir() : fs::path(options.directory);
  const std::string name = assembly_file_name(p);
  dem::Assembly a;
  if (try_load(cache_dir / name, p, a) || try_load(shipped_assembly_dir() / name, p, a)) return a;

  if (!options.quiet)
    std::cerr << "tridem: settling a new assembly (" << p.particles << " discs); cached as "
              << (cache_dir / name).string() << '\n';
  a = dem::build_assembly(p);
  try {
    std::error_code ec;
    fs::create_directories(cache_dir, ec);
    store_assembly(cache_dir / name, p, a);
  } catch (const std::exception& e) {
    if (!options.quiet) std::cerr << "tridem: note: assembly not cached: " << e.what() << '\n';
  }
  return a;
}

}  // namespace tridem::app
