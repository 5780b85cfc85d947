// The randomized property test of the certified onset, its unit subset: 100 cheap cases of the
// validation sample (tests/stability_property_validation_test.cpp, the same seed), the first 90
// piston-theory cases with at most 16 modes and the first 10 potential-flow cases with at most 4
// modes at M >= 1.2 (the sample draws 4-16 x 1-4 modes for both, so cheap potential-flow cases
// are rare and taken apart): each onset found without failure and confirmed by a second route
// (tests/stability_property.hpp).
#include <gtest/gtest.h>

#include "stability_property.hpp"

TEST(StabilityProperty, HundredCheapCasesOfTheSample) {
  using taifun::test::PropertyAero;
  const std::vector<taifun::test::PropertyCase> all = taifun::test::property_cases(2000, 20261222);
  int piston = 0, potential = 0;
  for (const auto& c : all) {
    if (!c.cheap()) continue;
    const bool pot = c.aero == PropertyAero::Potential;
    if (pot ? potential == 10 : piston == 90) continue;
    const taifun::test::PropertyOutcome r = taifun::test::check_property(c);
    EXPECT_TRUE(r.ok) << r.message;
    (pot ? potential : piston) += 1;
    if (piston + potential == 100) break;
  }
  EXPECT_EQ(piston, 90);
  EXPECT_EQ(potential, 10);
}
