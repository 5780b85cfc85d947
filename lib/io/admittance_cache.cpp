#include "io/admittance_cache.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "io/admittance_file.hpp"
#include "io/output.hpp"

namespace taifun::io {

namespace fs = std::filesystem;

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

// The command line of this process (for the provenance of a cache entry).
std::vector<std::string> own_command_line() {
  std::vector<std::string> args;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i] == '\0') {
      args.push_back(all.substr(start, i - start));
      start = i + 1;
    }
  if (args.empty()) args.push_back("taifun");
  return args;
}

void warn(const CacheOptions& o, const std::string& msg) {
  if (o.log) {
    o.log->warning(msg);
    return;
  }
  const std::vector<std::string> args = own_command_line();
  std::cerr << fs::path(args.front()).filename().string() << ": warning: " << msg << "\n";
}

// One mutex per key, so that threads of one process asking for the same table compute it once.
std::shared_ptr<std::mutex> key_mutex(const std::string& key) {
  static std::mutex guard;
  static std::map<std::string, std::weak_ptr<std::mutex>> locks;
  std::lock_guard<std::mutex> lk(guard);
  std::shared_ptr<std::mutex> m = locks[key].lock();
  if (!m) {
    m = std::make_shared<std::mutex>();
    locks[key] = m;
  }
  return m;
}

// Stores `t` at `path` atomically; returns false (with a warning) when it could not be stored.
bool store(const std::string& path, const aero::AdmittanceTable& t,
           const aero::AccuracyOptions& acc, const CacheOptions& o) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  // AtomicOutput's temporary is named after the pid only: a per-call intermediate name keeps
  // two threads of one process apart; both renames are atomic.
  const fs::path part = target.parent_path() / fmt::format(".{}.{}.{}", target.filename().string(),
                                                           ::getpid(), counter.fetch_add(1));
  try {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec)
      throw Error(ErrorKind::Io, target.parent_path().string(),
                  "cannot create the cache directory (" + ec.message() + ")");
    {
      AtomicOutput out(part.string());
      const std::vector<std::string> args = own_command_line();
      std::vector<const char*> argv;
      for (const std::string& a : args) argv.push_back(a.c_str());
      argv.push_back(nullptr);
      write_provenance(out.file(), fs::path(args.front()).filename().string(),
                       static_cast<int>(args.size()), argv.data(), "TAIFUN admittance functions");
      write_admittance(out.file(), t, acc);
      out.commit();
    }
    fs::rename(part, target, ec);
    if (ec) {
      fs::remove(part, ec);
      throw Error(ErrorKind::Io, path, "cannot store the cache entry (" + ec.message() + ")");
    }
    return true;
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(part, ec);
    warn(o, fmt::format("admittance cache: {}; the table is used without being cached", e.what()));
    return false;
  }
}

}  // namespace

std::string cache_dir(const CacheOptions& o) {
  if (!o.dir.empty()) return o.dir;
  if (std::string d = env("TAIFUN_CACHE_DIR"); !d.empty()) return d;
  if (std::string x = env("XDG_CACHE_HOME"); !x.empty() && x.front() == '/')
    return (fs::path(x) / "taifun").string();
  if (std::string h = env("HOME"); !h.empty()) return (fs::path(h) / ".cache" / "taifun").string();
  throw Error(ErrorKind::Io, "cache",
              "no cache directory: set TAIFUN_CACHE_DIR, XDG_CACHE_HOME or HOME");
}

std::string cache_path(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o) {
  return (fs::path(cache_dir(o)) / ("admittance-" + cache_key(spec, acc) + ".h5")).string();
}

aero::AdmittanceTable load_or_compute(const aero::AdmittanceSpec& spec,
                                      const aero::AccuracyOptions& acc, const CacheOptions& o,
                                      std::string* origin) {
  if (!o.enabled) {
    aero::AdmittanceTable t = aero::compute_admittance(spec, acc);
    if (origin) *origin = "computed";
    return t;
  }
  const std::string text = cache_key_text(spec, acc);  // validates the spec
  const std::string key = fnv1a64_hex(text);
  const std::string path = cache_path(spec, acc, o);
  const std::shared_ptr<std::mutex> m = key_mutex(key);
  std::lock_guard<std::mutex> lk(*m);

  std::error_code ec;
  if (fs::exists(path, ec)) {
    try {
      AdmittanceFileInfo info;
      aero::AdmittanceTable t;
      {
        File f = File::open_read(path);
        t = read_admittance(f, &info);
      }
      // An entry written before checksums (admittance schema version 1) cannot be verified:
      // recomputed (and replaced by a checksummed one) like a damaged entry.
      if (!info.checksummed)
        throw Error(ErrorKind::Io, path, "written without checksums (admittance schema version 1)");
      if (info.cache_key != key || info.algorithm_version != kAdmittanceAlgorithmVersion ||
          cache_key_text(t.spec, info.accuracy) != text)
        throw Error(ErrorKind::Io, path,
                    fmt::format("holds the table of other parameters (key {}, wanted {})",
                                info.cache_key, key));
      if (origin) *origin = "cache";
      return t;
    } catch (const std::exception& e) {
      warn(o, fmt::format("admittance cache: unusable entry: {}; recomputing it", e.what()));
    }
  }
  aero::AdmittanceTable t = aero::compute_admittance(spec, acc);
  store(path, t, acc, o);
  if (origin) *origin = "computed";
  return t;
}

}  // namespace taifun::io
