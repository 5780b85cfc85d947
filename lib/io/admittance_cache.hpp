#pragma once
// On-disk cache of admittance tables (docs/admittance.md): where the entries are, and loading
// and storing them. A table is stored once per set of defining parameters as
// <dir>/admittance-<cache_key>.h5 (io/admittance_file.hpp) and served to every later run with
// the same parameters. The policy (load, else compute and store) is integrate::load_or_compute
// (cache/policy.hpp): io only reads and writes tables, it computes none.
//  * A hit is read and verified (read_admittance, and the stored parameters must equal the
//    wanted ones); a corrupt, truncated or mismatching entry is reported as a warning and
//    recomputed (and replaced), never used.
//  * A miss is computed (by the caller) and stored atomically (written to a
//    temporary in the same directory and renamed), so concurrent runs never see a partial table;
//    the directory is created (mode 0700). A failure to store is a warning: the computed table
//    is returned. Entries are private (0600).
//  * The directory must be ours (or root's) and not group- or world-writable, as ssh asks of
//    ~/.ssh: otherwise the run is refused (Error Io), since anyone who can write there can plant
//    a table. An entry that is a symbolic link (or not a regular file) is never followed: it is
//    a miss with a warning and is replaced by a regular entry.
#include <optional>
#include <string>

#include "aero/potential/admittance.hpp"

namespace taifun {
class Log;
}

namespace taifun::io {

struct CacheOptions {
  bool enabled = true;
  std::string dir;     // empty: ${TAIFUN_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/taifun}
  Log* log = nullptr;  // warnings go here; nullptr: stderr ("<program>: warning: ...")
};

// The directory used for `o` (not created). Empty variables count as unset; XDG_CACHE_HOME is
// used only when absolute; a relative TAIFUN_CACHE_DIR is Error(Usage). Throws Error(Io,
// "cache", ...) when none of dir, TAIFUN_CACHE_DIR,
// XDG_CACHE_HOME and HOME is set.
std::string cache_dir(const CacheOptions& o);

// <cache_dir(o)>/admittance-<cache_key(spec, acc)>.h5
std::string cache_path(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o);

// The entry of (spec, acc) in the cache of `o`.
struct CacheEntry {
  std::string text;     // cache_key_text(spec, acc)
  std::string key;      // its hash, cache_key(spec, acc)
  std::string path;     // cache_path(spec, acc, o)
  bool usable = false;  // the directory exists (created if needed) and is safe
};

// The entry (spec validated: Error(Input) for an invalid spec). Creates the directory (0700)
// and checks it: Error(Io) for one that is not ours or is group/world-writable; a directory
// that cannot be created is a warning and an unusable entry (the table is then not cached).
CacheEntry cache_entry(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o);

// The stored table of a usable entry, verified (checksums and the stored parameters); nothing
// when there is none. A corrupt, truncated, mismatching or non-regular entry is a warning and
// nothing (the caller recomputes it and stores it over the entry).
std::optional<aero::AdmittanceTable> cache_load(const CacheEntry& entry, const CacheOptions& o);

// Stores `t` (computed with `acc`) at the entry atomically (private temporary renamed onto it);
// false, with a warning, when it could not be stored.
bool cache_store(const CacheEntry& entry, const aero::AdmittanceTable& t,
                 const aero::AccuracyOptions& acc, const CacheOptions& o);

// The warning channel of the cache (o.log, else stderr as "<program>: warning: ...").
void cache_warning(const CacheOptions& o, const std::string& message);

}  // namespace taifun::io
