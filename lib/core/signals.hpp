#pragma once
// Interruption by a signal that asks a process to stop: SIGINT, SIGTERM, SIGHUP, and SIGQUIT,
// SIGXCPU (what `ulimit -t` and a batch system's CPU limit send), SIGALRM and SIGUSR1 (sent by
// Slurm's --signal and by timeout -s). The handler records the signal number (an
// async-signal-safe store to a lock-free atomic); the time loop and the output writers poll
// interrupted() and stop cleanly: temporaries are removed, a single run's history is closed with
// status "interrupted", and the tool exits 128 + signal. The handler is installed with
// SA_RESETHAND, so a second signal of the same kind terminates the process at once (a later run
// removes the temporary it leaves, see h5/output.hpp).
//
// A wait that only another process can end (opening a FIFO, reading a pipe or a terminal,
// writing to a pipe nobody reads) cannot poll: while a BlockingWait is alive, the first signal
// removes the registered temporaries (register_temporary) and ends the process at once with
// 128 + signal and the one-line message "<tool>: interrupted by SIGTERM" (everything there is
// async-signal-safe: unlink, write, _exit).
//
// SIGPIPE is ignored by install_signal_handlers(), so a closed pipe is a write error (EPIPE)
// that the writers report, never a silent death.
#include <stdexcept>
#include <string>

namespace taifun {

// Installs the handlers (idempotent); `tool` names the process in the message of a stop during
// a BlockingWait. Tools call it first thing in main. A signal ignored by the parent (nohup, the
// background jobs of a non-interactive shell) stays ignored.
void install_signal_handlers(const std::string& tool = "taifun");
// The signal received (one of the above), 0 when none.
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
// "SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", "SIGXCPU", "SIGALRM", "SIGUSR1" or "signal N".
std::string signal_name(int sig);
// Test hook: forget a received signal.
void clear_interrupted() noexcept;

// Scope of a wait that may block until another process acts (see above). Nestable, any thread.
// A signal received before the scope began is left to the code that polls it (which may be
// writing the history of the interrupted run to a pipe just now).
class BlockingWait {
 public:
  BlockingWait() noexcept;
  ~BlockingWait();
  BlockingWait(const BlockingWait&) = delete;
  BlockingWait& operator=(const BlockingWait&) = delete;
};

// The temporaries a stop inside a BlockingWait removes (io's atomic outputs register theirs
// while they exist). register_temporary returns a handle for unregister_temporary, or -1 when
// all slots are taken or the path is too long (then only a later run's sweep removes it).
int register_temporary(const std::string& path) noexcept;
void unregister_temporary(int handle) noexcept;

}  // namespace taifun
