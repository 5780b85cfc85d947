#include "io/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "core/error.hpp"
#include "taifun/version.hpp"

namespace taifun::io {
namespace {

std::string errno_text(int e) { return std::strerror(e); }

// Writes all bytes to fd 1 with SIGPIPE ignored, so a closed pipe is an error, not a crash.
void write_stdout(const Bytes& bytes) {
  struct sigaction ign {};
  struct sigaction old {};
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, &old);
  std::size_t off = 0;
  int err = 0;
  while (off < bytes.size()) {
    ssize_t n = ::write(1, bytes.data() + off, bytes.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    off += static_cast<std::size_t>(n);
  }
  sigaction(SIGPIPE, &old, nullptr);
  if (err == EPIPE) throw Error(ErrorKind::Io, "-", "broken pipe");
  if (err != 0) throw Error(ErrorKind::Io, "-", "cannot write to stdout (" + errno_text(err) + ")");
}

void fsync_path(const std::string& p) {
  int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw Error(ErrorKind::Usage, "output", "empty output path");
  if (path_ == "-") {
    if (::isatty(1)) throw Error(ErrorKind::Io, "-", "refusing to write binary HDF5 to a terminal");
    file_ = File::create_in_memory("-");
    return;
  }
  namespace fs = std::filesystem;
  fs::path p(path_);
  if (!p.has_filename()) throw Error(ErrorKind::Io, path_, "output path names a directory");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw Error(ErrorKind::Io, path_, "output path is a directory");
  fs::path dir = p.parent_path();
  temp_ = (dir / fmt::format(".{}.tmp.{}", p.filename().string(), ::getpid())).string();
  file_ = File::create(temp_, path_);
}

AtomicOutput::~AtomicOutput() {
  if (committed_) return;
  file_ = File();  // close (errors ignored: the file is abandoned)
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicOutput::commit() {
  if (committed_) throw Error(ErrorKind::Internal, path_, "output already committed");
  if (to_stdout()) {
    Bytes image = file_.close_to_image();
    if (::isatty(1)) throw Error(ErrorKind::Io, "-", "refusing to write binary HDF5 to a terminal");
    committed_ = true;  // the image is gone from the file either way
    write_stdout(image);
    return;
  }
  file_.close();
  fsync_path(temp_);
  if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    int e = errno;
    throw Error(ErrorKind::Io, path_, "cannot rename temporary file (" + errno_text(e) + ")");
  }
  committed_ = true;
  std::filesystem::path dir = std::filesystem::path(path_).parent_path();
  fsync_path(dir.empty() ? std::string(".") : dir.string());
}

std::uint64_t stdin_max_bytes() {
  const char* env = std::getenv("TAIFUN_STDIN_MAX_BYTES");
  if (!env || !*env) return kDefaultStdinMaxBytes;
  char* end = nullptr;
  errno = 0;
  unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || end == env || *end != '\0' || v == 0 || env[0] == '-')
    throw Error(ErrorKind::Usage, "TAIFUN_STDIN_MAX_BYTES",
                fmt::format("'{}' is not a positive integer (bytes)", env));
  return v;
}

File open_input(const std::string& path) {
  if (path != "-") return File::open_read(path);
  struct stat st;
  if (::fstat(0, &st) != 0)
    throw Error(ErrorKind::Io, "-", "cannot read stdin (" + errno_text(errno) + ")");
  if (S_ISREG(st.st_mode)) return File::open_read("/dev/stdin", "-");
  if (::isatty(0)) throw Error(ErrorKind::Io, "-", "refusing to read binary HDF5 from a terminal");
  const std::uint64_t cap = stdin_max_bytes();
  Bytes bytes;
  std::size_t chunk = 1 << 20;
  for (;;) {
    if (bytes.size() > cap)
      throw Error(ErrorKind::Io, "-",
                  fmt::format("input larger than {} bytes (raise TAIFUN_STDIN_MAX_BYTES)", cap));
    std::size_t old = bytes.size();
    std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(chunk, cap + 1 - old));
    bytes.resize(old + want);
    ssize_t n = ::read(0, bytes.data() + old, want);
    if (n < 0) {
      bytes.resize(old);
      if (errno == EINTR) continue;
      throw Error(ErrorKind::Io, "-", "cannot read stdin (" + errno_text(errno) + ")");
    }
    bytes.resize(old + static_cast<std::size_t>(n));
    if (n == 0) break;
    if (chunk < (std::size_t{64} << 20)) chunk *= 2;
  }
  if (bytes.size() > cap)
    throw Error(ErrorKind::Io, "-",
                fmt::format("input larger than {} bytes (raise TAIFUN_STDIN_MAX_BYTES)", cap));
  return File::open_image(std::move(bytes), "-");
}

std::string shell_quote(std::string_view arg) {
  if (arg.empty()) return "''";
  bool safe = true;
  for (char c : arg) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    std::strchr("_@%+=:,./-", c) != nullptr;
    if (!ok || c == '\0') {
      safe = false;
      break;
    }
  }
  if (safe) return std::string(arg);
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string shell_join(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc && argv && argv[i]; ++i) {
    if (i) out += ' ';
    out += shell_quote(argv[i]);
  }
  return out;
}

std::string utc_now_iso8601() {
  std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_provenance(const Group& target, std::string_view tool_name, int argc,
                      const char* const* argv, std::string_view title) {
  const std::string created = utc_now_iso8601();
  const std::string command_line = shell_join(argc, argv);
  target.set_string_attr("program", tool_name);
  target.set_string_attr("version", taifun::kVersion);
  target.set_string_attr("git_commit", taifun::kGitCommit);
  target.set_string_attr("command_line", command_line);
  target.set_string_attr("created", created);

  Group root = target.open_group("/");
  root.set_string_attr("Conventions", "CF-1.8");
  if (!title.empty())
    root.set_string_attr("title", title);
  else if (!root.has_attr("title"))
    root.set_string_attr("title", fmt::format("TAIFUN {} output", tool_name));
  std::string history = created + " " + command_line;
  if (root.has_attr("history")) {
    std::string old = root.string_attr("history");
    if (!old.empty()) history += "\n" + old;
  }
  if (history.size() > kMaxAttributeBytes) history.resize(kMaxAttributeBytes);
  root.set_string_attr("history", history);
  root.set_string_attr("source",
                       fmt::format("TAIFUN {} ({})", taifun::kVersion, taifun::kGitCommit));
}

}  // namespace taifun::io
