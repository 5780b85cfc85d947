// The plate with elastically restrained edges (docs/structure.md "Elastically restrained
// edges"): the limits k -> 0 (pinned) and k -> infinity (clamped) and the natural frequencies
// against an independent Galerkin with the exact restrained-beam eigenfunctions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "stability/linear.hpp"
#include "structure/plate.hpp"

using taifun::modes::Edge;
using taifun::structure::PlateModel;
using taifun::structure::PlateSpec;
namespace {
constexpr double kPi = std::numbers::pi;

PlateSpec elastic(double r, int nx, int ny, double kx, double ky) {
  PlateSpec s;
  s.poisson = 0.3;
  s.edges = Edge::Elastic;
  s.stiffness_x = kx;
  s.stiffness_y = r > 0 ? ky : 0.0;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = ny;
  s.nonlinear = false;
  return s;
}
}  // namespace

TEST(StructureElastic, ZeroStiffnessIsThePinnedPlateExactly) {
  PlateSpec pinned = elastic(1.0, 5, 3, 0.0, 0.0);
  pinned.edges = Edge::Pinned;
  const PlateModel a(elastic(1.0, 5, 3, 0.0, 0.0)), b(pinned);
  EXPECT_EQ(a.stiffness(), b.stiffness());
  EXPECT_EQ(a.mass(), b.mass());
  const Eigen::VectorXd w = taifun::stability::natural_frequencies(a);
  EXPECT_NEAR(w(0), 2 * kPi * kPi, 1e-10);  // omega_11 = pi^2 (1 + r^2)
}

TEST(StructureElastic, NaturalFrequenciesMatchTheExactBeamFunctionGalerkin) {
  // scripts/reference/elastic_plate_frequencies.py: Galerkin with 8 x 8 products of the exact
  // restrained-beam eigenfunctions (hyperbolic form), 400-point Gauss, its own code. They agree
  // to 5e-7: the Ritz accuracy of the family (tests/modes_elastic_test.cpp).
  struct Case {
    double r, kx, ky;
    std::vector<double> omega;
  };
  const Case cases[] = {
      {1.0, 10.0, 10.0, {28.50244682, 60.21740612, 60.21740612, 90.81730111, 111.19502919}},
      {1.0, 1e3, 1e3, {35.84495962, 73.11122833, 73.11122833, 107.81259677, 131.08294701}},
      {2.0, 10.0, 100.0, {93.23985059, 117.07907594, 161.31663025, 226.89588616, 245.83014449}}};
  for (const Case& c : cases) {
    const Eigen::VectorXd w =
        taifun::stability::natural_frequencies(PlateModel(elastic(c.r, 8, 8, c.kx, c.ky)));
    for (std::size_t i = 0; i < c.omega.size(); ++i)
      EXPECT_NEAR(w(static_cast<Eigen::Index>(i)) / c.omega[i] - 1.0, 0.0, 1e-6)
          << "r=" << c.r << " kx=" << c.kx << " ky=" << c.ky << " mode " << i + 1
          << ": expected " << c.omega[i] << ", actual " << w(static_cast<Eigen::Index>(i));
  }
}

TEST(StructureElastic, LargeStiffnessIsTheClampedPlate) {
  // The clamped square plate's fundamental omega a^2 sqrt(rho h / D): 35.992 (Leissa 1973,
  // J. Sound Vib. 31, Ritz with beam functions), 35.9852 converged; the exact-beam-function
  // Galerkin of scripts/reference/elastic_plate_frequencies.py gives 35.98755 (8 x 8, k = inf)
  // and 35.98740 (k = 1e6).
  const Eigen::VectorXd w =
      taifun::stability::natural_frequencies(PlateModel(elastic(1.0, 8, 8, 1e6, 1e6)));
  EXPECT_NEAR(w(0), 35.98740264, 1e-5 * 35.99);
  EXPECT_NEAR(w(0) / 35.98754659 - 1.0, 0.0, 1e-5);  // the k = infinity limit, 4/k away
  EXPECT_GT(w(0), 35.985);
  EXPECT_LT(w(0), 35.992);
}
