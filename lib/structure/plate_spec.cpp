#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "structure/plate.hpp"

namespace taifun::structure {

void PlateSpec::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  basis().validate();
  if (!(poisson > -1 && poisson < 0.5))
    bad("poisson", fmt::format("must be > -1 and < 0.5 (got {})", poisson));
  const std::pair<const char*, double> finite[] = {{"prestress_x", prestress_x},
                                                    {"prestress_y", prestress_y},
                                                    {"pressure", pressure},
                                                    {"damping", damping}};
  for (const auto& [name, v] : finite)
    if (!std::isfinite(v)) bad(name, fmt::format("must be finite (got {})", v));
  if (stress_terms_x < 0 || stress_terms_y < 0)
    bad("stress_terms_x", fmt::format("must be >= 0 (got {}, {})", stress_terms_x, stress_terms_y));
}

}  // namespace taifun::structure
