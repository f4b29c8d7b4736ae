#include "sim/io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <utility>

namespace gpsatt {
namespace {

// The signal received (0: none): the one piece of process-wide state, because a signal handler
// can reach nothing else.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void on_signal(int signal) {
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signal)) return;
  // The second: the default action, at once (a command that is slow to reach its next check).
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

}  // namespace

InterruptGuard::InterruptGuard() {
  bool nested = false;
  for (std::size_t k = 0; k < 3; ++k) {
    previous_[k] = std::signal(kSignals[k], on_signal);
    // A signal the caller ignores stays ignored (nohup's SIGHUP, a background job's SIGINT).
    if (previous_[k] == SIG_IGN) std::signal(kSignals[k], SIG_IGN);
    nested = nested || previous_[k] == on_signal;
  }
  if (!nested) g_signal.store(0);
}

InterruptGuard::~InterruptGuard() {
  for (std::size_t k = 0; k < 3; ++k) std::signal(kSignals[k], previous_[k]);
}

bool interrupted() { return g_signal.load() != 0; }

void stop_if_interrupted(const std::string& where) {
  if (const int s = g_signal.load(); s != 0)
    throw Interrupted(std::string("interrupted by ") + signal_name(s) + where);
}

}  // namespace gpsatt
