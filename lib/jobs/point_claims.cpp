#include "jobs/point_claims.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

namespace taifun::study {

PointClaims::PointClaims(std::string points_dir) : dir_(std::move(points_dir)) {}

PointClaims::~PointClaims() {
  for (const auto& [key, fd] : held_)
    if (fd >= 0) ::close(fd);  // closing drops the lock
}

std::string PointClaims::path(const std::string& key) const {
  return (std::filesystem::path(dir_) / ("." + key + ".lock")).string();
}

bool PointClaims::try_claim(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (held_.count(key)) return true;
  // O_NOFOLLOW | O_NONBLOCK: a link or FIFO planted at the name is never followed or waited on.
  const int fd =
      ::open(path(key).c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    held_[key] = -1;
    return true;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == EWOULDBLOCK) return false;
    held_[key] = -1;  // no locks on this file system: compute it
    return true;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) {
    const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
    (void)w;  // the pid is only for messages
  }
  held_[key] = fd;
  return true;
}

void PointClaims::release(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = held_.find(key);
  if (it == held_.end()) return;
  if (it->second >= 0) ::close(it->second);
  held_.erase(it);
}

long PointClaims::holder(const std::string& key) const {
  const int fd = ::open(path(key).c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[32] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  return n > 0 ? std::strtol(buf, nullptr, 10) : 0;
}

}  // namespace taifun::study
