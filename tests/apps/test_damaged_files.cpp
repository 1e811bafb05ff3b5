// Damaged run files (issue 12 part 2): one byte flipped at offsets spread over a run file and a
// checkpoint. Every reader must either refuse the file (exit 2 at the CLI, InputError in the
// library, naming the damaged dataset where HDF5 says which one) or give back exactly the numbers
// that were written: nothing is fitted, drawn or resumed from altered data.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem::app::InputError;
using tridem::app::RunData;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

// A small run that breaks bonds, with a checkpoint kept beside it.
const std::string kSmallRun =
    "simulate --particles 300 --cover-thickness 10 --steps 4000 --slip-per-step 1e-3 "
    "--frames 1000,2000,4000 --windows 1000_2000 --tip-every 250 --checkpoint-every 2000 "
    "--keep-checkpoint -q";

template <class T>
void append(std::string& out, const T* data, std::size_t n) {
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
}
template <class Vector>
void append(std::string& out, const Vector& v) {
  append(out, v.data(), static_cast<std::size_t>(v.size()));
}

// Every number a reader of `d` could use, as one byte string (two runs hold the same numbers
// exactly when these strings are equal).
std::string numbers_of(const RunData& d) {
  std::string out;
  const double scalars[] = {
      d.fault_dip_deg, d.breaking_strain, d.slip_per_step, d.tip_x,
      d.tip_y,         d.basement_top_y,  d.width,         d.mean_bonds_per_particle};
  append(out, scalars, std::size(scalars));
  const std::int64_t counts[] = {d.particles, d.steps, static_cast<std::int64_t>(d.seed),
                                 d.complete};
  append(out, counts, std::size(counts));
  for (const auto* v : {&d.radius, &d.mass}) append(out, *v);
  append(out, d.kind);
  append(out, d.bed);
  append(out, d.initial_position);
  append(out, d.bond_i);
  append(out, d.bond_j);
  append(out, d.rest_length);
  append(out, d.break_step);
  for (const auto& [step, f] : d.frames) {
    const double head[] = {static_cast<double>(step), f.slip, f.time,
                           static_cast<double>(f.broken_bonds)};
    append(out, head, std::size(head));
    for (const auto* m : {&f.position, &f.velocity, &f.hanging_wall_outline, &f.footwall_outline})
      append(out, *m);
    append(out, f.bond_intact);
  }
  for (const auto& [window, xy] : d.displacement) {
    const long ab[] = {window.first, window.second};
    append(out, ab, 2);
    append(out, xy);
  }
  for (const auto* v : {&d.tip.slip, &d.tip.x, &d.tip.y}) append(out, *v);
  append(out, d.tip.step);
  for (const auto& [step, s] : d.surface) {
    append(out, &step, 1);
    append(out, s.x);
    append(out, s.y);
    append(out, &s.forelimb_dip_deg, 1);
  }
  return out;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// The byte offsets to damage: every byte of the first 4 KiB (superblock, root object header and
// the first metadata) in steps of 5, then about 600 offsets spread evenly over the rest.
std::vector<std::size_t> damage_offsets(std::size_t size) {
  std::vector<std::size_t> at;
  const std::size_t head = std::min<std::size_t>(size, 4096);
  for (std::size_t k = 0; k < head; k += 5) at.push_back(k);
  const std::size_t stride = std::max<std::size_t>(1, (size - head) / 600);
  for (std::size_t k = head + stride / 2; k < size; k += stride) at.push_back(k);
  return at;
}

struct Outcome {
  int refused_damaged = 0;  // "damaged file: <object>: checksum mismatch | file truncated"
  int refused_other = 0;    // not HDF5 any more, or not the layout
  int same_numbers = 0;     // unused bytes, padding, or text (config) that is not a number
  int altered = 0;          // numbers different from those written: must stay 0
  std::map<std::string, std::size_t> damaged_objects;  // the first offset that damaged each
  std::vector<std::size_t> altered_at;
};

template <class Read>
Outcome damage_everywhere(const fs::path& good, const fs::path& scratch,
                          const std::string& reference, Read read) {
  const std::string bytes = slurp(good);
  Outcome o;
  for (std::size_t at : damage_offsets(bytes.size())) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    write_bytes(scratch, bad);
    try {
      if (read(scratch) == reference) {
        ++o.same_numbers;
      } else {
        ++o.altered;
        o.altered_at.push_back(at);
      }
    } catch (const InputError& e) {
      const std::string what = e.what();
      const auto d = what.find("damaged file: ");
      if (d == std::string::npos) {
        ++o.refused_other;
      } else {
        ++o.refused_damaged;
        const std::string object = what.substr(d + 14, what.find(": ", d + 14) - d - 14);
        o.damaged_objects.emplace(object, at);
      }
    }
  }
  return o;
}

