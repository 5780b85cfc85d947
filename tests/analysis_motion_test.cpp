// Motion classification (lib/analysis/motion.hpp): signals with known
// answers, then the 2-D pinned panel itself (piston theory, marched in the test).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "aero/aero_model.hpp"
#include "analysis/motion.hpp"
#include "core/error.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;
using analysis::Motion;
using taifun::test::near_rel;

namespace {

constexpr double kPi = std::numbers::pi;

struct Series {
  std::vector<double> tau, w;
};

Series sample(double t1, double dt, const std::function<double(double)>& f) {
  Series s;
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (t > t1) break;
    s.tau.push_back(t);
    s.w.push_back(f(t));
  }
  return s;
}

analysis::MotionResult classify(const Series& s, double skip = 5.0) {
  analysis::MotionOptions o;
  o.skip_until_tau = skip;
  return analysis::classify_motion(s.tau, s.w, o);
}

}  // namespace

TEST(AnalysisMotion, DecayToZeroIsFlat) {
  const Series s =
      sample(100, 0.01, [](double t) { return 0.3 * std::exp(-0.1 * t) * std::sin(5 * t); });
  const auto r = classify(s);
  EXPECT_EQ(r.motion, Motion::Flat) << r.reason;
  EXPECT_NEAR(r.static_deflection, 0.0, 1e-4);
}

TEST(AnalysisMotion, DecayToAStaticOffsetIsBuckledWithTheOffset) {
  const Series s =
      sample(100, 0.01, [](double t) { return 0.8 + 0.3 * std::exp(-0.1 * t) * std::sin(5 * t); });
  const auto r = classify(s);
  EXPECT_EQ(r.motion, Motion::Buckled) << r.reason;
  EXPECT_NEAR(r.static_deflection, 0.8, 1e-4);
  // Negative offsets too (the plate buckles either way).
  const Series m =
      sample(100, 0.01, [](double t) { return -0.5 + 0.3 * std::exp(-0.1 * t) * std::cos(5 * t); });
  const auto rm = classify(m);
  EXPECT_EQ(rm.motion, Motion::Buckled) << rm.reason;
  EXPECT_NEAR(rm.static_deflection, -0.5, 1e-4);
}

TEST(AnalysisMotion, SlowDecayNotYetAtRestIsFoundByTheDampingAnalysis) {
  // Decays to 37% over the window: not at rest, but clearly damped (thesis 4.4 analysis).
  const Series s =
      sample(60, 0.01, [](double t) { return 0.4 + 0.3 * std::exp(-0.02 * t) * std::sin(5 * t); });
  const auto r = classify(s);
  EXPECT_EQ(r.motion, Motion::Buckled) << r.reason;
  EXPECT_NEAR(r.static_deflection, 0.4, 0.01);
  EXPECT_NE(r.reason.find("damped"), std::string::npos) << r.reason;
}

TEST(AnalysisMotion, PureSineIsALimitCycleWithOnePeak) {
  const double f = 1.3;  // cycles per unit tau, ~77 samples per period
  const Series s =
      sample(60, 0.01, [f](double t) { return 0.1 + 0.7 * std::sin(2 * kPi * f * t); });
  const auto r = classify(s);
  ASSERT_EQ(r.motion, Motion::Lco) << r.reason;
  EXPECT_EQ(r.peaks_per_period, 1);
  EXPECT_TRUE(near_rel(r.amplitude, 0.7, 1e-4));
  EXPECT_TRUE(near_rel(r.mean, 0.1, 1e-3));
  EXPECT_TRUE(near_rel(r.max_deflection, 0.8, 1e-4));
  EXPECT_TRUE(near_rel(r.frequency, f, 1e-5));
  EXPECT_TRUE(std::isnan(r.static_deflection));
}

