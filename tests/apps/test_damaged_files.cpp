// Damaged files (issue 12 part 2; issue 25: no global heap, every byte under a checksum): one byte
// flipped at offsets spread over a run file and a checkpoint, and at every byte of a small file of
// the HDF5 layer. Every reader must either refuse the file (exit 2 at the CLI, InputError in the
// library, h5::Error in the layer, naming the damaged dataset where HDF5 says which one) or give
// back exactly the numbers and the text that were written: nothing is fitted, drawn or resumed
// from altered data, and nothing crashes.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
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

// Every number and string a reader of `d` could use, as one byte string (two runs hold the same
// content exactly when these strings are equal). The strings are in the object headers, under
// the metadata checksums: damage to them is refused like damage to a number.
std::string content_of(const RunData& d) {
  std::string out;
  for (const std::string* text : {&d.version, &d.config, &d.units}) out += *text + '\0';
  out += d.sense == tridem::dem::Sense::normal ? "normal" : "reverse";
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
  int same_content = 0;     // unused bytes, padding
  int altered = 0;          // numbers or text different from those written: must stay 0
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
        ++o.same_content;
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
            << " refused otherwise (not HDF5, not the layout), " << o.same_content
            << " read back the same content, " << o.altered << " altered; damaged objects named:";
  for (const auto& [object, at] : o.damaged_objects) std::cout << ' ' << object;
  std::cout << '\n';
}

}  // namespace

TEST_CASE("a run file or checkpoint damaged at ~1400 offsets is refused or reads the same content",
          "[apps][damage]") {
  TempDir dir("damage"), cache("damage-cache");
  const std::string small_run = kSmallRun + " --assembly-cache '" + cache.path.string() + "'";
  const Result made = run_tridem(dir.path, small_run + " -o run.h5");
  INFO(made.err);
  REQUIRE(made.status == 0);
  const fs::path bad = dir.path / "bad.h5";

  SECTION("run file: the library reader") {
    const Outcome o = damage_everywhere(
        dir.path / "run.h5", bad, content_of(tridem::app::read_run_file(dir.path / "run.h5")),
        [](const fs::path& p) { return content_of(tridem::app::read_run_file(p)); });
    report("run file", o);
    INFO("altered numbers read after damage at offsets " << Catch::Detail::stringify(o.altered_at));
    CHECK(o.altered == 0);
    CHECK(o.refused_damaged > o.same_content);  // most damage lands in checksummed data
    // The resolved config is text in the root's object header: a flipped byte in it fails the
    // header's checksum (a variable-length string in the global heap would have no checksum).
    std::string bytes = slurp(dir.path / "run.h5");
    REQUIRE(bytes.find("GCOL") == std::string::npos);  // no global heap collection
    const std::size_t text = bytes.find("# tridem simulate: resolved configuration");
    REQUIRE(text != std::string::npos);
    for (std::size_t at : {text + 3, text + 200}) {
      std::string damaged = bytes;
      damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
      write_bytes(bad, damaged);
      CHECK_THROWS_WITH(tridem::app::read_run_file(bad),
                        Catch::Contains("damaged file: ") && Catch::Contains("checksum mismatch"));
    }
    // Damage inside a dataset is named by the dataset's path; fit and plot refuse it (exit 2).
    REQUIRE(o.damaged_objects.count("/frames/4000/position") == 1);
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
      return content_of(c.data) + c.state + std::to_string(c.step);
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

namespace {

namespace h5 = tridem::app::h5;

// A small file of the HDF5 layer with every kind of object tridem writes: string attributes (a
// config-like text among them), numbers, 1-D and N x 2 datasets, nested groups.
void write_small_file(const fs::path& path) {
  h5::File f(path.string(), h5::File::Mode::truncate, h5::Times::omitted);
  f.set_attr("version", "tridem-run 1");
  f.set_attr("config", "# tridem simulate: resolved configuration\nparticles = 300\nseed = 1\n");
  f.set_attr("complete", std::int32_t{1});
  f.set_attr("width", 73.5);
  f.write("radius", std::vector<double>{0.5, 0.45, 0.55, 0.5});
  h5::Group frame = f.create_group("frames/1000");
  frame.set_attr("slip", 1.25);
  frame.set_attr("step", std::int64_t{1000});
  Eigen::Matrix2Xd xy(2, 4);
  xy << 1, 2, 3, 4, 5, 6, 7, 8;
  frame.write("position", xy);
  frame.write("bond_intact", std::vector<std::uint8_t>{1, 0, 1});
  f.create_group("fit/1000").set_attr("mode", "pairs");
  f.flush();
}

// Everything in it, read through the layer, as one string.
std::string read_small_file(const fs::path& path) {
  const h5::File f(path.string(), h5::File::Mode::read);
  std::ostringstream out;
  out.precision(17);
  out << f.attr_string("version") << '|' << f.attr_string("config") << '|'
      << f.attr_int32("complete") << '|' << f.attr_double("width") << '|';
  for (double r : f.read_doubles("radius")) out << r << ',';
  const h5::Group frame = f.open_group("frames/1000");
  out << '|' << frame.attr_double("slip") << '|' << frame.attr_int64("step") << '|'
      << frame.read_points("position") << '|';
  for (std::uint8_t b : frame.read_uint8("bond_intact")) out << int(b);
  out << '|' << f.open_group("fit/1000").attr_string("mode");
  for (const std::string& name : f.children()) out << '|' << name;
  return out.str();
}

}  // namespace

TEST_CASE("hdf5: a small file damaged at every byte is refused with a message or reads the same",
          "[apps][damage][hdf5]") {
  TempDir dir("damage-every-byte");
  const fs::path good = dir.path / "small.h5", bad = dir.path / "bad.h5";
  write_small_file(good);
  const std::string reference = read_small_file(good);
  const std::string bytes = slurp(good);
  REQUIRE(bytes.find("GCOL") == std::string::npos);
  int refused = 0, same = 0, altered = 0;
  std::vector<std::size_t> altered_at;
  std::map<std::string, int> causes;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
    write_bytes(bad, damaged);
    try {
      if (read_small_file(bad) == reference) {
        ++same;
      } else {
        ++altered;
        altered_at.push_back(at);
      }
    } catch (const h5::Error& e) {
      ++refused;
      CHECK_FALSE(std::string(e.what()).empty());
      ++causes[e.damaged() ? e.cause : std::string("not damage: ") + e.cause];
    }
  }
  std::cout << "small file of " << bytes.size() << " bytes damaged at every byte: " << refused
            << " refused (";
  for (const auto& [cause, n] : causes) std::cout << n << " " << cause << "; ";
  std::cout << "), " << same << " read back the same, " << altered << " altered\n";
  INFO("altered content read after damage at offsets " << Catch::Detail::stringify(altered_at));
  CHECK(altered == 0);
  CHECK(refused > 3 * same);  // nearly every byte is under a checksum
  CHECK(causes[h5::kDamagedChecksum] > refused / 2);
}
