#include "study/runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "common/errors.hpp"
#include "common/format.hpp"
#include "common/signals.hpp"
#include "io/hdf5.hpp"
#include "io/run_file.hpp"
#include "study/estimators.hpp"
#include "study/measure.hpp"

extern char** environ;

namespace tridem::app::study {

namespace fs = std::filesystem;

namespace {

// HDF5 (Debian's serial build) is not thread-safe: every HDF5 call of the runner's worker
// threads goes through one mutex owned by the run.
struct Shared {
  std::mutex hdf5;
  std::mutex log;
};

// Exit status of a child: its exit code, or 128 + signal number if it was killed. A SIGINT or
// SIGTERM the sweep receives (common/signals.hpp) is passed on to the child once (a simulate
// checkpoints and exits 130 or 143; a fit stops), whether or not it had it from the terminal or
// `timeout` already: a second one changes nothing there.
int wait_child(pid_t pid) {
  int status = 0;
  bool passed_on = false;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return 127;
    if (const int signal = stop_signal(); signal != 0 && !passed_on) {
      ::kill(pid, signal);
      passed_on = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

// The temporaries (common/atomic_file.hpp: ".<name>.tmp.<pid>") a child killed by a signal left
// in `dir`: it had no chance to remove them.
void remove_temporaries(const fs::path& dir, pid_t pid) {
  const std::string tail = ".tmp." + std::to_string(pid);
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > tail.size() && name.front() == '.' && name.ends_with(tail))
      fs::remove(e.path(), ec);
  }
}

// The last line the child wrote to the case's log, "" if none.
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string last;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) last = line;
  return last;
}

// Runs `argv` with stdin from /dev/null and stdout + stderr appended to `log`. `lock_fd` is
// passed down as fd 3 so the case's lock stays held as long as the child lives (a sweep killed
// hard leaves its children running; a new sweep must not start the same case beside them).
int run_child(const std::vector<std::string>& argv, const fs::path& log, int lock_fd) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  if (lock_fd >= 0) posix_spawn_file_actions_adddup2(&actions, lock_fd, 3);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return 127;
  const int status = wait_child(pid);
  if (status > 128) remove_temporaries(log.parent_path(), pid);
  return status;
}

void append_log(const fs::path& log, const std::string& line) {
  if (std::FILE* f = std::fopen(log.c_str(), "a")) {
    std::fprintf(f, "tridem sweep: %s\n", line.c_str());
    std::fclose(f);
  }
}

