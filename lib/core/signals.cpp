#include "core/signals.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace taifun {
namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");
std::atomic<int> g_blocking{0};  // live BlockingWait scopes

// The signals that ask a process to stop (signals.hpp).
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGXCPU, SIGALRM, SIGUSR1};

// "<tool>: interrupted by " prepared at install time (the handler cannot format).
char g_prefix[128] = "taifun: interrupted by ";

// Registered temporaries: a slot is free (0), being written (1) or holds a path (2). Fixed
// storage, so that the handler reads it without allocating or locking.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
Slot g_slots[kSlots];

const char* short_name(int sig) noexcept {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    case SIGQUIT:
      return "SIGQUIT";
    case SIGXCPU:
      return "SIGXCPU";
    case SIGALRM:
      return "SIGALRM";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return nullptr;
  }
}

void write_stderr(const char* s) noexcept {
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Async-signal-safe: unlink, write, _exit only.
[[noreturn]] void stop_now(int sig) noexcept {
  for (Slot& s : g_slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  write_stderr(g_prefix);
  const char* name = short_name(sig);
  write_stderr(name ? name : "a signal");
  write_stderr("\n");
  ::_exit(128 + sig);
}

extern "C" void on_signal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  if (g_blocking.load(std::memory_order_relaxed) > 0) stop_now(sig);
}

}  // namespace

void install_signal_handlers(const std::string& tool) {
  const std::string prefix = tool + ": interrupted by ";
  if (prefix.size() < sizeof g_prefix) std::memcpy(g_prefix, prefix.c_str(), prefix.size() + 1);
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  // Blocking system calls are restarted (writes must not fail with EINTR); a second signal
  // takes the default action.
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  for (int s : kStopSignals) {
    struct sigaction old {};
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
  const char* name = short_name(sig);
  return name ? std::string(name) : "signal " + std::to_string(sig);
}

void clear_interrupted() noexcept { g_signal.store(0, std::memory_order_relaxed); }

// A signal recorded before the scope began is being handled by the code that polls (e.g. it is
// writing the history of an interrupted run to a pipe): only a new one stops the wait.
BlockingWait::BlockingWait() noexcept { g_blocking.fetch_add(1, std::memory_order_relaxed); }

BlockingWait::~BlockingWait() { g_blocking.fetch_sub(1, std::memory_order_relaxed); }

int register_temporary(const std::string& path) noexcept {
  if (path.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acquire))
      continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

void unregister_temporary(int handle) noexcept {
  if (handle >= 0 && handle < kSlots) g_slots[handle].state.store(0, std::memory_order_release);
}

}  // namespace taifun
