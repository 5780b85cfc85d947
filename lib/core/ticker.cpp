#include "core/ticker.hpp"

#include <unistd.h>

#include <cstdio>

namespace taifun {

Ticker::Ticker(std::string label, bool enabled) : label_(std::move(label)) {
  if (!enabled || !isatty(STDERR_FILENO)) return;
  start_ = std::chrono::steady_clock::now();
  thread_ = std::thread([this] { draw_until_stopped(); });
}

Ticker::~Ticker() { stop(); }

void Ticker::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(m_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Ticker::draw_until_stopped() {
  std::unique_lock<std::mutex> lk(m_);
  while (!done_) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s ... %.1f s", label_.c_str(), t);
    std::fflush(stderr);
    cv_.wait_for(lk, std::chrono::milliseconds(250));
  }
  // Erase the line: the label and " ... 9999.9 s".
  std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size()) + 16, "");
  std::fflush(stderr);
}

}  // namespace taifun
