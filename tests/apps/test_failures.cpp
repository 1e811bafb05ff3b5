// The machine failing under a run (issue 27; docs/simulate.md "Failures"): a full file system or
// a file size limit is exit 2 naming the file and the OS error, with nothing left under the final
// name and the previous checkpoint kept; SIGTERM and SIGINT during simulate checkpoint at the
// next step boundary and exit 143 and 130, and --resume gives the uninterrupted run's frames bit
// for bit; an address-space limit is exit 4 saying what ran out of memory.
#include <catch2/catch.hpp>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "failure_test_util.hpp"
#include "io/run_file.hpp"

namespace fs = std::filesystem;
using namespace failure_test;
using tridem_test::cache_dir;
using tridem_test::run_tridem;
using tridem_test::TempDir;

namespace {

// gcc names AddressSanitizer by a macro, clang 14 by __has_feature.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool address_sanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool address_sanitizer = true;
#else
constexpr bool address_sanitizer = false;
#endif
#else
constexpr bool address_sanitizer = false;
#endif

bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Every observer of two runs, bit for bit: frames (positions, velocities, bonds), windows,
// tip track, surfaces and the bonds' break steps.
void check_same_run(const fs::path& a_file, const fs::path& b_file) {
  const tridem::app::RunData a = tridem::app::read_run_file(a_file);
  const tridem::app::RunData b = tridem::app::read_run_file(b_file);
  CHECK(b.complete);
  REQUIRE(a.frames.size() == b.frames.size());
  for (const auto& [step, f] : a.frames) {
    CAPTURE(step);
    REQUIRE(b.frames.count(step) == 1);
    CHECK(same_bits(f.position, b.frames.at(step).position));
    CHECK(same_bits(f.velocity, b.frames.at(step).velocity));
    CHECK(f.bond_intact == b.frames.at(step).bond_intact);
    CHECK(a.surface.at(step).y == b.surface.at(step).y);
  }
  REQUIRE(a.displacement.size() == b.displacement.size());
  for (const auto& [w, d] : a.displacement) CHECK(same_bits(d, b.displacement.at(w)));
  CHECK(a.tip.step == b.tip.step);
  CHECK(a.tip.x == b.tip.x);
  CHECK(a.break_step == b.break_step);
}

// 1000 discs and 8 frames: a run file of ~420 kB, a checkpoint of 330-490 kB.
std::string big_run() {
  return "simulate --particles 1000 --cover-thickness 10 --steps 4000 --slip-per-step 5e-4 "
         "--frames 500,1000,1500,2000,2500,3000,3500,4000 -q --assembly-cache '" +
         cache_dir().string() + "'";
}

// 300 discs, 100000 steps (~0.5 s): long enough to be interrupted after its first checkpoint.
std::string long_run() {
  return "simulate --particles 300 --cover-thickness 10 --steps 100000 --slip-per-step 4e-5 "
         "--frames 25000,50000,75000,100000 --windows 20000_60000 --tip-every 1000 "
         "--checkpoint-every 10000 -q --assembly-cache '" +
         cache_dir().string() + "'";
}

bool starts_with(const std::string& text, const std::string& head) {
  return text.rfind(head, 0) == 0;
}

}  // namespace

