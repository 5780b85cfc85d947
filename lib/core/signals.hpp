#pragma once
// Interruption by SIGINT, SIGTERM or SIGHUP. The handler only records the signal number (an
// async-signal-safe store to a lock-free atomic); the time loop and the output writers poll
// interrupted() and stop cleanly: temporaries are removed, a single run's history is closed with
// status "interrupted", and the tool exits 128 + signal. The handler is installed with
// SA_RESETHAND, so a second signal of the same kind terminates the process at once (a later run
// removes the temporary it leaves, see h5/output.hpp).
// SIGPIPE is ignored by install_signal_handlers(), so a closed pipe is a write error (EPIPE)
// that the writers report, never a silent death.
#include <stdexcept>
#include <string>

namespace taifun {

// Installs the handlers (idempotent). Tools call it first thing in main.
void install_signal_handlers();
// The signal received (SIGINT, SIGTERM, SIGHUP), 0 when none.
int interrupted() noexcept;
// Thrown by throw_if_interrupted(); deliberately not a taifun::Error, so that it is not mapped
// to an error exit code but to 128 + signal (interrupt_exit_code()).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int sig);
  int signal() const noexcept { return sig_; }

 private:
  int sig_;
};
void throw_if_interrupted();
// 128 + the signal received, or `fallback` when no signal was received.
int interrupt_exit_code(int fallback) noexcept;
// "SIGINT", "SIGTERM", "SIGHUP" or "signal N".
std::string signal_name(int sig);
// Test hook: forget a received signal.
void clear_interrupted() noexcept;

}  // namespace taifun