std::string join(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::vector<std::string> stored_windows(const fs::path& run_file) {
  std::vector<std::string> windows;
  h5::File f(run_file.string(), h5::File::Mode::read);
  if (f.exists("displacement")) windows = f.open_group("displacement").children();
  return windows;
}

// Whether a run deposited growth strata (/particles/deposited_step, docs/run-file.md).
bool stored_growth(const fs::path& run_file) {
  h5::File f(run_file.string(), h5::File::Mode::read);
  return f.exists("particles/deposited_step");
}

class Runner {
 public:
  Runner(const std::vector<Case>& cases, const RunnerOptions& o) : cases_(cases), o_(o) {}

  CaseOutcome process(std::size_t index, std::size_t position, std::size_t total) {
    const Case& c = cases_[index];
    const fs::path dir = o_.output / c.name;
    const fs::path log = dir / "log.txt";
    const fs::path run = dir / "run.h5";
    CaseOutcome out;
    out.name = c.name;
    const auto start = std::chrono::steady_clock::now();

    // Kept above fd 9 so that handing it to a child as fd 3 is always a real dup2.
    const int raw_fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    const int lock_fd = raw_fd < 0 ? -1 : ::fcntl(raw_fd, F_DUPFD_CLOEXEC, 10);
    if (raw_fd >= 0) ::close(raw_fd);
    if (lock_fd < 0 || ::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
      if (lock_fd >= 0) ::close(lock_fd);
      out.note = "busy: another sweep (or its child) holds " + (dir / ".lock").string();
      say(position, total, c.name, out.note);
      return out;
    }

    if (const int signal = stop_signal(); signal != 0) {
      ::close(lock_fd);
      out.note = "not started: the sweep was interrupted by " + signal_name(signal);
      return out;
    }

    bool ok = true;
    if (!complete(run)) {
      say(position, total, c.name, "simulate");
      const fs::path checkpoint = fs::path(run.string() + ".ckpt");
      std::vector<std::string> argv = {o_.executable.string(),
                                       "simulate",
                                       "--config",
                                       (dir / "case.toml").string(),
                                       "-o",
                                       run.string(),
                                       "--quiet",
                                       "--threads",
                                       std::to_string(o_.threads),
                                       "--checkpoint-every",
                                       std::to_string(o_.checkpoint_every)};
      std::error_code ec;
      int status = 0;
      // The checkpoint of an interrupted or killed sweep (periodic, or written on a signal).
      if (fs::exists(checkpoint, ec)) {
        std::vector<std::string> resume = argv;
        resume.push_back("--resume");
        append_log(log, "resuming: " + join(resume));
        status = run_child(resume, log, lock_fd);
        // Unusable checkpoint (truncated, other config): start afresh. Exit 2 for another reason
        // (a full file system) keeps it.
        if (status == 2 && last_line(log).rfind("tridem: error: --resume = ", 0) == 0) {
          append_log(log, "checkpoint refused (exit 2); starting the case afresh");
          fs::remove(checkpoint, ec);
          status = -1;
        }
      } else {
        status = -1;
      }
      if (status == -1) {
        append_log(log, join(argv));
        status = run_child(argv, log, lock_fd);
      }
      out.ran_simulate = true;
      if (status != 0 || !complete(run)) {
        ok = false;
        out.note = simulate_failure(status, log);
      }
    }

    if (ok && o_.fit && stop_signal() == 0) {
      std::vector<std::string> windows;
      bool growth = false;
      {
        std::lock_guard<std::mutex> guard(shared_.hdf5);
        windows = stored_windows(run);
        growth = stored_growth(run);
      }
      std::vector<std::pair<fs::path, std::vector<std::string>>> fits;
      fits.push_back({dir / "fit.json", {"--frame", "last"}});
      // The estimators (study/estimators.hpp): the frames each fits depend on the run's measured
      // breach, which is measured once, and only when one of their files is missing.
      std::optional<CaseMeasures> measured;
      for (const Estimator& e : o_.estimators) {
        std::error_code exists_ec;
        if (fs::exists(dir / e.file, exists_ec)) continue;
        if (!measured) {
          std::lock_guard<std::mutex> guard(shared_.hdf5);
          measured = measure_run(read_measured_run(run, "case " + c.name, false), MeasureOptions{});
          const std::optional<std::vector<long>> before = frames_before_breach(*measured);
          if (before)
            append_log(log, before->empty()
                                ? std::string("the fault front breaches the cover by the first "
                                              "stored frame: every frame is fitted")
                                : "the fault front breaches the cover: the frames before it: " +
                                      frame_argument(FrameRule::before_breach, *measured));
        }
        std::vector<std::string> args = {"--frame", frame_argument(e.frames, *measured)};
        args.insert(args.end(), e.fit_args.begin(), e.fit_args.end());
        fits.push_back({dir / e.file, args});
      }
      for (const std::string& w : windows)
        fits.push_back({dir / ("fit-velocity-" + w + ".json"), {"--velocity", w}});
      // A growth run: the last frame again with its growth-bed tops, which date the fold's growth
      // (docs/fit.md "Growth strata").
      if (growth)
        fits.push_back({dir / "fit-growth.json", {"--frame", "last", "--growth-traces", "run"}});
      for (const auto& [target, mode] : fits) {
        std::error_code ec;
        if (fs::exists(target, ec)) continue;
        if (stop_signal() != 0) {
          ok = false;
          out.note += std::string(out.note.empty() ? "" : "; ") + "fits not run (interrupted)";
          break;
        }
        say(position, total, c.name, "fit " + target.filename().string());
        std::vector<std::string> argv = {o_.executable.string(), "fit", run.string()};
        argv.insert(argv.end(), mode.begin(), mode.end());
        // --no-store: the run file stays exactly as simulate wrote it; results live in the JSON.
        argv.insert(argv.end(), {"--json", "--no-store", "-o", target.string()});
        argv.insert(argv.end(), o_.fit_args.begin(), o_.fit_args.end());
        append_log(log, join(argv));
        const int status = run_child(argv, log, lock_fd);
        ++out.ran_fits;
        if (status != 0 || !fs::exists(target, ec)) {
          ok = false;
          out.note += std::string(out.note.empty() ? "" : "; ") + target.filename().string() +
                      " failed (exit " + std::to_string(status) + "; see " + log.string() + ")";
        }
      }
    }
    ::close(lock_fd);
    out.finished = ok;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (out.ran_simulate || out.ran_fits > 0 || !ok) {
      say(position, total, c.name,
          (ok ? std::string("done") : "FAILED: " + out.note) + " (" + fmt::fixed(out.seconds, 0) +
              " s)");
    }
    return out;
  }

 private:
  // Why simulate did not leave a complete run file, for the outcome's note.
  static std::string simulate_failure(int status, const fs::path& log) {
    if (status == kExitRunFailed)  // a blow-up: the run file keeps the frames before it
      return "simulate blew up (" + last_line(log) + ")";
    if (status == 128 + SIGINT || status == 128 + SIGTERM)
      return "simulate interrupted (exit " + std::to_string(status) +
             "; the rerun resumes it from its checkpoint)";
    return "simulate failed (exit " + std::to_string(status) + "; see " + log.string() + ")";
  }

  bool complete(const fs::path& run) {
    std::lock_guard<std::mutex> guard(shared_.hdf5);
    return run_file_complete(run);
  }

  void say(std::size_t position, std::size_t total, const std::string& name,
           const std::string& what) {
    if (o_.quiet) return;
    std::lock_guard<std::mutex> guard(shared_.log);
    std::cerr << "sweep [" << position + 1 << "/" << total << "] " << name << ": " << what
              << std::endl;
  }

  const std::vector<Case>& cases_;
  const RunnerOptions& o_;
  Shared shared_;
};

}  // namespace

