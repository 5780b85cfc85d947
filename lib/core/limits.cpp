#include "core/limits.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "core/error.hpp"
#include "core/signals.hpp"

namespace taifun {

namespace {
std::mutex g_mutex;
ResourceLimits g_limits;
}  // namespace

ResourceLimits process_limits() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_limits;
}

void set_process_limits(const ResourceLimits& limits) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_limits = limits;
}

std::uint64_t input_max_bytes() {
  const char* env = std::getenv("TAIFUN_INPUT_MAX_BYTES");
  if (!env || !*env) return kDefaultInputMaxBytes;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || end == env || *end != '\0' || v == 0 || env[0] == '-')
    throw Error(ErrorKind::Usage, "TAIFUN_INPUT_MAX_BYTES",
                fmt::format("'{}' is not a positive integer (bytes)", env));
  return v;
}

std::string read_text_file(const std::string& path, const std::string& what) {
  const std::uint64_t cap = input_max_bytes();
  int fd = -1;
  {
    const BlockingWait wait;  // a FIFO's open waits for its writer
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  }
  if (fd < 0) {
    const int e = errno;
    throw Error(ErrorKind::Io, path,
                fmt::format("cannot open the {} ({})", what, std::strerror(e)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    throw Error(ErrorKind::Io, path, fmt::format("cannot read the {} ({})", what, std::strerror(e)));
  }
  if (S_ISDIR(st.st_mode))
    throw Error(ErrorKind::Io, path, fmt::format("is a directory, not an {}", what));
  auto too_large = [&] {
    return Error(ErrorKind::Input, path,
                 fmt::format("larger than {} ({} bytes): not an {} (TAIFUN_INPUT_MAX_BYTES "
                             "raises the limit)",
                             format_bytes(static_cast<double>(cap)), cap, what));
  };
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > cap) throw too_large();
  std::string text;
  std::size_t used = 0;
  for (;;) {
    if (used == text.size()) {
      if (used > cap) throw too_large();
      const std::uint64_t grow = std::max<std::uint64_t>(4096, used);
      text.resize(static_cast<std::size_t>(std::min<std::uint64_t>(used + grow, cap + 1)));
    }
    ssize_t n = 0;
    {
      const BlockingWait wait;  // a pipe or FIFO waits for its writer
      n = ::read(fd, text.data() + used, text.size() - used);
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      throw Error(ErrorKind::Io, path,
                  fmt::format("cannot read the {} ({})", what, std::strerror(e)));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  if (used > cap) throw too_large();
  text.resize(used);
  return text;
}

std::string format_bytes(double b) {
  if (!std::isfinite(b)) return "more than 1e308 B";
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024 && u < 6) {
    b /= 1024;
    ++u;
  }
  if (u == 6 && b >= 1024) return fmt::format("{:.3g} EiB", b);
  return u == 0 ? fmt::format("{:.0f} B", b) : fmt::format("{:.3g} {}", b, units[u]);
}

std::string out_of_memory_message() {
  const ResourceLimits l = process_limits();
  return fmt::format(
      "out of memory: the machine (or ulimit -v, the job's memory limit) gave less than the "
      "work needs; lower its size (Number of modes, Plot points, Max tau / Delta tau, the grid or "
      "--locus points) or --max-memory (now {}) to what is free, so that such work is refused "
      "before it starts",
      format_bytes(l.max_memory_bytes));
}

}  // namespace taifun
