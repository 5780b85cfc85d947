#include "input/physical_scales.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "input/config.hpp"

namespace taifun::input {

double PhysicalScales::hertz(double omega_tau) const {
  return omega_tau / (2.0 * std::numbers::pi * time_scale);
}

double PhysicalScales::dynamic_pressure(double lambda) const {
  return lambda * bending_stiffness / (2.0 * edge_a * edge_a * edge_a);
}

double PhysicalScales::flow_speed(double lambda) const {
  return std::sqrt(2.0 * dynamic_pressure(lambda) / fluid_density);
}

double PhysicalScales::lambda_of(double q) const {
  return 2.0 * q * edge_a * edge_a * edge_a / bending_stiffness;
}

double PhysicalScales::mu_of(double rho) const { return rho * edge_a / mass_per_area; }

PhysicalScales scales_for_units(const Configuration& c, const std::string& units) {
  if (units == "nondimensional") return {};
  if (units != "auto" && units != "si")
    throw Error(ErrorKind::Usage, "--units",
                fmt::format("must be auto, si or nondimensional (got '{}')", units));
  if (units == "si" && !c.si.available)
    throw Error(ErrorKind::Usage, "--units",
                "si needs a dimensioned case (Dimensioned values = .true. with the panel's SI "
                "data: Edge a, Edge b, Youngs modulus, Thickness, Structure density and the flow)");
  return c.si;
}

}  // namespace taifun::input
