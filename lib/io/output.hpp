#pragma once
// Output files of the tools: atomic creation (readers never see a partial file), stdout/stdin
// as "-", and the provenance attributes every TAIFUN file carries.
#include <cstdint>
#include <string>
#include <string_view>

#include "io/hdf5.hpp"

namespace taifun::io {

// Writes an HDF5 file atomically.
//  * path != "-": the file is built in `.<name>.tmp.<pid>` in the same directory as `path`;
//    commit() closes it, fsyncs it and renames it onto `path`. Without commit() (exception,
//    early return) the destructor removes the temporary and `path` is left untouched.
//  * path == "-": the file is built in memory (core driver) and commit() writes the complete
//    image to stdout. Refused with Error(Io, "-", "refusing to write binary HDF5 to a terminal")
//    when stdout is a terminal; a closed pipe gives Error(Io, "-", "broken pipe") (SIGPIPE is
//    ignored while writing).
// All handles into file() (groups, datasets, appendable series) must be closed or destroyed
// before commit(); otherwise commit() throws and nothing is renamed/written.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  File& file() noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }  // empty for stdout
  bool to_stdout() const noexcept { return path_ == "-"; }
  bool committed() const noexcept { return committed_; }

  void commit();

 private:
  std::string path_;
  std::string temp_;
  File file_;
  bool committed_ = false;
};

// Default cap for reading a non-regular stdin (pipe) into memory: 4 GiB. Overridden by the
// environment variable TAIFUN_STDIN_MAX_BYTES (a positive integer, bytes).
inline constexpr std::uint64_t kDefaultStdinMaxBytes = std::uint64_t{4} << 30;
std::uint64_t stdin_max_bytes();

// Opens an input file read-only. "-" is stdin: a regular file is opened by path (/dev/stdin),
// a pipe is read fully into memory (up to stdin_max_bytes()) and opened as a file image.
// A truncated or non-HDF5 input gives Error(Io, "<file>", "not an HDF5 file or truncated").
File open_input(const std::string& path);

// Writes on `target` the attributes program (= tool_name), version, git_commit, command_line
// (shell-quoted argv) and created (UTC ISO-8601), and on the root group of the same file the
// global attributes Conventions = "CF-1.8", title (the given one, or "TAIFUN <tool> output" when
// empty and none is set yet), history = "<created> <command_line>" (earlier history kept on
// following lines) and source = "TAIFUN <version> (<commit>)".
void write_provenance(const Group& target, std::string_view tool_name, int argc,
                      const char* const* argv, std::string_view title = "");

std::string shell_quote(std::string_view arg);              // POSIX sh single-quoting if needed
std::string shell_join(int argc, const char* const* argv);  // quoted args joined by spaces
std::string utc_now_iso8601();                              // e.g. 2026-12-13T03:30:09Z

}  // namespace taifun::io
