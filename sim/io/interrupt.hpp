// SIGINT, SIGTERM and SIGHUP: a command stops at the next epoch of its runs and removes what
// it had not finished (sim/main.cpp exits 130). A second signal ends the process at once.
#pragma once

#include <string>

#include "sim/io/errors.hpp"

namespace gpsatt {

// Installs the handler of the three signals for its lifetime (and restores the previous
// ones); a signal the process was started ignoring (nohup, a background job) stays ignored.
// The outermost guard starts with no signal received; guards nest.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_[3])(int) = {};
};

// Whether a signal was received under a guard.
bool interrupted();
// Throws Interrupted ("interrupted by SIGINT" and `where`) if a signal was received.
void stop_if_interrupted(const std::string& where = "");

}  // namespace gpsatt