TEST(AnalysisMotion, CoarselySampledSineIsUndeterminedNotAFalsePeriod) {
  // 10 samples per period, not commensurate with the period: the refined peaks repeat with
  // the sampling phase (once "periodic after 8 maxima"); 12 and more are enough.
  const double f = 1.3;
  auto sine = [f](double t) { return 0.7 * std::sin(2 * kPi * f * t + 0.1); };
  const auto r10 = classify(sample(60, 1.0123 / (10 * f), sine));
  EXPECT_EQ(r10.motion, Motion::Undetermined) << r10.reason;
  const auto r12 = classify(sample(60, 0.9877 / (12 * f), sine));
  ASSERT_EQ(r12.motion, Motion::Lco) << r12.reason;
  EXPECT_EQ(r12.peaks_per_period, 1);
  EXPECT_TRUE(near_rel(r12.amplitude, 0.7, 1e-4));  // the refined peaks, not the samples
}

TEST(AnalysisMotion, WeakSecondToneIsQuasiPeriodicNotAPeriodOfFive) {
  // sin t + 0.003 sin(sqrt2 t): after 5 maxima the phase of the second tone has moved by only
  // 2 pi x 0.071 (sqrt2 ~ 7/5), so successive periods of 5 maxima agree within the tolerance;
  // over the record the drift covers the full modulation, which the returns are compared
  // against.
  const auto r = classify(sample(4000, 0.02, [](double t) {
    return std::sin(t) + 0.003 * std::sin(std::numbers::sqrt2 * t);
  }));
  EXPECT_EQ(r.motion, Motion::QuasiPeriodic) << r.reason;
}

TEST(AnalysisMotion, PeriodDoubledSignalHasTwoPeaksPerPeriod) {
  // sin t + 0.3 sin(t/2): maxima near t = pi/2 + 2 pi k alternate between two heights; the
  // period is 4 pi.
  const Series s =
      sample(400, 0.02, [](double t) { return std::sin(t) + 0.3 * std::sin(0.5 * t + 0.4); });
  const auto r = classify(s);
  ASSERT_EQ(r.motion, Motion::Lco) << r.reason;
  EXPECT_EQ(r.peaks_per_period, 2);
  EXPECT_TRUE(near_rel(r.frequency, 1.0 / (4 * kPi), 1e-5));
  // And three: sin t + 0.3 sin(t/3).
  const Series s3 =
      sample(600, 0.02, [](double t) { return std::sin(t) + 0.3 * std::sin(t / 3.0 + 0.4); });
  const auto r3 = classify(s3);
  ASSERT_EQ(r3.motion, Motion::Lco) << r3.reason;
  EXPECT_EQ(r3.peaks_per_period, 3);
}

TEST(AnalysisMotion, TwoIncommensurateSinesAreQuasiPeriodic) {
  // 636 maxima (K measured 0.025; 0.02-0.04 over other seeds of c).
  const Series s = sample(4000, 0.02, [](double t) {
    return std::sin(t) + 0.5 * std::sin(std::numbers::sqrt2 * t + 0.3);
  });
  const auto r = classify(s);
  EXPECT_EQ(r.motion, Motion::QuasiPeriodic) << r.reason;
  EXPECT_LT(r.k01, 0.1) << r.reason;
  // Another torus: the golden mean.
  const Series g = sample(4000, 0.02, [](double t) {
    return std::sin(t) + 0.3 * std::sin(0.5 * (1.0 + std::sqrt(5.0)) * t);
  });
  const auto rg = classify(g);
  EXPECT_EQ(rg.motion, Motion::QuasiPeriodic) << rg.reason;
}

