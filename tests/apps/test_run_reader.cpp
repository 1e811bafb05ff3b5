// The lazy run-file reader (apps/io/run_reader, docs/run-file.md "Reading a run file"): the header
// and every frame's attributes without the frames' arrays, the arrays on demand and only those
// asked for; damage in a frame found when that frame is read; a frame's missing dataset found
// when the file is opened. And the fit record stored into a run file in place (docs/fit.md
// "Output"): no copy, and a store stopped half way leaves no half-written /fit/<name>.
#include <hdf5.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "io/fit_record.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "io/run_reader.hpp"
#include "simulate_test_util.hpp"

namespace fs = std::filesystem;
using tridem::app::FrameParts;
using tridem::app::RunData;
using tridem::app::RunReader;
using tridem_test::Result;
using tridem_test::run_tridem;
using tridem_test::slurp;
using tridem_test::TempDir;

namespace {

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A run with frames 1000, 3000, 4000 and windows 500_2500, 3000_4000.
fs::path make_run(const TempDir& dir) {
  const Result made = run_tridem(dir.path, tridem_test::small_run() + " -q -o run.h5");
  INFO(made.err);
  REQUIRE(made.status == 0);
  return dir.path / "run.h5";
}

// Everything of a run's frames and windows that a reader can use, as one comparable string.
std::string frames_of(const RunData& d) {
  std::ostringstream out;
  out.precision(17);
  for (const auto& [step, f] : d.frames) {
    out << step << ' ' << f.slip << ' ' << f.time << ' ' << f.broken_bonds << '\n'
        << f.position << '\n'
        << f.velocity << '\n'
        << f.hanging_wall_outline << '\n'
        << f.footwall_outline << '\n';
    for (std::uint8_t b : f.bond_intact) out << int(b);
    out << '\n';
  }
  for (const auto& [w, xy] : d.displacement)
    out << w.first << '_' << w.second << '\n' << xy << '\n';
  return out.str();
}

std::string header_of(const RunData& d) {
  RunData h = d;
  h.frames.clear();
  h.displacement.clear();
  std::ostringstream out;
  out.precision(17);
  out << h.version << '|' << h.config << '|' << h.units << '|' << h.particles << '|' << h.steps
      << '|' << h.radius.transpose() << '|' << h.initial_position << '|';
  for (double r : h.rest_length) out << r << ',';
  for (std::int64_t s : h.break_step) out << s << ',';
  for (double x : h.tip.x) out << x << ',';
  for (const auto& [step, s] : h.surface) out << step << ':' << s.forelimb_dip_deg << ',';
  return out.str();
}

ino_t inode_of(const fs::path& p) {
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  return st.st_ino;
}

}  // namespace

TEST_CASE("run reader: header and frame attributes at open, each frame's arrays on demand",
          "[apps][run_reader]") {
  TempDir dir("run-reader");
  const fs::path run = make_run(dir);
  const RunData full = tridem::app::read_run_file(run);
  const RunReader reader(run);

  CHECK(reader.header().frames.empty());
  CHECK(reader.header().displacement.empty());
  CHECK(header_of(reader.header()) == header_of(full));
  CHECK(reader.frame_steps() == std::vector<long>{1000, 3000, 4000});
  CHECK(reader.frame_list() == "1000, 3000, 4000");
  for (const auto& [step, info] : reader.frames()) {
    CHECK(info.slip == full.frames.at(step).slip);
    CHECK(info.time == full.frames.at(step).time);
    CHECK(info.broken_bonds == full.frames.at(step).broken_bonds);
  }
  CHECK(reader.windows() == std::vector<tridem::app::Window>{{500, 2500}, {3000, 4000}});

  // Only the parts asked for.
  const tridem::app::RunFrame positions = reader.frame(3000, tridem::app::kPositionsOnly);
  CHECK(positions.position == full.frames.at(3000).position);
  CHECK(positions.slip == full.frames.at(3000).slip);
  CHECK(positions.velocity.size() == 0);
  CHECK(positions.bond_intact.empty());
  CHECK(positions.footwall_outline.size() == 0);
  const tridem::app::RunFrame drawn = reader.frame(4000, tridem::app::kDrawnFrameParts);
  CHECK(drawn.velocity.size() == 0);
  CHECK(drawn.bond_intact == full.frames.at(4000).bond_intact);
  CHECK(drawn.hanging_wall_outline == full.frames.at(4000).hanging_wall_outline);
  CHECK(reader.window({500, 2500}) == full.displacement.at({500, 2500}));

  // load: the header with the frames and windows asked for, nothing else.
  const RunData one = reader.load({4000}, tridem::app::kAllFrameParts, {{3000, 4000}});
  REQUIRE(one.frames.size() == 1);
  CHECK(one.frames.at(4000).velocity == full.frames.at(4000).velocity);
  REQUIRE(one.displacement.size() == 1);
  CHECK(header_of(one) == header_of(full));
  CHECK(frames_of(reader.load_all()) == frames_of(full));

  CHECK(reader.resolve_frame("last") == 4000);
  CHECK(reader.resolve_frame("1000") == 1000);
  CHECK_THROWS_WITH(
      reader.resolve_frame("1500"),
      "--frame = 1500: must be a stored frame step or last; stored: 1000, 3000, 4000");
  CHECK_THROWS_AS(reader.frame(1500), tridem::app::InputError);
  CHECK_THROWS_AS(reader.window({1, 2}), tridem::app::InputError);
}

