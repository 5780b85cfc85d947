// Time marching (thesis 4.1) cross-checked against the linear eigenvalues and against exact
// solutions; limit-cycle convergence in modes and time step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "aero/aero_model.hpp"
#include "integrate/integrate.hpp"
#include "panel_util.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;
using taifun::test::near_rel;

namespace {

struct Marched {
  integrate::RunSummary summary;
  double growth = 0;     // least-squares slope of ln(energy)/2 over the second half
  double amplitude = 0;  // max |w/h| at xi = 0.75 over the last quarter
};

// M = 2 throughout; lambda = lm * M, mu = mom * M.
Marched march(const structure::PlateModel& p, double lm, double mom, double dtau, double T) {
  auto aero = aero::make_piston(p);
  const aero::FlowState flow{2.0, 2.0 * lm, 2.0 * mom};
  integrate::IntegratorOptions o;
  o.dtau = dtau;
  o.max_tau = T;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 1e-4;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  Marched m;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  m.summary = integrate::integrate(
      p, *aero, flow, o, q0, v0,
      [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
        if (t > 0.75 * T) m.amplitude = std::max(m.amplitude, std::abs(row.dot(q)));
        if (t > 0.5 * T) {
          const double e = std::log(q.dot(p.bending_stiffness() * q) + v.dot(p.mass() * v));
          n += 1, sx += t, sy += e, sxx += t * t, sxy += t * e;
        }
        return true;
      });
  m.growth = 0.5 * (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return m;
}

double eigen_growth(const structure::PlateModel& p, double lm, double mom) {
  return stability::growth_rate(p, lm * p.slope(), std::sqrt(lm * mom) * p.mass());
}

}  // namespace

TEST(IntegrateAdamsBashforth, OrderOfAccuracyOnFreeVibration) {
  // Single pinned mode without aerodynamics: q = q0 cos(pi^2 tau). Error ~ dtau^k.
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 1, false));
  auto none = aero::make_no_aero(p);
  const double w = std::numbers::pi * std::numbers::pi;
  for (int order : {2, 3, 4}) {
    double err[2];
    for (int i = 0; i < 2; ++i) {
      integrate::IntegratorOptions o;
      o.dtau = (i == 0 ? 2e-3 : 1e-3) / w;
      o.max_tau = 1.0;
      o.order = order;
      Eigen::VectorXd q0(1), v0(1), qe(1);
      double te = 0;
      q0 << 1.0;
      v0 << 0.0;
      integrate::integrate(
          p, *none, {}, o, q0, v0,
          [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
            qe = q;
            te = t;
            return true;
          });
      err[i] = std::abs(qe(0) - std::cos(w * te));
    }
    const double observed = std::log2(err[0] / err[1]);
    EXPECT_GT(observed, order - 0.3) << "order " << order << " errors " << err[0] << " " << err[1];
  }
}

// README "Validation": "piston-theory flutter onset from eigenvalues, lambda/M: 2-D pinned
// 343.3, square pinned 512.6, 2-D clamped 636.6 (within 0.5%), confirmed by time marching 3%
// below / above, with growth rates equal to the eigenvalues within 10%".
constexpr double kReadmeOnsetRelTol = 5e-3;
constexpr double kReadmeMarchingFactor = 0.03;
constexpr double kReadmeGrowthRelTol = 0.1;

