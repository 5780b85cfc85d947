#include "io/admittance_cache.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "io/admittance_file.hpp"
#include "io/detail/cache_rules.hpp"
#include "h5/output.hpp"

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

// Creates the cache directory (0700, parents as usual) and checks that nobody else can plant
// entries in it, as ssh does with ~/.ssh: it must be a directory owned by us (or root) and not
// group- or world-writable. Anything else is refused (Error Io): a planted table would be served
// as ours. Returns why the directory cannot be created or used (empty when it is usable): that
// is only a warning, the table is then computed and not stored.
std::string check_cache_dir(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno != ENOENT && errno != ENOTDIR)
      return fmt::format("{}: cannot use the cache directory ({})", dir, std::strerror(errno));
    const fs::path parent = fs::path(dir).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec)
      return fmt::format("{}: cannot create the cache directory ({})", parent.string(),
                         ec.message());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
      return fmt::format("{}: cannot create the cache directory ({})", dir, std::strerror(errno));
    if (::stat(dir.c_str(), &st) != 0)
      return fmt::format("{}: cannot use the cache directory ({})", dir, std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode))
    throw Error(ErrorKind::Io, dir, "the cache directory is not a directory");
  if (st.st_uid != ::geteuid() && st.st_uid != 0)
    throw Error(ErrorKind::Io, dir,
                fmt::format("refusing the cache directory: owned by uid {}, not by you (uid {}); "
                            "use --cache-dir or --no-cache",
                            st.st_uid, ::geteuid()));
  if ((st.st_mode & 022) != 0)
    throw Error(ErrorKind::Io, dir,
                fmt::format("refusing the cache directory: group- or world-writable (mode {:04o}); "
                            "chmod go-w it, or use --cache-dir or --no-cache",
                            st.st_mode & 07777));
  return "";
}

// The names of the admittance cache (its messages are what they always were).
constexpr cache_detail::CacheNames kAdmittanceNames{"admittance-", "admittance cache", "the table",
                                                    "recomputing it",
                                                    "TAIFUN admittance functions"};

}  // namespace

namespace cache_detail {

void warn(const CacheOptions& o, const std::string& msg) {
  if (o.log) {
    o.log->warning(msg);
    return;
  }
  const std::vector<std::string> args = own_command_line();
  std::cerr << fs::path(args.front()).filename().string() << ": warning: " << msg << "\n";
}

std::string entry_path(const CacheOptions& o, const CacheNames& n, const std::string& key) {
  return (fs::path(cache_dir(o)) / (std::string(n.prefix) + key + ".h5")).string();
}

CacheEntry make_entry(std::string text, std::string key, const CacheOptions& o,
                      const CacheNames& n) {
  CacheEntry e;
  e.text = std::move(text);
  e.key = std::move(key);
  e.path = entry_path(o, n, e.key);
  if (const std::string why = check_cache_dir(cache_dir(o)); !why.empty()) {
    warn(o, fmt::format("{}: {}; {} is used without being cached", n.noun, why, n.thing));
    return e;
  }
  e.usable = true;
  return e;
}

bool regular_entry_present(const CacheEntry& e, const CacheOptions& o, const CacheNames& n) {
  struct stat st {};
  if (::lstat(e.path.c_str(), &st) != 0) return false;
  if (!S_ISREG(st.st_mode)) {
    // Never followed or opened: a link could point at an entry the user did not compute, a FIFO
    // would block the open. The entry is recomputed and replaced by a regular entry (rename
    // does not follow a link and replaces a FIFO).
    warn(o, fmt::format("{}: {} is {}, not a regular file; not used, {}", n.noun, e.path,
                        S_ISLNK(st.st_mode)    ? "a symbolic link"
                        : S_ISFIFO(st.st_mode) ? "a FIFO"
                                               : "special",
                        n.redo));
    return false;
  }
  // Entries are written 0600 by this user; another owner or mode means someone else wrote or
  // changed it (as ssh treats a key file): not used, recomputed and replaced by a private one.
  if (st.st_uid != ::geteuid() || (st.st_mode & 077) != 0) {
    warn(o, fmt::format("{}: {} is {} (mode {:04o}); entries are private to their owner (0600): "
                        "not used, {}",
                        n.noun, e.path,
                        st.st_uid != ::geteuid()
                            ? fmt::format("owned by uid {}, not by you (uid {})", st.st_uid,
                                          ::geteuid())
                            : std::string("readable or writable by others"),
                        st.st_mode & 07777, n.redo));
    return false;
  }
  return true;
}

void warn_unusable(const CacheOptions& o, const CacheNames& n, const std::exception& why) {
  warn(o, fmt::format("{}: unusable entry: {}; {}", n.noun, why.what(), n.redo));
}

bool store_entry(const CacheEntry& e, const CacheOptions& o, const CacheNames& n,
                 const std::function<void(const Group& root)>& write) {
  try {
    OutputOptions oo;
    oo.private_file = true;
    oo.replace_special = true;  // a FIFO at the entry is replaced, never written into
    AtomicOutput out(e.path, oo);
    const std::vector<std::string> args = own_command_line();
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    argv.push_back(nullptr);
    write_provenance(out.file(), fs::path(args.front()).filename().string(),
                     static_cast<int>(args.size()), argv.data(), n.title);
    write(out.file());
    out.commit();
    return true;
  } catch (const Error& err) {
    warn(o, fmt::format("{}: {}; {} is used without being cached", n.noun, err.what(), n.thing));
    return false;
  }
}

}  // namespace cache_detail

