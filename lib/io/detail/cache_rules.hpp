#pragma once
// The rules every on-disk cache of io follows (io/admittance_cache.hpp states them): the
// directory check, the warning channel, the never-follow-a-link rule for entries and the
// atomic private store. Shared by the admittance cache (io/admittance_cache.cpp) and the
// transform cache (io/transform_file.cpp) so that both keep exactly the same safety rules;
// what differs is only how an entry is named and how a message says what was not cached.
// Internal to io: the public interfaces are admittance_cache.hpp and transform_file.hpp.
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "io/admittance_cache.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io::cache_detail {

// What a cache is called: its entries are <dir>/<prefix><key>.h5, its messages read
// "<noun>: <what>; <thing> is used without being cached" or "...; <redo>".
struct CacheNames {
  std::string_view prefix;  // "admittance-"
  std::string_view noun;    // "admittance cache"
  std::string_view thing;   // "the table"
  std::string_view redo;    // "recomputing it"
  std::string_view title;   // the CF title of an entry ("TAIFUN admittance functions")
};

// <cache_dir(o)>/<prefix><key>.h5
std::string entry_path(const CacheOptions& o, const CacheNames& n, const std::string& key);

// The entry of (text, key): path set, the directory created (0700) and checked. Error(Io) for
// a directory that is not ours or is group/world-writable; one that cannot be created or used
// is a warning and an unusable entry.
CacheEntry make_entry(std::string text, std::string key, const CacheOptions& o,
                      const CacheNames& n);

// Reads a usable entry with `read` (which throws on anything wrong with it): nothing when there
// is no entry; a non-regular entry (symbolic link, special file) is never opened, and that and
// every exception of `read` is a warning "<noun>: ..., <redo>" and nothing.
template <class T>
std::optional<T> load_entry(const CacheEntry& e, const CacheOptions& o, const CacheNames& n,
                            const std::function<T(const std::string& path)>& read);

// Writes an entry atomically with `write` (on the root of a new private temporary in the same
// directory, after the provenance attributes of this process; renamed onto the entry, which
// replaces a link without following it). False, with a warning, when it could not be stored.
bool store_entry(const CacheEntry& e, const CacheOptions& o, const CacheNames& n,
                 const std::function<void(const Group& root)>& write);

// The warning channel of the caches (o.log, else stderr as "<program>: warning: ...").
void warn(const CacheOptions& o, const std::string& message);

// --- implementation of the template -----------------------------------------------------------
// True when a regular file is at the entry; a non-regular one is warned about (false).
bool regular_entry_present(const CacheEntry& e, const CacheOptions& o, const CacheNames& n);
void warn_unusable(const CacheOptions& o, const CacheNames& n, const std::exception& why);

template <class T>
std::optional<T> load_entry(const CacheEntry& e, const CacheOptions& o, const CacheNames& n,
                            const std::function<T(const std::string& path)>& read) {
  if (!e.usable || !regular_entry_present(e, o, n)) return std::nullopt;
  try {
    return read(e.path);
  } catch (const std::exception& why) {
    warn_unusable(o, n, why);
  }
  return std::nullopt;
}

}  // namespace taifun::io::cache_detail