TEST_CASE("run reader: damage in a frame's data is found when that frame is read",
          "[apps][run_reader][damage]") {
  TempDir dir("run-reader-damage");
  const fs::path run = make_run(dir), bad = dir.path / "bad.h5";
  const RunData full = tridem::app::read_run_file(run);
  const std::string bytes = slurp(run);
  // An offset inside frame 1000's position data (not its metadata, which the reader checks when
  // it opens the file): the reader opens, and reading those positions fails.
  std::size_t at = 0;
  for (std::size_t k = 4096; k < bytes.size() && at == 0; k += 61) {
    std::string damaged = bytes;
    damaged[k] = static_cast<char>(damaged[k] ^ 0x5a);
    write_bytes(bad, damaged);
    std::optional<RunReader> opened;
    try {
      opened.emplace(bad);
    } catch (const tridem::app::InputError&) {
      continue;  // metadata
    }
    try {
      (void)opened->frame(1000, tridem::app::kPositionsOnly);
    } catch (const tridem::app::InputError& e) {
      const std::string what = e.what();
      if (what.find("damaged file: /frames/1000/position: checksum mismatch") != std::string::npos)
        at = k;
    }
  }
  REQUIRE(at != 0);
  std::string damaged = bytes;
  damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
  write_bytes(bad, damaged);

  const RunReader reader(bad, "input");  // opens: the header and the structure are intact
  CHECK(reader.frame(4000).position == full.frames.at(4000).position);
  CHECK(reader.frame(1000, FrameParts{false, true, true, true}).velocity ==
        full.frames.at(1000).velocity);
  CHECK_THROWS_WITH(
      reader.frame(1000, tridem::app::kPositionsOnly),
      "input = " + bad.string() + ": damaged file: /frames/1000/position: checksum mismatch");
  // The CLI: a plot of frame 4000 draws, one of frame 1000 refuses (exit 2, nothing written).
  CHECK(run_tridem(dir.path, "plot bad.h5 --frame 4000 -o a.png").status == 0);
  const Result refused = run_tridem(dir.path, "plot bad.h5 --frame 1000 -o b.png");
  CHECK(refused.status == 2);
  CHECK(refused.err.find("damaged file: /frames/1000/position: checksum mismatch") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir.path / "b.png"));
}

TEST_CASE("run reader: a frame's missing or misshapen dataset refuses the file at open",
          "[apps][run_reader]") {
  TempDir dir("run-reader-layout");
  const fs::path run = make_run(dir);
  {
    tridem::app::h5::File f(run.string(), tridem::app::h5::File::Mode::read_write);
    f.open_group("frames/3000").remove("bond_intact");
    f.open_group("frames/1000").remove("velocity");
    f.open_group("frames/1000").write("velocity", Eigen::Matrix2Xd::Zero(2, 3).eval());
  }
  CHECK_THROWS_WITH(RunReader(run, "RUN"),
                    "RUN = " + run.string() +
                        ": not a tridem run file: dataset /frames/1000/velocity has 3 rows, "
                        "expected 300");
  {
    tridem::app::h5::File f(run.string(), tridem::app::h5::File::Mode::read_write);
    f.open_group("frames/1000").remove("velocity");
    f.open_group("frames/1000").write("velocity", Eigen::Matrix2Xd::Zero(2, 300).eval());
  }
  CHECK_THROWS_WITH(RunReader(run, "RUN"),
                    Catch::Contains("dataset /frames/3000/bond_intact is missing"));
}

