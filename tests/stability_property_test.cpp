// The randomized property test of the certified onset, its unit subset: the first 100 cheap
// cases (at most 16 piston modes, 4 potential-flow modes at M >= 1.2) of the validation sample
// (tests/stability_property_validation_test.cpp, the same seed): each onset found without
// failure and confirmed by a second route (tests/stability_property.hpp).
#include <gtest/gtest.h>

#include "stability_property.hpp"

TEST(StabilityProperty, HundredCheapCasesOfTheSample) {
  const std::vector<taifun::test::PropertyCase> all = taifun::test::property_cases(2000, 20261222);
  int run = 0, potential = 0;
  for (const auto& c : all) {
    if (!c.cheap()) continue;
    const taifun::test::PropertyOutcome r = taifun::test::check_property(c);
    EXPECT_TRUE(r.ok) << r.message;
    potential += c.aero == taifun::test::PropertyAero::Potential;
    if (++run == 100) break;
  }
  EXPECT_EQ(run, 100);
  EXPECT_GE(potential, 5) << "potential flow in the subset";
}