TEST(AnalysisMotion, LorenzIsChaotic) {
  // Lorenz (sigma 10, rho 28, beta 8/3), classic RK4 with dt 0.005; x(t) after t = 20.
  double x = 1, y = 1, z = 1;
  auto f = [](double a, double b, double c, double& da, double& db, double& dc) {
    da = 10.0 * (b - a);
    db = a * (28.0 - c) - b;
    dc = a * b - 8.0 / 3.0 * c;
  };
  Series s;
  const double dt = 0.005;
  for (int i = 0; i <= 160000; ++i) {  // t = 800
    s.tau.push_back(i * dt);
    s.w.push_back(x / 20.0);  // of the order of a panel deflection, below the bound
    double k[4][3];
    f(x, y, z, k[0][0], k[0][1], k[0][2]);
    f(x + 0.5 * dt * k[0][0], y + 0.5 * dt * k[0][1], z + 0.5 * dt * k[0][2], k[1][0], k[1][1],
      k[1][2]);
    f(x + 0.5 * dt * k[1][0], y + 0.5 * dt * k[1][1], z + 0.5 * dt * k[1][2], k[2][0], k[2][1],
      k[2][2]);
    f(x + dt * k[2][0], y + dt * k[2][1], z + dt * k[2][2], k[3][0], k[3][1], k[3][2]);
    x += dt / 6 * (k[0][0] + 2 * k[1][0] + 2 * k[2][0] + k[3][0]);
    y += dt / 6 * (k[0][1] + 2 * k[1][1] + 2 * k[2][1] + k[3][1]);
    z += dt / 6 * (k[0][2] + 2 * k[1][2] + 2 * k[2][2] + k[3][2]);
  }
  const auto r = classify(s, 20.0);
  EXPECT_EQ(r.motion, Motion::Chaotic) << r.reason;
  EXPECT_GT(r.k01, 0.9) << r.reason;
}

TEST(AnalysisMotion, ZeroOneTestOnKnownSequences) {
  // Logistic map at r = 4 (chaotic) and r = 3.5 (period 4), the test's own examples.
  std::vector<double> chaos, period;
  double a = 0.3, b = 0.3;
  for (int i = 0; i < 3000; ++i) {
    a = 4.0 * a * (1 - a);
    b = 3.5 * b * (1 - b);
    if (i >= 1000) chaos.push_back(a), period.push_back(b);
  }
  EXPECT_GT(analysis::zero_one_test(chaos, 100, 1), 0.9);
  EXPECT_LT(analysis::zero_one_test(period, 100, 1), 0.1);
  EXPECT_TRUE(std::isnan(analysis::zero_one_test(std::vector<double>(10, 1.0), 100, 1)));
}

TEST(AnalysisMotion, GrowingOrNonFiniteRecordIsDiverged) {
  const Series g =
      sample(100, 0.01, [](double t) { return 1e-3 * std::exp(0.2 * t) * std::sin(5 * t); });
  const auto r = classify(g);
  EXPECT_EQ(r.motion, Motion::Diverged) << r.reason;
  EXPECT_GT(r.diverged_at_tau, 55.0);
  EXPECT_LT(r.diverged_at_tau, 60.0);
  Series nan = sample(50, 0.01, [](double t) { return std::sin(5 * t); });
  nan.w[3000] = std::numeric_limits<double>::quiet_NaN();
  const auto rn = classify(nan);
  EXPECT_EQ(rn.motion, Motion::Diverged) << rn.reason;
  EXPECT_DOUBLE_EQ(rn.diverged_at_tau, nan.tau[3000]);
  // Growing but still below the bound: a transient, never a limit cycle.
  const Series gs =
      sample(40, 0.01, [](double t) { return 1e-3 * std::exp(0.1 * t) * std::sin(5 * t); });
  const auto rg = classify(gs);
  EXPECT_EQ(rg.motion, Motion::Undetermined) << rg.reason;
  EXPECT_NE(rg.reason.find("not stationary"), std::string::npos) << rg.reason;
}