TEST_CASE("a full file system: simulate and fit exit 2 naming the file, nothing left",
          "[apps][failures]") {
  TempDir dir("full-disk");
  REQUIRE(run_tridem(dir.path, big_run() + " -o warm.h5").status == 0);  // the assembly cached
  const SmallTmpfs full(dir.path / "full", "256k");
  if (!full.mounted()) {
    WARN(
        "skipped: cannot mount a 256 KiB tmpfs here (needs root with CAP_SYS_ADMIN); the "
        "file-size-limit test checks the same code paths");
    return;
  }
  // The run file (~420 kB) does not fit: HDF5 meets ENOSPC when it flushes.
  const Result sim = run_tridem(dir.path, big_run() + " -o full/r.h5");
  CHECK(sim.status == 2);
  CHECK(sim.err ==
        "tridem: error: cannot write full/r.h5: No space left on device (HDF5: cannot flush "
        "file)\n");
  CHECK(entries(dir.path / "full").empty());

  // A small run (~90 kB) fits; then the file system is filled to the last block.
  REQUIRE(run_tridem(dir.path, tridem_test::small_run() + " -q -o full/small.h5").status == 0);
  const std::string small = slurp(dir.path / "full/small.h5");
  full.fill();
  const std::vector<std::string> kept{"filler", "small.h5", "small.xdmf"};

  // Storing a fit in that run file (the default) is refused before the file is opened for
  // writing: a write refused half-way would leave it marked open, unreadable.
  const Result store =
      run_tridem(dir.path, "fit full/small.h5 --frame last --evaluations 100 --starts 1 --map 0");
  CHECK(store.status == 2);
  CHECK(starts_with(store.err,
                    "tridem: error: cannot write full/small.h5: No space left on "
                    "device (storing the fit needs "));
  CHECK(slurp(dir.path / "full/small.h5") == small);
  CHECK(run_tridem(dir.path, "plot full/small.h5 -o small.png").status == 0);
  CHECK(entries(dir.path / "full") == kept);

  // A fit's JSON and HDF5 records.
  for (const char* out : {"full/fit.json", "full/fit.h5"}) {
    const Result fit =
        run_tridem(dir.path, std::string("fit warm.h5 --frame last --evaluations 100 --starts 1 "
                                         "--map 0 --no-store -o ") +
                                 out);
    CAPTURE(out);
    INFO(fit.err);
    CHECK(fit.status == 2);
    CHECK(starts_with(
        fit.err, std::string("tridem: error: cannot write ") + out + ": No space left on device"));
    CHECK(entries(dir.path / "full") == kept);
  }
}

TEST_CASE("a file size limit: exit 2 naming the file, the previous checkpoint kept and resumable",
          "[apps][failures]") {
  TempDir dir("file-limit");
  REQUIRE(run_tridem(dir.path, big_run() + " -o whole.h5").status == 0);
  const std::string limit = "trap '' XFSZ; ulimit -f ";  // write() then fails with EFBIG

  // 200 KiB: the run file does not fit.
  fs::create_directories(dir.path / "a");
  const Result run = run_limited(dir.path, limit + "200", big_run() + " -o a/r.h5");
  CHECK(run.status == 2);
  CHECK(run.err ==
        "tridem: error: cannot write a/r.h5: File too large (HDF5: cannot flush file)\n");
  CHECK(entries(dir.path / "a").empty());

  // 400 KiB: the checkpoints of steps 1000 and 2000 fit (332 kB), a later one does not; the
  // last one written stays and resumes to the uninterrupted run.
  fs::create_directories(dir.path / "b");
  const Result ckpt =
      run_limited(dir.path, limit + "400", big_run() + " --checkpoint-every 1000 -o b/r.h5");
  CHECK(ckpt.status == 2);
  CHECK(starts_with(ckpt.err, "tridem: error: cannot write b/r.h5.ckpt: File too large"));
  CHECK(entries(dir.path / "b") == std::vector<std::string>{"r.h5.ckpt"});
  const Result resumed =
      run_tridem(dir.path, big_run() + " --checkpoint-every 1000 -o b/r.h5 --resume");
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  check_same_run(dir.path / "whole.h5", dir.path / "b/r.h5");

  // A fit stored in the run file (the default) is refused before the file is opened for
  // writing, and the run file stays as it was. 1 KiB, not 0: LLVM's OpenMP runtime (a clang
  // build) sizes a 1 KiB registration file in /dev/shm at start-up and, refused, crashes in its
  // own error message (libomp 14: "OMP: Error #179: Function Can't set size of SHM failed").
  const std::string before = slurp(dir.path / "whole.h5");
  const Result store = run_limited(
      dir.path, limit + "1", "fit whole.h5 --frame last --evaluations 100 --starts 1 --map 0");
  CHECK(store.status == 2);
  CHECK(starts_with(store.err,
                    "tridem: error: cannot write whole.h5: File too large (storing "
                    "the fit needs "));
  CHECK(slurp(dir.path / "whole.h5") == before);

  // 1 KiB, less than either record (JSON 1.4 kB, HDF5 8.4 kB): both are refused whole.
  for (const char* out : {"a/fit.json", "a/fit.h5"}) {
    const Result fit = run_limited(dir.path, limit + "1",
                                   std::string("fit whole.h5 --frame last --evaluations 100 "
                                               "--starts 1 --map 0 --no-store -o ") +
                                       out);
    CAPTURE(out);
    INFO(fit.err);
    CHECK(fit.status == 2);
    CHECK(starts_with(fit.err,
                      std::string("tridem: error: cannot write ") + out + ": File too large"));
    CHECK(entries(dir.path / "a").empty());
  }
}

