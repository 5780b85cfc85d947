// Trajectory rows t [s], M, Z [m] (trajectory::Scaling::altitude): each row's flow from the 1976
// U.S. Standard Atmosphere, lambda = rho (M c)^2 a^3 / D and mu = rho a / m, by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "atmosphere/standard_atmosphere.hpp"
#include "core/error.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

using namespace taifun;

namespace {

trajectory::Scaling skin_panel() {
  trajectory::Scaling s;
  s.dimensional = true;
  s.altitude = true;
  s.edge_a = 0.5;
  s.bending_stiffness = 70e9 * 0.002 * 0.002 * 0.002 / (12 * (1 - 0.33 * 0.33));
  s.mass_per_area = 2700 * 0.002;
  return s;
}

}  // namespace

TEST(TrajectoryAltitude, EachRowFromTheStandardAtmosphere) {
  trajectory::Trajectory t = trajectory::parse(
      "t M Z\n60 1.3 8000\n75 2.0 13000\n90 3.0 20000\n", "climb.traj", 2);
  const trajectory::Scaling s = skin_panel();
  trajectory::apply(t, s);
  const double t0 = std::sqrt(s.mass_per_area * std::pow(s.edge_a, 4) / s.bending_stiffness);
  const double z[3] = {8000, 13000, 20000}, m[3] = {1.3, 2.0, 3.0}, time[3] = {60, 75, 90};
  for (int i = 0; i < 3; ++i) {
    const atmosphere::State a = atmosphere::us_standard_1976(z[i]);
    const double lambda = a.density * std::pow(m[i] * a.speed_of_sound, 2) *
                          std::pow(s.edge_a, 3) / s.bending_stiffness;
    EXPECT_TRUE(test::near_rel(t.lambda[i], lambda, 1e-12)) << "row " << i;
    EXPECT_TRUE(test::near_rel(t.mu[i], a.density * s.edge_a / s.mass_per_area, 1e-12));
    EXPECT_NEAR(t.tau[i], (time[i] - 60) / t0, 1e-12 * t.tau.back());
    EXPECT_EQ(t.altitude[i], z[i]);
    EXPECT_TRUE(test::near_rel(t.pressure_pa[i], 0.5 * a.density * std::pow(m[i] * a.speed_of_sound, 2), 1e-12));
  }
  EXPECT_EQ(t.start, 60);
  EXPECT_EQ(t.time_s.front(), 60);
}

TEST(TrajectoryAltitude, AnAltitudeOutsideTheStandardNamesItsRow) {
  trajectory::Trajectory t =
      trajectory::parse("t M Z\n0 1.3 8000\n10 2.0 90000\n", "high.traj", 2);
  try {
    trajectory::apply(t, skin_panel());
    ADD_FAILURE() << "Z = 90 km accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(e.location().line, 3);
    EXPECT_NE(e.reason().find("86000"), std::string::npos) << e.what();
  }
}
