#pragma once
// Claims on the points of a map folder, so that several `taifun-map run` of the same map (two
// shells, two batch jobs on a shared file system) share the work instead of computing every
// point twice. A claim is an exclusive advisory lock (flock) on <points>/.<KEY>.lock, taken
// without waiting by the worker about to compute the point and held until its point file is
// written. The kernel drops the lock when its holder dies (kill -9, a lost node on NFS after
// the lease), so a claim never outlives its process and no stale claim is ever left to clean:
// the lock files stay (a few bytes each; removing them would let two processes lock two
// different files of the same name). The holder's pid is written into the file for messages.
#include <map>
#include <mutex>
#include <string>

namespace taifun::study {

class PointClaims {
 public:
  explicit PointClaims(std::string points_dir);
  PointClaims(const PointClaims&) = delete;
  PointClaims& operator=(const PointClaims&) = delete;
  ~PointClaims();  // releases every claim held

  // True when this process now holds (or already held) the claim of `key`; false when another
  // process holds it. A lock file that cannot be created or locked (a read-only folder, a file
  // system without locks) counts as claimed: the point is computed, as without claims.
  bool try_claim(const std::string& key);
  void release(const std::string& key);
  // The pid written by the process that holds (or last held) the claim of `key`, 0 if unknown.
  long holder(const std::string& key) const;

 private:
  std::string path(const std::string& key) const;
  std::string dir_;
  mutable std::mutex mutex_;
  std::map<std::string, int> held_;  // key -> locked descriptor (-1: claimed without a lock)
};

}  // namespace taifun::study
