#pragma once
// Where a run's admittance tables come from: the cache (io/admittance_cache.hpp), else computed
// (aero::compute_admittance) and stored in the cache. This policy sits above io, which only
// loads and stores tables, and above aero, which only computes them.
#include <string>

#include "aero/potential/admittance.hpp"
#include "io/admittance_cache.hpp"

namespace taifun::integrate {

// The table for (spec, acc): from the cache, or computed (and stored). `origin` receives
// "cache" or "computed". Disabled cache: computed only, nothing read or written. Within one
// process, concurrent look-ups of the same key are serialised (the second one is a hit).
// Errors of the computation (Error(Input) for an invalid spec) propagate.
aero::AdmittanceTable load_or_compute(const aero::AdmittanceSpec& spec,
                                      const aero::AccuracyOptions& acc, const io::CacheOptions& o,
                                      std::string* origin = nullptr);

}  // namespace taifun::integrate
