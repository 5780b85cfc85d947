#include "integrate/admittance_tables.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <optional>

namespace taifun::integrate {

namespace {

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

aero::AdmittanceTable computed(const aero::AdmittanceSpec& spec, const aero::AccuracyOptions& acc,
                               std::string* origin) {
  aero::AdmittanceTable t = aero::compute_admittance(spec, acc);
  if (origin) *origin = "computed";
  return t;
}

}  // namespace

aero::AdmittanceTable load_or_compute(const aero::AdmittanceSpec& spec,
                                      const aero::AccuracyOptions& acc, const io::CacheOptions& o,
                                      std::string* origin) {
  if (!o.enabled) return computed(spec, acc, origin);
  const io::CacheEntry entry = io::cache_entry(spec, acc, o);
  const std::shared_ptr<std::mutex> m = key_mutex(entry.key);
  std::lock_guard<std::mutex> lk(*m);
  if (!entry.usable) return computed(spec, acc, origin);
  if (std::optional<aero::AdmittanceTable> t = io::cache_load(entry, o)) {
    if (origin) *origin = "cache";
    return std::move(*t);
  }
  aero::AdmittanceTable t = computed(spec, acc, origin);
  io::cache_store(entry, t, acc, o);
  return t;
}

}  // namespace taifun::integrate