TEST_CASE("SIGTERM and SIGINT during simulate: a checkpoint, exit 143 and 130, then --resume",
          "[apps][failures][signals]") {
  TempDir dir("signals");
  REQUIRE(run_tridem(dir.path, long_run() + " -o whole.h5").status == 0);
  for (const int signal : {SIGTERM, SIGINT}) {
    const std::string name = signal == SIGTERM ? "SIGTERM" : "SIGINT";
    CAPTURE(name);
    const fs::path sub = dir.path / name;
    fs::create_directories(sub);
    const pid_t pid = start_tridem(sub, long_run() + " -o r.h5");
    // The first periodic checkpoint (step 10000) says the step loop runs.
    REQUIRE(wait_for(sub / "r.h5.ckpt", 30));
    ::kill(pid, signal);
    const Exit e = wait_tridem(pid, sub);
    INFO(e.err);
    REQUIRE(e.exited);  // returned from main, not killed
    CHECK(e.status == 128 + signal);
    const std::string head = "tridem: interrupted by " + name + " at step ";
    REQUIRE(starts_with(e.err, head));
    const long step = std::stol(e.err.substr(head.size()));
    CHECK(step > 10000);
    CHECK(step < 100000);
    CHECK(e.err.substr(e.err.find(" of 100000")) ==
          " of 100000; wrote the checkpoint r.h5.ckpt (no run file); the same command with "
          "--resume goes on\n");
    CHECK(entries(sub) == std::vector<std::string>{"r.h5.ckpt"});
    const Result resumed = run_tridem(sub, long_run() + " -o r.h5 --resume");
    INFO(resumed.err);
    REQUIRE(resumed.status == 0);
    check_same_run(dir.path / "whole.h5", sub / "r.h5");
  }
}

TEST_CASE("an address-space limit: simulate and fit exit 4 saying what ran out of memory",
          "[apps][failures][memory]") {
  if (address_sanitizer) {
    WARN("skipped: AddressSanitizer reserves terabytes of address space, so no ulimit -v applies");
    return;
  }
  TempDir dir("memory");
  REQUIRE(run_tridem(dir.path, big_run() + " -o run.h5").status == 0);
  // 5 million discs need ~1 GB; 150 MB is refused at the first arrays (measured: 0.25 s).
  const Result sim = run_limited(dir.path, "ulimit -v 150000",
                                 "simulate --particles 5000000 --steps 4000 -q "
                                 "--assembly-cache none -o big.h5");
  CHECK(sim.status == 4);
  CHECK(sim.err ==
        "tridem: error: out of memory while loading or building the assembly (5000000 discs) (a "
        "larger address-space limit, ulimit -v, or a smaller model)\n");
  CHECK_FALSE(fs::exists(dir.path / "big.h5"));
  // 66 MB: tridem loads (~64 MB of libraries), the fit's input does not fit (measured: fits
  // need 68.2 MB on this model, a 300-disc simulate 69.2 MB).
  const Result fit = run_limited(dir.path, "ulimit -v 66000",
                                 "fit run.h5 --frame last --evaluations 100 --starts 1 --map 0 "
                                 "--no-store -o fit.json");
  CHECK(fit.status == 4);
  CHECK(starts_with(fit.err, "tridem: error: out of memory while "));
  CHECK_FALSE(fs::exists(dir.path / "fit.json"));
}
