#include "core/log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace taifun {

namespace {
double now_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void Log::open_file(const std::string& path) {
  close_file();
  std::lock_guard<std::mutex> lock(mutex_);
  path_.clear();
  // O_NOFOLLOW: a symlink is refused (ELOOP); O_NONBLOCK: opening a FIFO without a reader
  // does not hang (it is refused below); truncation only after fstat said "regular file".
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0666);
  const int e = errno;
  struct stat st {};
  const char* why = nullptr;
  std::string reason;
  if (fd < 0) {
    reason = e == ELOOP ? "it is a symbolic link" : std::strerror(e);
    why = reason.c_str();
  } else if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    why = "not a regular file";
  } else if (::ftruncate(fd, 0) != 0) {
    reason = std::strerror(errno);
    why = reason.c_str();
  } else {
    // Back to blocking writes for the log itself.
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    file_ = ::fdopen(fd, "w");
    if (!file_) {
      reason = std::strerror(errno);
      why = reason.c_str();
    }
  }
  if (!file_) {
    if (fd >= 0) ::close(fd);
    // A log that cannot be written never stops the run; say so even with -q (the user asked
    // for the file).
    std::cerr << tool_ << ": warning: cannot open log file " << path << ": " << why << "\n";
    return;
  }
  path_ = path;
}

void Log::close_file() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void Log::write(Level level, const std::string& msg) {
  // One-line "tool: what: why" for errors (samtools style), "tool: warning: ..." for warnings.
  const char* tag = level == Level::Warning || level == Level::Alert ? "warning: " : "";
  std::lock_guard<std::mutex> lock(mutex_);
  // Errors and alerts always reach stderr; other lines only when the shell log is on.
  if (stderr_ || level == Level::Error || level == Level::Alert)
    std::cerr << tool_ << ": " << tag << msg << "\n";
  if (file_) {
    std::fputs(tag, file_);
    std::fputs(msg.c_str(), file_);
    std::fputc('\n', file_);
    std::fflush(file_);  // the log is read while the run goes on (tail -f)
  }
}

void Log::block(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stderr_) std::cerr << text;
  if (file_) {
    std::fputs(text.c_str(), file_);
    std::fflush(file_);
  }
}

Progress::Progress(std::string label, double total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      active_(enabled && isatty(STDERR_FILENO) && total > 0),
      start_(now_seconds()) {}

Progress::~Progress() { finish(); }

void Progress::update(double done) {
  if (!active_) return;
  const int permille = static_cast<int>(1000.0 * std::min(1.0, done / total_));
  if (permille == last_permille_) return;
  last_permille_ = permille;
  const int width = 30, filled = permille * width / 1000;
  const double elapsed = now_seconds() - start_;
  const double eta = permille > 0 ? elapsed * (1000 - permille) / permille : 0.0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %5.1f%%  eta %5.0fs", label_.c_str(), filled,
               "##############################", width - filled, "", permille / 10.0, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_) return;
  std::fprintf(stderr, "\r%*s\r", 80, "");
  std::fflush(stderr);
  active_ = false;
}

}  // namespace taifun
