#pragma once
// An elapsed-time line on a terminal ("label ... 12.3 s", redrawn every 250 ms) while one long
// call runs that has no progress to report (the admittance table computation). Drawn only when
// enabled and stderr is a terminal (quiet in pipes, logs and CI); the line is erased on stop().
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace taifun {

class Ticker {
 public:
  Ticker(std::string label, bool enabled);
  ~Ticker();
  Ticker(const Ticker&) = delete;
  Ticker& operator=(const Ticker&) = delete;
  // Stops and erases the line (idempotent; the destructor calls it).
  void stop();
  bool active() const noexcept { return thread_.joinable(); }

 private:
  void draw_until_stopped();

  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
};

}  // namespace taifun