void report(const std::string& what, const Outcome& o) {
  std::cout << what << ": " << o.refused_damaged << " refused as damaged, " << o.refused_other
            << " refused otherwise (not HDF5, not the layout), " << o.same_numbers
            << " read back the same numbers, " << o.altered << " altered; damaged objects named:";
  for (const auto& [object, at] : o.damaged_objects) std::cout << ' ' << object;
  std::cout << '\n';
}

}  // namespace

TEST_CASE("a run file or checkpoint damaged at ~1400 offsets is refused or reads the same numbers",
          "[apps][damage]") {
  TempDir dir("damage"), cache("damage-cache");
  const std::string small_run = kSmallRun + " --assembly-cache '" + cache.path.string() + "'";
  const Result made = run_tridem(dir.path, small_run + " -o run.h5");
  INFO(made.err);
  REQUIRE(made.status == 0);
  const fs::path bad = dir.path / "bad.h5";

  SECTION("run file: the library reader") {
    const Outcome o = damage_everywhere(
        dir.path / "run.h5", bad, numbers_of(tridem::app::read_run_file(dir.path / "run.h5")),
        [](const fs::path& p) { return numbers_of(tridem::app::read_run_file(p)); });
    report("run file", o);
    INFO("altered numbers read after damage at offsets " << Catch::Detail::stringify(o.altered_at));
    CHECK(o.altered == 0);
    CHECK(o.refused_damaged > o.same_numbers);  // most damage lands in checksummed data
    // Damage inside a dataset is named by the dataset's path; fit and plot refuse it (exit 2).
    REQUIRE(o.damaged_objects.count("/frames/4000/position") == 1);
    std::string bytes = slurp(dir.path / "run.h5");
    const std::size_t at = o.damaged_objects.at("/frames/4000/position");
    bytes[at] = static_cast<char>(bytes[at] ^ 0x5a);
    write_bytes(bad, bytes);
    for (const std::string& command :
         {std::string("fit bad.h5 --frame last --no-store -o fit.json"),
          std::string("plot bad.h5 --frame last -o frame.png")}) {
      const Result r = run_tridem(dir.path, command);
      INFO(command << "\n" << r.err);
      CHECK(r.status == 2);
      CHECK(r.err.find("damaged file: /frames/4000/position: checksum mismatch") !=
            std::string::npos);
      CHECK_FALSE(fs::exists(dir.path / "fit.json"));
      CHECK_FALSE(fs::exists(dir.path / "frame.png"));
    }
  }

  SECTION("checkpoint: the library reader and simulate --resume") {
    const fs::path ckpt = dir.path / "run.h5.ckpt";
    REQUIRE(fs::exists(ckpt));
    const std::uint64_t hash =
        tridem::app::h5::File(ckpt.string(), tridem::app::h5::File::Mode::read)
            .open_group("checkpoint")
            .attr_uint64("config_hash");
    auto read = [hash](const fs::path& p) {
      const tridem::app::Checkpoint c = tridem::app::read_checkpoint(p, hash, "--resume");
      return numbers_of(c.data) + c.state + std::to_string(c.step);
    };
    const Outcome o = damage_everywhere(ckpt, bad, read(ckpt), read);
    report("checkpoint", o);
    INFO("altered numbers read after damage at offsets " << Catch::Detail::stringify(o.altered_at));
    CHECK(o.altered == 0);
    REQUIRE(o.damaged_objects.count("/checkpoint/state") == 1);
    std::string bytes = slurp(ckpt);
    const std::size_t at = o.damaged_objects.at("/checkpoint/state");
    bytes[at] = static_cast<char>(bytes[at] ^ 0x5a);
    write_bytes(ckpt, bytes);
    fs::remove(dir.path / "run.h5");
    const Result r = run_tridem(dir.path, small_run + " -o run.h5 --resume");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(
        r.err.find("--resume = run.h5.ckpt: damaged file: /checkpoint/state: checksum mismatch") !=
        std::string::npos);
    CHECK_FALSE(fs::exists(dir.path / "run.h5"));
  }
}
