#pragma once
// What the program is doing, for the one message main() prints when memory runs out
// ("tridem: error: out of memory while simulating run.h5 (300 discs, 20000 steps)"). An Activity
// names the work of its scope; one left by an exception (std::bad_alloc) keeps its name for
// main() to print, one left normally gives the enclosing one back.
#include <string>

namespace tridem::app {

// Exit status of a run that ran out of memory (std::bad_alloc: an address-space limit, ulimit
// -v, or a machine without the memory): main() prints current_activity().
constexpr int kExitOutOfMemory = 4;

class Activity {
 public:
  explicit Activity(std::string what);
  ~Activity();
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;

 private:
  std::string previous_;
  int exceptions_;
};

// The innermost Activity's name ("running tridem" outside any).
[[nodiscard]] const std::string& current_activity();

}  // namespace tridem::app
