#pragma once
// Where a run's admittance tables come from: the cache (io/admittance_cache.hpp), else computed
// (aero::compute_admittance) and stored in the cache. This policy sits above io, which only
// loads and stores tables, and above aero, which only computes them.
#include <memory>
#include <string>

#include "aero/potential/admittance.hpp"
#include "io/admittance_cache.hpp"
#include "stability/boundary.hpp"

namespace taifun::integrate {

// The table for (spec, acc): from the cache, or computed (and stored). `origin` receives
// "cache" or "computed". Disabled cache: computed only, nothing read or written. Within one
// process, concurrent look-ups of the same key are serialised (the second one is a hit).
// Errors of the computation (Error(Input) for an invalid spec) propagate.
aero::AdmittanceTable load_or_compute(const aero::AdmittanceSpec& spec,
                                      const aero::AccuracyOptions& acc, const io::CacheOptions& o,
                                      std::string* origin = nullptr);

// The p-method's store of compressed kernel transforms (stability::TransformStore) in the cache
// of `o` (io/transform_file.hpp: <cache dir>/transform-<key>.h5, the admittance cache's rules);
// nullptr when the cache is disabled. A stored entry that does not match the transform it is
// asked for (KernelTransform::adopt) is a warning and is rebuilt and replaced.
std::shared_ptr<stability::TransformStore> transform_store(const io::CacheOptions& o);

}  // namespace taifun::integrate