bool cache_store(const CacheEntry& entry, const aero::AdmittanceTable& t,
                 const aero::AccuracyOptions& acc, const CacheOptions& o) {
  return cache_detail::store_entry(entry, o, kAdmittanceNames,
                                   [&](const Group& root) { write_admittance(root, t, acc); });
}

std::string cache_dir(const CacheOptions& o) {
  if (!o.dir.empty()) return o.dir;
  if (std::string d = env("TAIFUN_CACHE_DIR"); !d.empty()) {
    // Relative, it would name another directory in every working directory (as XDG says of
    // its own variables); the user means one place.
    if (d.front() != '/')
      throw Error(ErrorKind::Usage, "TAIFUN_CACHE_DIR",
                  fmt::format("must be an absolute path (got '{}')", d));
    return d;
  }
  if (std::string x = env("XDG_CACHE_HOME"); !x.empty() && x.front() == '/')
    return (fs::path(x) / "taifun").string();
  if (std::string h = env("HOME"); !h.empty()) return (fs::path(h) / ".cache" / "taifun").string();
  throw Error(ErrorKind::Io, "cache",
              "no cache directory: set TAIFUN_CACHE_DIR, XDG_CACHE_HOME or HOME");
}

std::string cache_path(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o) {
  return cache_detail::entry_path(o, kAdmittanceNames, cache_key(spec, acc));
}

void cache_warning(const CacheOptions& o, const std::string& message) {
  cache_detail::warn(o, message);
}

CacheEntry cache_entry(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o) {
  std::string text = cache_key_text(spec, acc);  // validates the spec
  std::string key = fnv1a64_hex(text);
  return cache_detail::make_entry(std::move(text), std::move(key), o, kAdmittanceNames);
}

std::optional<aero::AdmittanceTable> cache_load(const CacheEntry& entry, const CacheOptions& o) {
  return cache_detail::load_entry<aero::AdmittanceTable>(
      entry, o, kAdmittanceNames, [&](const std::string& path) {
        AdmittanceFileInfo info;
        aero::AdmittanceTable t;
        {
          File f = File::open_read(path, "", false);
          t = read_admittance(f, &info);
        }
        // An entry written before checksums (admittance schema version 1) cannot be verified:
        // recomputed (and replaced by a checksummed one) like a damaged entry.
        if (!info.checksummed)
          throw Error(ErrorKind::Io, path,
                      "written without checksums (admittance schema version 1)");
        if (info.cache_key != entry.key || info.algorithm_version != kAdmittanceAlgorithmVersion ||
            cache_key_text(t.spec, info.accuracy) != entry.text)
          throw Error(ErrorKind::Io, path,
                      fmt::format("holds the table of other parameters (key {}, wanted {})",
                                  info.cache_key, entry.key));
        return t;
      });
}

}  // namespace taifun::io