TEST_CASE("fit stores its record into the run file in place: no copy, never half written",
          "[apps][run_reader][fit]") {
  TempDir dir("run-reader-store");
  const fs::path run = make_run(dir);
  const RunData before = tridem::app::read_run_file(run);
  const ino_t inode = inode_of(run);
  const std::string fit = "fit run.h5 --frame last --evaluations 50 --starts 1 --map 0";
  const Result first = run_tridem(dir.path, fit + " --json");
  INFO(first.err);
  REQUIRE(first.status == 0);
  CHECK(inode_of(run) == inode);  // the same file, written in place
  const auto stored = tridem::app::read_frame_fit(run, 4000);
  REQUIRE(stored.has_value());
  CHECK(tridem::app::h5::File(run.string(), tridem::app::h5::File::Mode::read)
            .open_group("fit")
            .children() == std::vector<std::string>{"4000"});
  const RunData after = tridem::app::read_run_file(run);
  CHECK(header_of(after) == header_of(before));
  CHECK(frames_of(after) == frames_of(before));

  {  // held open elsewhere (HDF5 locks it): refused before the fit, nothing changed
    const tridem::app::h5::File held(run.string(), tridem::app::h5::File::Mode::read);
    const Result locked = run_tridem(dir.path, fit);
    CHECK(locked.status == 2);
    CHECK(locked.err.find("RUN = run.h5: another program holds the file open (HDF5 file lock), "
                          "and the fit is stored in it") != std::string::npos);
    CHECK(run_tridem(dir.path, fit + " --no-store").status == 0);
  }

  // A store stopped between writing the record and renaming it (a crash, here _exit in a child):
  // the old record stays under the final name, the new one only under its staging name, and
  // HDF5's "open for writing" mark stays in the file until cleared.
  tridem::app::FitRecord changed = *stored;
  changed.rms = 123.0;
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    tridem::app::store_fit_in_run_file(run, "4000", changed, [] { ::_exit(0); });
    ::_exit(1);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK_THROWS_WITH(RunReader(run, "RUN"), Catch::Contains("marks the file as open for writing"));
  const Result marked = run_tridem(dir.path, "plot run.h5 -o frame.png");
  CHECK(marked.status == 2);
  CHECK(marked.err.find("h5clear -s") != std::string::npos);
  {  // what `h5clear -s run.h5` does
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    hbool_t clear = 1;
    REQUIRE(H5Pset(fapl, "clear_status_flags", &clear) >= 0);
    const hid_t f = H5Fopen(run.c_str(), H5F_ACC_RDWR, fapl);
    REQUIRE(f >= 0);
    H5Fclose(f);
    H5Pclose(fapl);
  }
  CHECK(frames_of(tridem::app::read_run_file(run)) == frames_of(before));
  CHECK(tridem::app::read_frame_fit(run, 4000)->rms == stored->rms);
  CHECK(tridem::app::h5::File(run.string(), tridem::app::h5::File::Mode::read)
            .open_group("fit")
            .children() == std::vector<std::string>{".incomplete-4000", "4000"});

  // The next store replaces the record and removes the staging leftover.
  tridem::app::store_fit_in_run_file(run, "4000", changed);
  CHECK(tridem::app::read_frame_fit(run, 4000)->rms == 123.0);
  CHECK(tridem::app::h5::File(run.string(), tridem::app::h5::File::Mode::read)
            .open_group("fit")
            .children() == std::vector<std::string>{"4000"});
  CHECK(frames_of(tridem::app::read_run_file(run)) == frames_of(before));
  CHECK(inode_of(run) == inode);
}
