#include "cache/policy.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "io/transform_file.hpp"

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

class DiskTransformStore final : public stability::TransformStore {
 public:
  explicit DiskTransformStore(const io::CacheOptions& o) : o_(o) {}
  bool load(const aero::AdmittanceSpec& spec, const aero::KernelTransform& q) override {
    const io::CacheEntry e = entry(spec, q);
    if (!e.usable) return false;
    std::optional<io::TransformForms> forms = io::transform_cache_load(e, o_);
    if (!forms) return false;
    std::string why;
    try {
      why = q.adopt(std::make_unique<const aero::CompressedTransform>(forms->coarse),
                    std::make_unique<const aero::CompressedTransform>(forms->fine));
    } catch (const Error& err) {
      why = err.what();
    }
    if (why.empty()) return true;
    io::cache_warning(o_, "transform cache: " + e.path + " does not match the transform (" + why +
                              "); rebuilding it");
    return false;
  }
  void store(const aero::AdmittanceSpec& spec, const aero::KernelTransform& q) override {
    const io::CacheEntry e = entry(spec, q);
    if (!e.usable) return;
    const io::TransformForms forms{q.compressed().form(), q.compressed_fine().form()};
    io::transform_cache_store(e, spec, q.accuracy(), q.points_per_piece(), forms, o_);
  }

 private:
  io::CacheEntry entry(const aero::AdmittanceSpec& spec, const aero::KernelTransform& q) const {
    return io::transform_cache_entry(spec, q.accuracy(), q.points_per_piece(), o_);
  }
  io::CacheOptions o_;
};

}  // namespace

std::shared_ptr<stability::TransformStore> transform_store(const io::CacheOptions& o) {
  if (!o.enabled) return nullptr;
  return std::make_shared<DiskTransformStore>(o);
}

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
