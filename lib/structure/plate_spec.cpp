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

double bending_stiffness(double youngs_modulus, double thickness, double poisson) {
  const double h = thickness;
  return youngs_modulus * h * h * h / (12.0 * (1.0 - poisson * poisson));
}

double longest_period_bound(const PlateSpec& spec) {
  constexpr double kPi = 3.14159265358979323846;
  const double r = spec.aspect_ratio;
  return 2.0 / (kPi * (1.0 + r * r));  // 2 pi / (pi^2 (1 + r^2))
}

}  // namespace taifun::structure
