// Validation (label validation) of the memory convolution of potential flow: the table 5.4
// cases with a/b = 1 at dtau = 1e-3 (growth rate within 0.5 % of the p-method), the time-domain
// onset of all four cases within 1 %, and (disabled, run by hand with
// --gtest_also_run_disabled_tests) the convergence table of docs/integration.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "potential_growth.hpp"
#include "test_util.hpp"

using namespace taifun;
using taifun::test::near_rel;

namespace {

struct Case {
  double mach, r, start;
};
constexpr Case kTable54[] = {
    {1.6, 0.0, 360.0}, {1.8, 0.0, 450.0}, {1.6, 1.0, 520.0}, {1.8, 1.0, 650.0}};

}  // namespace

TEST(PotentialConvolutionValidation, GrowthRateWithinHalfPercentAtDtau1e3AspectRatio1) {
  // Before the Euler-Maclaurin end correction: -1.3 % (M = 1.6) and -1.4 % (M = 1.8).
  for (const Case c : {kTable54[2], kTable54[3]}) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const test::PMethod pm = test::pmethod(p, c.mach, 0.1, c.start);
    const double g = test::marched_growth(p, c.mach, pm.lambda, 0.1, pm.omega, 1e-3, 6.0);
    std::printf(
        "[ growth ] M=%g a/b=%g lambda=%.3f: p-method %.5f, ETD-AB4 dtau 1e-3 %.5f (%+.3f %%)\n",
        c.mach, c.r, pm.lambda, pm.growth, g, 100 * (g / pm.growth - 1));
    EXPECT_TRUE(near_rel(g, pm.growth, 5e-3)) << "M = " << c.mach;
  }
}

TEST(PotentialConvolutionValidation, OnsetWithinOnePercentAtDtau1e3) {
  for (const Case c : kTable54) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const test::PMethod pm = test::pmethod(p, c.mach, 0.1, c.start);
    const double lc = test::marched_onset(p, c.mach, 0.1, pm, 1e-3, 6.0);
    std::printf("[ onset ] M=%g a/b=%g: p-method %.3f, ETD-AB4 dtau 1e-3 %.3f (%+.3f %%)\n", c.mach,
                c.r, pm.lambda_crit, lc, 100 * (lc / pm.lambda_crit - 1));
    EXPECT_TRUE(near_rel(lc, pm.lambda_crit, 1e-2)) << "M = " << c.mach << " a/b = " << c.r;
  }
}

TEST(PotentialConvolutionValidation, DISABLED_ConvergenceTable) {
  // Growth-rate error at 1.05 lambda_crit against the p-method, ETD-AB4, plain trapezoid
  // against the corrected quadrature; M = 1.2 2-D pinned 4 modes in addition.
  std::vector<Case> cases(std::begin(kTable54), std::end(kTable54));
  cases.push_back({1.2, 0.0, 10.0});
  for (const Case c : cases) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const test::PMethod pm = test::pmethod(p, c.mach, 0.1, c.start);
    const double T = c.mach < 1.5 ? 30.0 : 6.0;
    std::printf("[ table ] M=%g a/b=%g lambda_crit %.4f, lambda %.4f, p-method growth %.6f\n",
                c.mach, c.r, pm.lambda_crit, pm.lambda, pm.growth);
    for (double dtau : {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4}) {
      aero::PotentialFlowOptions plain;
      plain.end_correction = false;
      const double g0 = test::marched_growth(p, c.mach, pm.lambda, 0.1, pm.omega, dtau, T, plain);
      const double g1 = test::marched_growth(p, c.mach, pm.lambda, 0.1, pm.omega, dtau, T);
      std::printf("[ table ]   dtau %.3g: trapezoid %+.4f %%, corrected %+.4f %%\n", dtau,
                  100 * (g0 / pm.growth - 1), 100 * (g1 / pm.growth - 1));
      std::fflush(stdout);
    }
  }
}
