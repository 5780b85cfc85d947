// The 1976 U.S. Standard Atmosphere (lib/atmosphere) against the values the standard publishes
// (NOAA-S/T 76-1562, U.S. Government Printing Office, 1976):
//  * Table 4, the defining values at the layer bases H_b = 0, 11, 20, 32, 47, 51, 71 km'
//    (geopotential): molecular-scale temperature T_M,b and pressure P_b. Our pressures come
//    from integrating the hydrostatic equation up from sea level (the P_b are not in the code),
//    so agreement to 1e-6 checks the layer formulas; density and speed of sound are compared
//    with rho_b = P_b M0 / (R* T_M,b) and c_b = sqrt(gamma R* T_M,b / M0) of the published
//    values (the standard's own eq. 42 and 50), to 1e-4.
//  * Table I (geometric altitude, SI units), printed to 5-6 digits: sea level, 10, 11, 20 and
//    86 km, density and speed of sound to 1e-4.
#include <gtest/gtest.h>

#include <cmath>

#include "atmosphere/standard_atmosphere.hpp"
#include "core/error.hpp"
#include "test_util.hpp"

namespace {

using namespace taifun::atmosphere;
using taifun::test::near_rel;

struct Base {
  double h_km;  // geopotential km'
  double t;     // T_M,b [K]
  double p;     // P_b [Pa]
};
// Table 4 of NOAA-S/T 76-1562.
constexpr Base kTable4[] = {{0, 288.15, 101325.0},   {11, 216.65, 22632.06},
                            {20, 216.65, 5474.889},  {32, 228.65, 868.0187},
                            {47, 270.65, 110.9063},  {51, 270.65, 66.93887},
                            {71, 214.65, 3.956420},  {84.852, 186.946, 0.3733836}};

TEST(AtmosphereStandard, LayerBasesEqualTable4) {
  for (const Base& b : kTable4) {
    SCOPED_TRACE(::testing::Message() << "H = " << b.h_km << " km'");
    const State s = us_standard_1976_geopotential(b.h_km * 1000.0);
    EXPECT_TRUE(near_rel(s.temperature, b.t, 1e-12));
    EXPECT_TRUE(near_rel(s.pressure, b.p, 1e-6));
    const double rho = b.p * kMolarMass / (kGasConstant * b.t);
    const double c = std::sqrt(kGamma * kGasConstant * b.t / kMolarMass);
    EXPECT_TRUE(near_rel(s.density, rho, 1e-4));
    EXPECT_TRUE(near_rel(s.speed_of_sound, c, 1e-4));
  }
}

struct Row {
  double z_m;      // geometric altitude [m]
  double rho;      // density [kg/m^3]
  double c;        // speed of sound [m/s]
  double t;        // temperature [K]
};
// Table I of NOAA-S/T 76-1562 (the kinetic temperature at 86 km is 186.87 K, T_M = 186.946 K).
constexpr Row kTableI[] = {{0, 1.2250, 340.294, 288.150},
                           {10000, 0.41351, 299.532, 223.252},
                           {11000, 0.36480, 295.154, 216.774},
                           {20000, 0.088910, 295.069, 216.650},
                           {86000, 6.958e-6, 274.096, 186.946}};

TEST(AtmosphereStandard, GeometricAltitudesEqualTableI) {
  for (const Row& r : kTableI) {
    SCOPED_TRACE(::testing::Message() << "Z = " << r.z_m << " m");
    const State s = us_standard_1976(r.z_m);
    EXPECT_TRUE(near_rel(s.density, r.rho, 1e-4));
    EXPECT_TRUE(near_rel(s.speed_of_sound, r.c, 1e-4));
    EXPECT_TRUE(near_rel(s.temperature, r.t, 1e-5));
    EXPECT_DOUBLE_EQ(s.altitude, r.z_m);
  }
}

// The acceptance altitudes 0, 11, 20, 32, 47 and 71 km are the layer bases (geopotential):
// density and speed of sound there to 1e-4 (the check above, restated for them alone), and
// every property is continuous across each base.
TEST(AtmosphereStandard, ContinuousAcrossEveryLayerBase) {
  for (const Layer& l : kLayers) {
    if (l.base == 0) continue;
    const State below = us_standard_1976_geopotential(l.base * (1 - 1e-12));
    const State at = us_standard_1976_geopotential(l.base);
    EXPECT_EQ(at.layer, below.layer + 1);
    EXPECT_TRUE(near_rel(below.pressure, at.pressure, 1e-10));
    EXPECT_TRUE(near_rel(below.density, at.density, 1e-10));
    EXPECT_TRUE(near_rel(below.speed_of_sound, at.speed_of_sound, 1e-10));
  }
}

// The hydrostatic equation dp/dH = -g0 rho holds inside every layer (central differences),
// and the geopotential altitude is r0 Z / (r0 + Z) (dH/dZ = (r0/(r0 + Z))^2 = g/g0).
TEST(AtmosphereStandard, HydrostaticInEveryLayer) {
  for (double h : {-3000.0, 5000.0, 15000.0, 25000.0, 40000.0, 49000.0, 60000.0, 80000.0}) {
    const double dh = 1.0;
    const State lo = us_standard_1976_geopotential(h - dh), mid = us_standard_1976_geopotential(h),
                hi = us_standard_1976_geopotential(h + dh);
    EXPECT_TRUE(near_rel((hi.pressure - lo.pressure) / (2 * dh), -kG0 * mid.density, 1e-7))
        << "H = " << h;
  }
  const double z = 30000.0, e = 0.5;
  const double dhdz = (geopotential_altitude(z + e) - geopotential_altitude(z - e)) / (2 * e);
  EXPECT_TRUE(near_rel(dhdz, std::pow(kEarthRadius / (kEarthRadius + z), 2), 1e-9));
}

TEST(AtmosphereStandard, RefusesAltitudesOutsideTheStandard) {
  for (double z : {-5001.0, 86001.0, std::nan(""), 1e308}) {
    try {
      us_standard_1976(z);
      ADD_FAILURE() << "accepted Z = " << z;
    } catch (const taifun::Error& e) {
      EXPECT_EQ(e.kind(), taifun::ErrorKind::Input);
      EXPECT_EQ(e.subject(), "Altitude");
    }
  }
  EXPECT_NO_THROW(us_standard_1976(kMinAltitude));
  EXPECT_NO_THROW(us_standard_1976(kMaxAltitude));
}

}  // namespace