TEST(IntegrateMarching, LinearFlutterOnsetConfirmedByTimeMarching) {
  // Eigenvalue onset at mu/M = 0.01; runs 3% below decay and 3% above grow, and the growth
  // rates agree with the eigenvalues (two independent computations).
  struct Case {
    modes::Edge f;
    double r;
    int nx;
    double readme;  // the onset lambda/M the README states
  };
  for (const Case c :
       {Case{modes::Edge::Pinned, 0.0, 6, 343.3}, Case{modes::Edge::Pinned, 1.0, 6, 512.6},
        Case{modes::Edge::Clamped, 0.0, 8, 636.6}}) {
    const structure::PlateModel p(test::panel_spec(c.f, c.r, c.nx, false));
    const auto onset = stability::piston_flutter_onset(p, 0.01);
    ASSERT_TRUE(onset.found);
    std::printf("[ onset ] %s r=%g: lambda/M expected %.1f (README), actual %.4f (%+.3f%%)\n",
                c.f == modes::Edge::Pinned ? "pinned" : "clamped", c.r, c.readme, onset.value,
                100 * (onset.value / c.readme - 1));
    EXPECT_TRUE(near_rel(onset.value, c.readme, kReadmeOnsetRelTol))
        << "expected " << c.readme << ", actual " << onset.value;
    const double dtau =
        0.3 * integrate::stability_limit(4) / stability::natural_frequencies(p).maxCoeff();
    for (double factor : {1 - kReadmeMarchingFactor, 1 + kReadmeMarchingFactor}) {
      const double lm = factor * onset.value;
      const double ge = eigen_growth(p, lm, 0.01);
      // Long enough for the flutter mode to dominate, short enough not to overflow.
      const Marched m = march(p, lm, 0.01, dtau, ge < 0 ? 30.0 : std::clamp(8.0 / ge, 2.0, 30.0));
      EXPECT_EQ(m.summary.status, integrate::Status::Completed);
      if (factor < 1)
        EXPECT_LT(m.growth, 0.0) << "lambda/M = " << lm << " should decay";
      else
        EXPECT_GT(m.growth, 0.0) << "lambda/M = " << lm << " should grow";
      EXPECT_TRUE(near_rel(m.growth, ge, kReadmeGrowthRelTol))
          << "r = " << c.r << " lambda/M = " << lm << ": growth expected " << ge << ", actual "
          << m.growth;
    }
  }
}

TEST(IntegrateMarching, LinearRunBeyondOnsetDiverges) {
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 4, false));
  const Marched m = march(p, 600.0, 0.01, 2e-4, 50.0);
  EXPECT_EQ(m.summary.status, integrate::Status::Diverged);
  EXPECT_LT(m.summary.steps, integrate::step_count({2e-4, 50.0}));
}

// README "Validation": "limit cycle, 2-D pinned, mu/M = 0.01, lambda/M = 500: |w/h|(0.75) =
// 0.7565, converged in modes and time step, equal to an independent SciPy solution to 1e-6".
constexpr double kReadmeLcoRelTol = 1e-6;  // measured 5.5e-7 (the references have 6 digits)

TEST(IntegrateMarching, LimitCycleConvergesInModesAndTimeStep) {
  // 2-D pinned panel, piston theory, mu/M = 0.01, lambda/M = 500, immovable edges, nu = 0.3.
  std::vector<double> amp;
  for (int nx : {4, 6, 8}) {
    const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, nx, true));
    const Marched m = march(p, 500.0, 0.01, 1e-4, 20.0);
    ASSERT_EQ(m.summary.status, integrate::Status::Completed);
    EXPECT_NEAR(m.growth, 0.0, 1e-3) << "not a limit cycle";
    amp.push_back(m.amplitude);
  }
  // Independent reference: closed-form matrices and SciPy DOP853 (rtol 1e-10), from
  // `/usr/bin/python3 scripts/reference/lco_2d_pinned.py 4 6 8`.
  const double reference[3] = {0.783188, 0.758810, 0.756485};
  for (int i = 0; i < 3; ++i) {
    std::printf("[ LCO ] %d modes: |w/h|(0.75) expected %.6f (SciPy), actual %.8f (rel %.2e)\n",
                4 + 2 * i, reference[i], amp[i], std::abs(amp[i] / reference[i] - 1));
    EXPECT_TRUE(near_rel(amp[i], reference[i], kReadmeLcoRelTol))
        << "modes " << 4 + 2 * i << ": expected " << reference[i] << ", actual " << amp[i];
  }
  EXPECT_TRUE(near_rel(amp[1], amp[2], 5e-3)) << "6 vs 8 modes";
  EXPECT_GT(std::abs(amp[0] - amp[2]), std::abs(amp[1] - amp[2]));
  const structure::PlateModel p6(test::panel_spec(modes::Edge::Pinned, 0.0, 6, true));
  const double coarse = march(p6, 500.0, 0.01, 4e-4, 20.0).amplitude;
  EXPECT_TRUE(near_rel(coarse, amp[1], 1e-3)) << "dtau 4e-4 vs 1e-4";
}
