#include "core/signals.hpp"

#include <signal.h>

#include <atomic>

namespace taifun {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");

extern "C" void on_signal(int sig) {
  // Only the store: nothing else is async-signal-safe to do here.
  g_signal.store(sig, std::memory_order_relaxed);
}

}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  // Blocking system calls are restarted (writes must not fail with EINTR); a second signal
  // takes the default action.
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  for (int s : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal ignored by the parent (nohup, background jobs of a non-interactive shell) stays
    // ignored.
    if (sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(s, &sa, nullptr);
  }
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, nullptr);
}

int interrupted() noexcept { return g_signal.load(std::memory_order_relaxed); }

Interrupted::Interrupted(int sig)
    : std::runtime_error("interrupted by " + signal_name(sig)), sig_(sig) {}

void throw_if_interrupted() {
  if (int s = interrupted()) throw Interrupted(s);
}

int interrupt_exit_code(int fallback) noexcept {
  const int s = interrupted();
  return s ? 128 + s : fallback;
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "signal " + std::to_string(sig);
  }
}

void clear_interrupted() noexcept { g_signal.store(0, std::memory_order_relaxed); }

}  // namespace taifun
