#include "input/physical_scales.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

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

PhysicalScales physical_scales(const Case& c) {
  PhysicalScales s;
  if (!c.dimensioned || !c.derived.available) return s;
  s.available = true;
  s.thickness = c.dimensional.thickness;
  s.edge_a = c.dimensional.edge_a;
  s.edge_b = c.aspect_ratio == 0.0 ? 0.0 : c.dimensional.edge_b;
  s.time_scale = c.derived.time_scale;
  s.bending_stiffness = c.derived.bending_stiffness;
  s.fluid_density = c.dimensional.fluid_density;
  s.speed_of_sound = c.derived.speed_of_sound;
  return s;
}

PhysicalScales scales_for_units(const Case& c, const std::string& units) {
  if (units == "nondimensional") return {};
  if (units != "auto" && units != "si")
    throw Error(ErrorKind::Usage, "--units",
                fmt::format("must be auto, si or nondimensional (got '{}')", units));
  PhysicalScales s = physical_scales(c);
  if (units == "si" && !s.available)
    throw Error(ErrorKind::Usage, "--units",
                "si needs a dimensioned case (Dimensioned values = .true. with the panel's SI "
                "data: Edge a, Edge b, Youngs modulus, Thickness, Structure density and the flow)");
  return s;
}

}  // namespace taifun::input
