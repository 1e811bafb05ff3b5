#pragma once
// Bad-input convention shared by every subcommand: the libraries (dem, trishear, fit) throw
// std::invalid_argument whose message names the field, the value and the rule; apps add
// InputError for files and flags. main() turns both into one message and exit status 2.
#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tridem::app {

constexpr int kExitBadInput = 2;
// A run that failed physically (a blow-up: dem::NonFiniteState), its input being valid: main()
// prints the message of a RunFailed (simulate's, which says what it wrote) or of a NonFiniteState
// and returns it (docs/run-file.md "A run that blows up").
constexpr int kExitRunFailed = 3;

struct RunFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output the operating system refused to take (a full file system, a file size limit, an I/O
// error): main() prints "cannot write <file>: <cause>" and returns kExitWriteFailed. Nothing is
// left under the file's name (common/atomic_file.hpp); a checkpoint keeps the previous one.
constexpr int kExitWriteFailed = 2;
struct WriteFailed : std::runtime_error {
  WriteFailed(const std::string& file_, const std::string& cause_)
      : std::runtime_error("cannot write " + file_ + ": " + cause_), file(file_), cause(cause_) {}
  std::string file;   // the file as the user named it (not its temporary)
  std::string cause;  // the OS's words ("No space left on device"), with the writer's context
};

// A run stopped by SIGINT or SIGTERM (common/signals.hpp) after saving what resumes it: main()
// prints the message and returns 128 + signal (130 for SIGINT, 143 for SIGTERM), the status of
// a process killed by that signal, which shells and schedulers read as "interrupted".
struct Interrupted : std::runtime_error {
  Interrupted(int signal_, const std::string& message)
      : std::runtime_error(message), signal(signal_) {}
  int signal;
  [[nodiscard]] int exit_status() const { return 128 + signal; }
};

// What our CLI validators say, "value <value>: <rule>", rewritten by main.cpp into
// "<option> = <value>: <rule>".
constexpr const char* kValueTag = "value ";

struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// "<field> = <value>: <rule>", e.g. "--apex = 200: must lie in (0, 180) degrees".
template <class Value>
[[nodiscard]] InputError input_error(const std::string& field, const Value& value,
                                     const std::string& rule) {
  std::ostringstream msg;
  msg << field << " = " << value << ": " << rule;
  return InputError(msg.str());
}

// Runs a library check whose messages name a Params field ("cover_thickness = 1e308: ...") and
// quotes its flag instead ("--cover-thickness = 1e308: ..."; flags spell the field with '-').
template <class Check>
void as_flag_error(Check check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    std::string message = e.what();
    const std::size_t field_end = std::min(message.find(" = "), message.size());
    std::replace(message.begin(), message.begin() + static_cast<std::ptrdiff_t>(field_end), '_',
                 '-');
    throw InputError("--" + message);
  }
}

}  // namespace tridem::app
