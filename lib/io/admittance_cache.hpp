#pragma once
// On-disk cache of admittance tables (docs/admittance.md). A table is stored once per set of
// defining parameters as <dir>/admittance-<cache_key>.h5 (io/admittance_file.hpp) and served to
// every later run with the same parameters.
//  * A hit is read and verified (read_admittance, and the stored parameters must equal the
//    wanted ones); a corrupt, truncated or mismatching entry is reported as a warning and
//    recomputed (and replaced), never used.
//  * A miss is computed with aero::compute_admittance and stored atomically (written to a
//    temporary in the same directory and renamed), so concurrent runs never see a partial table;
//    the directory is created (mode 0700). A failure to store is a warning: the computed table
//    is returned. Entries are private (0600).
//  * The directory must be ours (or root's) and not group- or world-writable, as ssh asks of
//    ~/.ssh: otherwise the run is refused (Error Io), since anyone who can write there can plant
//    a table. An entry that is a symbolic link (or not a regular file) is never followed: it is
//    a miss with a warning and is replaced by a regular entry.
//  * Within one process, concurrent look-ups of the same key are serialised (the second one is
//    a hit).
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
// used only when absolute. Throws Error(Io, "cache", ...) when none of dir, TAIFUN_CACHE_DIR,
// XDG_CACHE_HOME and HOME is set.
std::string cache_dir(const CacheOptions& o);

// <cache_dir(o)>/admittance-<cache_key(spec, acc)>.h5
std::string cache_path(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                       const CacheOptions& o);

// The table for (spec, acc): from the cache, or computed (and stored). `origin` receives
// "cache" or "computed". Disabled cache: computed only, nothing read or written.
// Errors of the computation (Error(Input) for an invalid spec) propagate.
aero::AdmittanceTable load_or_compute(const aero::AdmittanceSpec& spec,
                                      const aero::AccuracyOptions& acc, const CacheOptions& o,
                                      std::string* origin = nullptr);

}  // namespace taifun::io
