#pragma once
// SIGINT and SIGTERM as a request to stop cleanly (docs/simulate.md "Failures"): while a
// StopSignals lives, either signal only records its number (the handler is async-signal-safe:
// one store to a volatile std::sig_atomic_t); the work loop polls stop_signal() at its step
// boundaries, saves what resumes it and throws app::Interrupted (exit status 128 + signal).
// A second signal changes nothing (SIGKILL stops at once); the handlers in place before are
// restored when the StopSignals ends.
#include <csignal>
#include <string>

namespace tridem::app {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// The signal received since the StopSignals began (SIGINT or SIGTERM), 0 if none.
int stop_signal();

// "SIGINT", "SIGTERM".
std::string signal_name(int signal);

}  // namespace tridem::app
