// Linear flutter onset with piston theory from eigenvalues (classic values, thesis 5.2 / Dowell).
#include <gtest/gtest.h>

#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using taifun::modes::Edge;
using taifun::modes::Family;
using taifun::structure::PlateModel;
using taifun::structure::PlateSpec;
using taifun::test::near_rel;

namespace {
double onset(Edge f, double r, int nx, double mu_over_mach = 0.0) {
  PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = f;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = 1;
  s.nonlinear = false;
  const auto res = taifun::stability::piston_flutter_onset(PlateModel(s), mu_over_mach);
  EXPECT_TRUE(res.found);
  return res.value;
}
}  // namespace

TEST(StabilityLinear, TwoDimensionalPinnedPanel) {
  EXPECT_TRUE(near_rel(onset(Edge::Pinned, 0.0, 6), 343.3, 5e-3));
}
TEST(StabilityLinear, SquarePinnedPanel) {
  EXPECT_TRUE(near_rel(onset(Edge::Pinned, 1.0, 6), 512.6, 5e-3));
}
TEST(StabilityLinear, TwoDimensionalClampedPanel) {
  EXPECT_TRUE(near_rel(onset(Edge::Clamped, 0.0, 8), 636.6, 5e-3));
}
TEST(StabilityLinear, ConvergedInModes) {
  // Onset changes by less than 0.1% from 6 to 10 modes.
  EXPECT_TRUE(near_rel(onset(Edge::Pinned, 0.0, 10), onset(Edge::Pinned, 0.0, 6), 1e-3));
}
TEST(StabilityLinear, AerodynamicDampingRaisesOnset) {
  EXPECT_GT(onset(Edge::Pinned, 0.0, 6, 0.01), onset(Edge::Pinned, 0.0, 6, 0.0));
}
