// Potential flow in the time domain (memory convolution, thesis eq. 3.36 / Fig. 4.1) against
// the independent Laplace-domain roots with the exact kernels (p-method), and the flutter
// boundaries of thesis table 5.4, the transonic dip and the high-Mach limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "potential_growth.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;

namespace {

// Growth rate of the energy norm over the second half of a linear time-marched run.
double second_half_growth(const structure::PlateModel& p, double mach, double lambda, double mu,
                          double dtau, double T) {
  const aero::FlowState f{mach, lambda, mu};
  auto table = std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(
      test::kernel_spec(mach, p.spec().aspect_ratio, p.size(), aero::aerodynamic_step(dtau, f))));
  aero::PotentialFlowOptions po;
  po.dtau = dtau;
  auto a = aero::make_potential(table, po);
  integrate::IntegratorOptions o;
  o.dtau = dtau;
  o.max_tau = T;
  o.divergence_bound = 1e6;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  v0(0) = 1e-4;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  integrate::integrate(
      p, *a, f, o, q0, v0,
      [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
        if (t > 0.5 * T) {
          const double e = std::log(q.dot(p.stiffness() * q) + v.dot(p.mass() * v));
          n += 1, sx += t, sy += e, sxx += t * t, sxy += t * e;
        }
        return true;
      });
  return 0.5 * (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double max_root_real(const structure::PlateModel& p, double mach, double lambda, double mu) {
  const aero::AdmittanceKernels k(test::kernel_spec(mach, p.spec().aspect_ratio, p.size(), 0.01));
  double g = -1e300;
  for (const auto& r : stability::potential_roots(p, k, lambda, mu)) g = std::max(g, r.real());
  return g;
}

double onset(const structure::PlateModel& p, double mach, double mu, double start, double step) {
  const aero::AdmittanceKernels k(test::kernel_spec(mach, p.spec().aspect_ratio, p.size(), 0.01));
  stability::OnsetOptions o;
  o.start = start;
  o.step = step;
  o.limit = 1e4;
  o.rel_tolerance = 1e-4;
  const auto res = stability::potential_flutter_onset(p, k, mu, o);
  EXPECT_TRUE(res.found);
  return res.value;
}

// The claims of README "Validation" (potential flow) these tests check, at the stated
// tolerance. The growth rates were claimed "to 1e-4" while this test asserted 0.01 + 1%;
// measured (dtau = 1e-4, 4 modes) the differences are 3.6e-5 to 4.6e-4 (M = 1.8, a/b = 1), so
// the README now states 5e-4.
constexpr double kReadmeGrowthAbsTol = 5e-4;  // README "... equal the Laplace-domain roots to 5e-4"
constexpr double kReadmeTable54MaxRel = 0.052;  // README "table 5.4 of the thesis within 2.6-5.2%"
// README "transonic dip lambda_crit 18.0-22.2 at M = 1.1-1.3" (was "~ 18-22"; measured 20.77,
// 18.05, 22.20).
constexpr double kReadmeDipLow = 18.0, kReadmeDipHigh = 22.2;
constexpr double kReadmeHighMach = 344.2;       // README "lambda/beta at M = 10 is 344.2"
constexpr double kReadmeHighMachAbsTol = 0.05;  // the rounding of the stated digit

}  // namespace

TEST(PotentialMarching, GrowthRatesMatchLaplaceDomainRoots) {
  // (M, a/b, lambda): coupled-mode flutter, single-mode flutter in the transonic dip, damped.
  struct Case {
    double mach, r, lambda, T;
  };
  for (const Case c : {Case{1.6, 0.0, 440.0, 6.0}, Case{1.2, 0.0, 30.0, 20.0},
                       Case{1.2, 0.0, 15.0, 30.0}, Case{1.8, 1.0, 760.0, 5.0}}) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const double expected = max_root_real(p, c.mach, c.lambda, 0.1);
    const double actual = second_half_growth(p, c.mach, c.lambda, 0.1, 1e-4, c.T);
    std::printf(
        "[ p-method ] M=%g a/b=%g lambda=%g: Laplace-domain growth %.7f, time marching %.7f "
        "(difference %.2e, README tolerance %.0e)\n",
        c.mach, c.r, c.lambda, expected, actual, actual - expected, kReadmeGrowthAbsTol);
    EXPECT_NEAR(actual, expected, kReadmeGrowthAbsTol)
        << "M = " << c.mach << " a/b = " << c.r << " lambda = " << c.lambda;
  }
}

TEST(PotentialMarching, FlutterBoundariesOfTable54) {
  // Thesis table 5.4 (mu = 0.1, pinned): the thesis notes that coarse time steps lower its
  // values; agreement within 8% is expected. Onset from the Laplace-domain roots (4 modes),
  // confirmed by time marching 3% below (decays) and 3% above (grows).
  struct Case {
    double mach, r, thesis;
  };
  for (const Case c : {Case{1.6, 0.0, 404.0}, Case{1.8, 0.0, 498.8}, Case{1.6, 1.0, 580.0},
                       Case{1.8, 1.0, 720.1}}) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const double lc = onset(p, c.mach, 0.1, 0.9 * c.thesis, 0.04 * c.thesis);
    std::printf("[ table5.4 ] M=%g a/b=%g: lambda_crit %.2f (thesis %.1f, %+.1f%%)\n", c.mach, c.r,
                lc, c.thesis, 100 * (lc / c.thesis - 1));
    EXPECT_LE(std::abs(lc / c.thesis - 1), kReadmeTable54MaxRel)
        << "expected within 5.2% of the thesis' " << c.thesis << ", actual " << lc;
    EXPECT_LT(second_half_growth(p, c.mach, 0.97 * lc, 0.1, 1e-4, 8.0), 0.0)
        << "3% below should decay";
    EXPECT_GT(second_half_growth(p, c.mach, 1.03 * lc, 0.1, 1e-4, 8.0), 0.0)
        << "3% above should grow";
  }
}

TEST(PotentialMarching, TransonicDip) {
  // 2-D pinned, mu = 0.1: critical lambda of order 20 for M = 1.1 .. 1.3 (appendix C was
  // fitted to cross it near M = 1.115 and 1.315), far below the M = 1.6 boundary.
  const structure::PlateModel p = test::pinned_panel(0.0, 4);
  for (double m : {1.1, 1.2, 1.3}) {
    const double lc = onset(p, m, 0.1, 5.0, 5.0);
    std::printf("[ dip      ] M=%g: lambda_crit %.4f (README %.1f-%.1f)\n", m, lc, kReadmeDipLow,
                kReadmeDipHigh);
    EXPECT_GE(lc, kReadmeDipLow);
    EXPECT_LE(lc, kReadmeDipHigh);
  }
}

TEST(PotentialMarching, HighMachTendsToQuasiSteady) {
  // lambda/beta -> 343.3 for the 2-D pinned panel (Ackeret's quasi-steady limit).
  const structure::PlateModel p = test::pinned_panel(0.0, 6);
  const double m = 10.0, beta = std::sqrt(m * m - 1);
  const double lc = onset(p, m, 0.1, 330.0 * beta, 5.0 * beta);
  std::printf("[ high M   ] M=%g: lambda_crit/beta %.4f (README %.1f)\n", m, lc / beta,
              kReadmeHighMach);
  EXPECT_NEAR(lc / beta, kReadmeHighMach, kReadmeHighMachAbsTol);
  EXPECT_TRUE(test::near_rel(lc / beta, 343.3, 0.01)) << "quasi-steady limit 343.3";
}
