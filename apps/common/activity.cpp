#include "common/activity.hpp"

#include <exception>
#include <utility>

namespace tridem::app {

namespace {

// Reserved at start-up, so that naming an activity rarely needs memory when it is short.
std::string& current() {
  static std::string text = [] {
    std::string s;
    s.reserve(256);
    s = "running tridem";
    return s;
  }();
  return text;
}

}  // namespace

Activity::Activity(std::string what)
    : previous_(current()), exceptions_(std::uncaught_exceptions()) {
  current() = std::move(what);
}

Activity::~Activity() {
  // Left by an exception: the name stays for main()'s message.
  if (std::uncaught_exceptions() > exceptions_) return;
  current().swap(previous_);
}

const std::string& current_activity() {
  return current();
}

}  // namespace tridem::app