TEST(AnalysisMotion, TooShortRecordIsUndetermined) {
  // Entirely inside the skipped transient.
  const auto r = classify(sample(4, 0.01, [](double t) { return std::sin(5 * t); }));
  EXPECT_EQ(r.motion, Motion::Undetermined);
  EXPECT_EQ(r.n_samples, 0u);
  // A few cycles: too few returns for a period.
  const auto r2 = classify(sample(6, 0.01, [](double t) { return std::sin(5 * t); }));
  EXPECT_EQ(r2.motion, Motion::Undetermined) << r2.reason;
  // Not periodic, too few maxima for the 0-1 test (159 < 300: K of this torus is 0.35-0.52
  // there, neither regular nor chaotic).
  const auto r3 = classify(sample(1000, 0.02, [](double t) {
    return std::sin(t) + 0.5 * std::sin(std::numbers::sqrt2 * t + 0.3);
  }));
  EXPECT_EQ(r3.motion, Motion::Undetermined) << r3.reason;
}

TEST(AnalysisMotion, OptionsAndInputAreChecked) {
  analysis::MotionOptions o;
  o.rest_fraction = 0;
  EXPECT_THROW(o.validate(), Error);
  o = {};
  o.chaotic_k = 0.2;  // below regular_k
  EXPECT_THROW(o.validate(), Error);
  const std::vector<double> t{0, 1, 1}, w{0, 0, 0};
  EXPECT_THROW(analysis::classify_motion(t, w), Error);
  EXPECT_THROW(analysis::classify_motion(std::vector<double>{0, 1}, w), Error);
  EXPECT_EQ(analysis::to_string(Motion::QuasiPeriodic), "quasi-periodic");
}

// ---------------------------------------------------------------------------------------------
// The 2-D pinned panel (piston theory, M = 2, mu/M = 0.01, nu = 0.3, immovable edges),
// w/h at xi = 0.75 sampled every `every` steps.

namespace {

Series panel_run(int nx, double lm, double rx, double dtau, double T, int every = 10,
                 double q0_1 = 1e-4, double g = 0.0) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = modes::Edge::Pinned;
  s.aspect_ratio = 0.0;
  s.modes_x = nx;
  s.nonlinear = true;
  s.prestress_x = rx;
  s.damping = g;
  const structure::PlateModel p(s);
  auto aero = aero::make_piston(p);
  const aero::FlowState flow{2.0, 2.0 * lm, 2.0 * 0.01};
  integrate::IntegratorOptions o;
  o.dtau = dtau;
  o.max_tau = T;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = q0_1;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  Series out;
  integrate::integrate(
      p, *aero, flow, o, q0, v0,
      [&](std::size_t k, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        if (k % static_cast<std::size_t>(every) == 0) {
          out.tau.push_back(t);
          out.w.push_back(row.dot(q));
        }
        return true;
      });
  return out;
}

}  // namespace

TEST(AnalysisMotionPanel, BelowTheFlutterBoundaryIsFlat) {
  // lambda/M = 250 < 343.3 (linear onset), no pre-stress: the disturbance decays.
  const Series s = panel_run(6, 250.0, 0.0, 2e-4, 60.0, 5, 0.05);
  const auto r = classify(s, 10.0);
  EXPECT_EQ(r.motion, Motion::Flat) << r.reason;
}

TEST(AnalysisMotionPanel, AboveTheBoundaryIsTheKnownLimitCycle) {
  // lambda/M = 500, 8 modes: the validated LCO, max |w/h|(0.75) = 0.756485 (SciPy reference of
  // IntegrateMarching.LimitCycleConvergesInModesAndTimeStep).
  const Series s = panel_run(8, 500.0, 0.0, 1e-4, 20.0, 5);
  const auto r = classify(s, 12.0);
  ASSERT_EQ(r.motion, Motion::Lco) << r.reason;
  EXPECT_EQ(r.peaks_per_period, 1);
  EXPECT_TRUE(near_rel(r.max_deflection, 0.756485, 2e-5));
  EXPECT_TRUE(near_rel(r.amplitude, 0.7565, 1e-3));  // symmetric: half peak-to-peak ~ max |w|
  // The frequency equals the thesis-4.4 analysis' (maxima of the same record) to 1e-4.
  analysis::Options a;
  a.skip_until_tau = 12.0;
  const auto ar = analysis::analyze(s.tau, s.w, a);
  EXPECT_TRUE(near_rel(r.frequency, ar.frequency, 1e-4)) << ar.frequency;
}

