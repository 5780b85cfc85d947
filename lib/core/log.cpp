#include "core/log.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace taifun {

namespace {
double now_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void Log::open_file(const std::string& path) {
  file_.open(path, std::ios::out | std::ios::trunc);
  if (!file_) {
    path_.clear();
    if (stderr_) std::cerr << tool_ << ": warning: cannot open log file " << path << "\n";
    return;
  }
  path_ = path;
}

void Log::close_file() {
  if (file_.is_open()) file_.close();
}

void Log::write(Level level, const std::string& msg) {
  // One-line "tool: what: why" for errors (samtools style), "tool: warning: ..." for warnings.
  const char* tag = level == Level::Warning || level == Level::Alert ? "warning: " : "";
  // Errors and alerts always reach stderr; other lines only when the shell log is on.
  if (stderr_ || level == Level::Error || level == Level::Alert)
    std::cerr << tool_ << ": " << tag << msg << "\n";
  if (file_.is_open()) file_ << tag << msg << "\n";
}

void Log::block(const std::string& text) {
  if (stderr_) std::cerr << text;
  if (file_.is_open()) file_ << text;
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
