#pragma once
// Run log: to stderr (`Output to shell`) and/or a log file (`Output to file`). Data never goes
// to the log; stdout is reserved for data (HDF5 with -o -, JSON summaries).
#include <cstdio>
#include <mutex>
#include <string>

namespace taifun {

class Log {
 public:
  // Alert: a warning that reaches stderr even with -q / Output to shell = .false. (input
  // values ignored under --lenient, identifier typos): what changes the answer is never muted.
  enum class Level { Info, Warning, Error, Alert };
  Log() = default;
  Log(std::string tool, bool to_stderr) : tool_(std::move(tool)), stderr_(to_stderr) {}
  ~Log() { close_file(); }
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  void set_stderr(bool on) { stderr_ = on; }
  // Opens (truncates) the log file; failures are reported, not fatal. A symbolic link, a
  // directory, a device or a FIFO at `path` is refused (a warning, no log file): the log is
  // written in place beside the output, so following a planted link would truncate its target.
  void open_file(const std::string& path);
  void close_file();
  const std::string& file_path() const { return path_; }
  void info(const std::string& msg) { write(Level::Info, msg); }
  void warning(const std::string& msg) { write(Level::Warning, msg); }
  void error(const std::string& msg) { write(Level::Error, msg); }
  void alert(const std::string& msg) { write(Level::Alert, msg); }
  // Multi-line block (e.g. the parameter report) written as is.
  void block(const std::string& text);
  // Thread-safe: lines of concurrent callers (study workers) are never interleaved.
  void write(Level level, const std::string& msg);

 private:
  std::string tool_ = "taifun";
  bool stderr_ = true;
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
  std::string path_;
};

// A progress bar on stderr, drawn only when stderr is a terminal (quiet in pipes and CI).
class Progress {
 public:
  Progress(std::string label, double total, bool enabled = true);
  ~Progress();
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool active_;
  int last_permille_ = -1;
  double start_;
};

}  // namespace taifun