TEST(AnalysisMotionPanel, BuckledDeflectionEqualsTheExactStaticBuckle) {
  // No flow, structural damping g = 2, Rx = -2.5 pi^2: the exact static solution of the 2-D
  // pinned plate with immovable edges is W = A sin(pi xi) with the membrane force
  // Rx + 3 (1 - nu^2) pi^2 A^2 = -pi^2, so A^2 = (2.5 - 1) / (3 (1 - 0.09)) and
  // w(0.75) = A sin(3 pi / 4) = 0.524179 (for any number of modes).
  const Series s = panel_run(6, 0.0, -2.5 * kPi * kPi, 2e-4, 60.0, 5, 1e-2, 2.0);
  const auto r = classify(s, 20.0);
  ASSERT_EQ(r.motion, Motion::Buckled) << r.reason;
  const double A = std::sqrt(1.5 / (3.0 * 0.91));
  EXPECT_TRUE(near_rel(r.static_deflection, A * std::sin(0.75 * kPi), 1e-6)) << r.reason;
}

TEST(AnalysisMotionPanel, CompressedPanelAtLowDynamicPressureBuckles) {
  // Rx = -2.5 pi^2 (2.5 x the Euler load), lambda/M = 50: decays to a static buckle.
  const Series s = panel_run(6, 50.0, -2.5 * kPi * kPi, 2e-4, 60.0, 5);
  const auto r = classify(s, 20.0);
  ASSERT_EQ(r.motion, Motion::Buckled) << r.reason;
  EXPECT_GT(std::abs(r.static_deflection), 0.5) << r.reason;
}

TEST(AnalysisMotionPanel, BuckledPlateFlutterAtFourEulerLoadsIsChaotic) {
  // Dowell's chaotic regime of the buckled plate: Rx = -4 pi^2, lambda/M = 150 (below the flat
  // plate's onset 343.3): neither at rest nor periodic; the 0-1 test on ~450 maxima gives
  // K = 0.996 (6 modes, dtau 2e-4; 8 modes or dtau 1e-4 over tau 50..250: 0.995, 0.996).
  const Series s = panel_run(6, 150.0, -4 * kPi * kPi, 2e-4, 150.0, 5, 1e-2);
  const auto r = classify(s, 50.0);
  EXPECT_EQ(r.motion, Motion::Chaotic) << r.reason;
  EXPECT_GT(r.k01, 0.9) << r.reason;
  // Lower dynamic pressure: the same compression ends in a static buckle.
  const Series b = panel_run(6, 50.0, -4 * kPi * kPi, 2e-4, 150.0, 5, 1e-2);
  const auto rb = classify(b, 50.0);
  EXPECT_EQ(rb.motion, Motion::Buckled) << rb.reason;
  EXPECT_NEAR(std::abs(rb.static_deflection), 0.8217, 1e-3) << rb.reason;
}

TEST(AnalysisMotionPanel, BuckledPlateFlutterWithThreePeaksPerPeriod) {
  // Rx = -4 pi^2, lambda/M = 175: a period-3 limit cycle about the buckled state, reached only
  // slowly (periodic in tau 150..250, not yet in 50..150). 6 modes at dtau 2e-4 and 8 modes at
  // 1e-4 agree: amplitude 1.191, frequency 1.8146 / 1.8145, 3 maxima per period.
  const Series s = panel_run(6, 175.0, -4 * kPi * kPi, 2e-4, 250.0, 5, 1e-2);
  const auto r = classify(s, 50.0);
  ASSERT_EQ(r.motion, Motion::Lco) << r.reason;
  EXPECT_EQ(r.peaks_per_period, 3) << r.reason;
  EXPECT_TRUE(near_rel(r.amplitude, 1.191, 1e-3));
  EXPECT_TRUE(near_rel(r.frequency, 1.8146, 1e-3));
}
