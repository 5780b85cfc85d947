#pragma once
// Output files of the tools: atomic creation (readers never see a partial file), stdout/stdin
// as "-", and the provenance attributes every TAIFUN file carries.
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

#include "h5/hdf5.hpp"

namespace taifun::io {

// Output targets. Every TAIFUN output (HDF5 files, text, CSV, JSON, the admittance cache) goes
// through one of the two writers below, which share these rules:
//  * "-" is stdout (binary HDF5 refused on a terminal; a closed pipe is Error(Io, "-",
//    "broken pipe"), never SIGPIPE).
//  * A target that exists and is not a regular file (a character device such as /dev/null or
//    /dev/full, a FIFO) is written in place: opened without O_CREAT/O_TRUNC and never renamed
//    over. Binary output to a terminal is refused.
//  * Otherwise (a regular file or a new name) the output is built in a temporary in the same
//    directory, `.<name>.tmp.<pid>.<random>`, created exclusively (O_CREAT|O_EXCL|O_NOFOLLOW:
//    a planted file or symlink is never opened) with mode 0666 & ~umask, or 0600 with
//    `private_file`. commit() fsyncs it, renames it onto the target and fsyncs the directory.
//    Without commit() (an exception, an early return) the temporary is removed and the target
//    is left untouched. Temporaries of dead processes (the pid in the name no longer exists;
//    the file is ours and regular) found beside the target are removed when a new output is
//    created there.
//  * commit() refuses with taifun::Interrupted when a stop signal was received (see
//    core/signals.hpp), so an interrupted tool never publishes a partial output. A temporary is
//    registered with core/signals.hpp while it exists, so that a stop during a blocking wait
//    (writing to a pipe nobody reads) removes it too; writes to stdout and in-place targets,
//    and reads of stdin, are such waits.
// Every write is checked: a lost byte is Error(Io, "<target>", "cannot write (<why>)").
// EvenIfInterrupted: the caller has made the output a complete file that says it was
// interrupted (a history with status "interrupted"), so it is published after a signal too.
enum class Commit { UnlessInterrupted, EvenIfInterrupted };

struct OutputOptions {
  bool private_file = false;  // mode 0600 (cache entries)
  // A member of a folder the tool owns (a cache entry, a map's point file) is always a regular
  // file: a FIFO or socket found in its place is never opened but replaced by the new file
  // (renamed over), and a device there is an error (a device node is never renamed over).
  bool replace_special = false;
};

// Writes an HDF5 file atomically. With "-" and in-place targets the file is built in memory
// (core driver) and commit() writes the complete image.
// All handles into file() (groups, datasets, appendable series) must be closed or destroyed
// before commit(); otherwise commit() throws and nothing is renamed/written.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path, OutputOptions options = {});
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();

  File& file() noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }  // empty unless renamed
  bool to_stdout() const noexcept { return path_ == "-"; }
  bool in_place() const noexcept { return in_place_; }  // device or FIFO target
  bool committed() const noexcept { return committed_; }

  void commit(Commit how = Commit::UnlessInterrupted);

 private:
  std::string path_;
  std::string temp_;
  OutputOptions options_;
  bool in_place_ = false;
  std::uint64_t dev_ = 0, ino_ = 0;  // identity of the temporary
  int temp_slot_ = -1;               // core/signals.hpp register_temporary
  File file_;
  bool committed_ = false;
};

// Writes a text file atomically (same rules; a terminal is fine for text). The text goes through
// stream(); errors are collected and reported by commit() (or by flush()).
class AtomicTextOutput {
 public:
  explicit AtomicTextOutput(std::string path, OutputOptions options = {});
  AtomicTextOutput(const AtomicTextOutput&) = delete;
  AtomicTextOutput& operator=(const AtomicTextOutput&) = delete;
  ~AtomicTextOutput();

  std::ostream& stream();
  const std::string& path() const noexcept { return path_; }
  const std::string& temp_path() const noexcept { return temp_; }
  // Writes buffered text now; throws on a write error (e.g. to stop early on a broken pipe).
  void flush();
  void commit();

 private:
  class Buf;
  std::string path_;
  std::string temp_;
  int temp_slot_ = -1;
  int fd_ = -1;
  bool own_fd_ = false;
  bool committed_ = false;
  std::unique_ptr<Buf> buf_;
  std::unique_ptr<std::ostream> os_;
};

// Writes `text` to `path` ("-" = stdout) through AtomicTextOutput.
void write_text_output(const std::string& path, std::string_view text);

// True when `path` exists and is not a regular file or directory (a device, a FIFO): such a
// target is written in place. Companion files named after the output (the run log, the surface
// grid) are then placed as for "-".
bool is_special_target(const std::string& path);

// The temporary-name prefix of `target`: "<dir>/.<name>.tmp.".
std::string temp_prefix(const std::string& target);
// Removes the temporaries of dead processes beside `target` (see above); returns how many.
std::size_t remove_stale_temporaries(const std::string& target);
// Creates the parent directories of `path` (if any); Error(Io, "<dir>", "cannot create
// directory (<why>)") on failure.
void create_parent_directories(const std::string& path);
// Error(Usage, "<output>", "is the input file <input>; choose another output") when `output`
// names the same file (device and inode) as one of `inputs` ("-" and missing files are skipped).
void refuse_output_overwriting_input(const std::string& output,
                                     std::initializer_list<std::string_view> inputs);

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