void refuse_busy_folder(const fs::path& output, const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const fs::path lock = output / c.name / ".lock";
    const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;  // never run
    const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    ::close(fd);
    if (busy)
      throw input_error("-o", output.string(),
                        "another sweep is running in this folder (it holds " + lock.string() +
                            "); wait for it to end");
  }
}

bool run_file_complete(const fs::path& run_file) {
  std::error_code ec;
  if (!fs::is_regular_file(run_file, ec)) return false;
  try {
    h5::File f(run_file.string(), h5::File::Mode::read);
    return f.has_attr("complete") && f.attr_int64("complete") == 1 && f.exists("particles");
  } catch (const std::exception&) {
    return false;
  }
}

std::string run_file_stop_reason(const fs::path& run_file) {
  std::error_code ec;
  if (!fs::is_regular_file(run_file, ec)) return {};
  try {
    h5::File f(run_file.string(), h5::File::Mode::read);
    if (!f.has_attr("stopped_at_step")) return {};
    return f.has_attr("stop_reason")
               ? f.attr_string("stop_reason")
               : "stopped at step " + std::to_string(f.attr_int64("stopped_at_step"));
  } catch (const std::exception&) {
    return {};
  }
}

std::vector<fs::path> required_fit_files(const fs::path& case_dir,
                                         const std::vector<Estimator>& chosen) {
  std::vector<fs::path> files = {case_dir / "fit.json"};
  for (const Estimator& e : chosen) files.push_back(case_dir / e.file);
  for (const std::string& w : stored_windows(case_dir / "run.h5"))
    files.push_back(case_dir / ("fit-velocity-" + w + ".json"));
  if (stored_growth(case_dir / "run.h5")) files.push_back(case_dir / "fit-growth.json");
  return files;
}

bool fit_available(const fs::path& executable) {
  // Without the subcommand, `tridem fit --help` prints the root's help (and exits 0), so look at
  // the usage line: "Usage: tridem fit ..." only when fit exists.
  const fs::path help =
      fs::temp_directory_path() / ("tridem-sweep-" + std::to_string(::getpid()) + "-fit-help.txt");
  const std::vector<std::string> argv = {executable.string(), "fit", "--help"};
  const int status = run_child(argv, help, -1);
  std::ifstream in(help);
  bool found = false;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Usage:", 0) == 0) found = line.find(" fit") != std::string::npos;
  std::error_code ec;
  fs::remove(help, ec);
  return status == 0 && found;
}

std::vector<CaseOutcome> run_cases(const std::vector<Case>& cases,
                                   const std::vector<std::size_t>& mine,
                                   const RunnerOptions& options) {
  Runner runner(cases, options);
  std::vector<CaseOutcome> outcomes(mine.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k = next++; k < mine.size(); k = next++)
      outcomes[k] = runner.process(mine[k], k, mine.size());
  };
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(mine.size())));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return outcomes;
}

}  // namespace tridem::app::study
