#include "atmosphere/standard_atmosphere.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace taifun::atmosphere {

namespace {

// g0 M0 / R* [K/m']: the hydrostatic exponent of every layer.
constexpr double kHydrostatic = kG0 * kMolarMass / kGasConstant;

// Pressure at the top of a layer that starts at (T_b, p_b) and spans dH.
double layer_pressure(double tb, double pb, double lapse, double dh) {
  if (lapse == 0.0) return pb * std::exp(-kHydrostatic * dh / tb);
  return pb * std::pow(tb / (tb + lapse * dh), kHydrostatic / lapse);
}

}  // namespace

double geopotential_altitude(double z) { return kEarthRadius * z / (kEarthRadius + z); }

State us_standard_1976_geopotential(double h) {
  const double h_min = geopotential_altitude(kMinAltitude), h_max = geopotential_altitude(kMaxAltitude);
  if (!(std::isfinite(h) && h >= h_min - 1e-6 && h <= h_max + 1e-6))
    throw Error(ErrorKind::Input, "Altitude",
                fmt::format("the 1976 U.S. Standard Atmosphere is defined for geopotential "
                            "altitudes {:.1f} .. {:.1f} m' (got {})",
                            h_min, h_max, h));
  // Walk up from sea level: each layer's base state is the previous layer at its top.
  double tb = kSeaLevelTemperature, pb = kSeaLevelPressure;
  std::size_t b = 0;
  while (b + 1 < kLayers.size() && h >= kLayers[b + 1].base) {
    const double dh = kLayers[b + 1].base - kLayers[b].base;
    pb = layer_pressure(tb, pb, kLayers[b].lapse, dh);
    tb += kLayers[b].lapse * dh;
    ++b;
  }
  State s;
  s.geopotential_altitude = h;
  s.altitude = kEarthRadius * h / (kEarthRadius - h);
  s.layer = static_cast<int>(b);
  const double dh = h - kLayers[b].base;  // < 0 only below sea level (layer 0 continued)
  s.temperature = tb + kLayers[b].lapse * dh;
  s.pressure = layer_pressure(tb, pb, kLayers[b].lapse, dh);
  s.density = s.pressure * kMolarMass / (kGasConstant * s.temperature);
  s.speed_of_sound = std::sqrt(kGamma * kGasConstant * s.temperature / kMolarMass);
  return s;
}

State us_standard_1976(double z) {
  if (!(std::isfinite(z) && z >= kMinAltitude && z <= kMaxAltitude))
    throw Error(ErrorKind::Input, "Altitude",
                fmt::format("the 1976 U.S. Standard Atmosphere is defined for {} .. {} m "
                            "(geometric) (got {})",
                            kMinAltitude, kMaxAltitude, z));
  State s = us_standard_1976_geopotential(geopotential_altitude(z));
  s.altitude = z;
  return s;
}

}  // namespace taifun::atmosphere
