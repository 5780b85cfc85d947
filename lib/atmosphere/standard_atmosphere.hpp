#pragma once
// The U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, NASA TM-X-74335) from sea level (and
// down to -5 km) to 86 km geometric altitude: the flight condition of a panel given by its
// altitude (docs/atmosphere.md). The standard is defined by seven layers in geopotential
// altitude H with a linear molecular-scale temperature T_M(H) = T_b + L_b (H - H_b) and the
// hydrostatic equation dp/dH = -g0 rho, rho = p M0 / (R* T_M), integrated layer by layer:
//   L_b != 0:  p = p_b (T_b / T_M)^(g0 M0 / (R* L_b))
//   L_b == 0:  p = p_b exp(-g0 M0 (H - H_b) / (R* T_b))
// with H = r0 Z / (r0 + Z) from the geometric altitude Z (g = g0 (r0 / (r0 + Z))^2), and the
// speed of sound c = sqrt(gamma R* T_M / M0), gamma = 1.4. The layer-base pressures p_b are not
// tabulated here: each is the previous layer's formula at its top, so the test against the
// standard's published p_b (its Table 4) checks the integration.
#include <array>

namespace taifun::atmosphere {

// The constants of the standard (section 1.2 and Table 4 of NOAA-S/T 76-1562).
inline constexpr double kG0 = 9.80665;            // g0 [m/s^2]
inline constexpr double kGasConstant = 8.31432e3;  // R* [J/(kmol K)] (the standard's value)
inline constexpr double kMolarMass = 28.9644;      // M0 [kg/kmol], sea-level air
inline constexpr double kEarthRadius = 6356766.0;  // r0 [m], for the geopotential altitude
inline constexpr double kGamma = 1.4;              // ratio of specific heats
inline constexpr double kSpecificGasConstant = kGasConstant / kMolarMass;  // R = 287.0531 J/(kg K)
inline constexpr double kSeaLevelTemperature = 288.15;  // T0 [K]
inline constexpr double kSeaLevelPressure = 101325.0;   // p0 [Pa]
inline constexpr double kMinAltitude = -5000.0;         // Z [m]: the standard's lowest table row
inline constexpr double kMaxAltitude = 86000.0;         // Z [m]: top of the seven layers

struct Layer {
  double base;   // H_b [m'], geopotential
  double lapse;  // L_b [K/m']
};
// The seven layers (Table 4): bases 0, 11, 20, 32, 47, 51, 71 km', lapse rates -6.5, 0, +1.0,
// +2.8, 0, -2.8, -2.0 K/km'; the last ends at 84.852 km' (Z = 86 km).
inline constexpr std::array<Layer, 7> kLayers = {{{0.0, -6.5e-3},
                                                  {11000.0, 0.0},
                                                  {20000.0, 1.0e-3},
                                                  {32000.0, 2.8e-3},
                                                  {47000.0, 0.0},
                                                  {51000.0, -2.8e-3},
                                                  {71000.0, -2.0e-3}}};

struct State {
  double altitude = 0;              // Z, geometric [m]
  double geopotential_altitude = 0; // H [m']
  int layer = 0;                    // 0..6, the index into kLayers
  // Molecular-scale temperature T_M [K]; equal to the kinetic temperature below 80 km (above,
  // T = T_M M/M0 is lower by at most 0.042 % at 86 km; p, rho and c depend on T_M only).
  double temperature = 0;
  double pressure = 0;        // p [Pa]
  double density = 0;         // rho [kg/m^3]
  double speed_of_sound = 0;  // c [m/s]
};

// H = r0 Z / (r0 + Z) [m'] for the geometric altitude Z [m].
double geopotential_altitude(double altitude);

// The standard atmosphere at the geometric altitude Z [m]; Error(Input, "Altitude") outside
// [kMinAltitude, kMaxAltitude] or for a non-finite Z.
State us_standard_1976(double altitude);
// The same at a geopotential altitude H [m'] (the layer bases are at whole km').
State us_standard_1976_geopotential(double geopotential);

}  // namespace taifun::atmosphere
