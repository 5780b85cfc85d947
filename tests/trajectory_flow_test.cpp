// Time-variable flow (thesis 4.2, 5.4) with piston theory: trajectory files, interpolation,
// constant trajectories reproduce constant flow, and the delay of the decay after the
// boundary is crossed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aero/aero_model.hpp"
#include "core/error.hpp"
#include "integrate/adams_bashforth.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

using namespace taifun;

TEST(TrajectoryFile, ParsesAppendixC) {
  const trajectory::Trajectory t =
      trajectory::read(test::source_dir() + "/examples/saturn-v-dip-ab0.traj", 10);
  ASSERT_EQ(t.tau.size(), 17u);
  EXPECT_DOUBLE_EQ(t.mach.front(), 1.07);
  EXPECT_DOUBLE_EQ(t.lambda.back(), 16.24728325);
  // Linear interpolation (eq. 4.2) halfway between the first two rows.
  const auto p = trajectory::at(t, 0.5 * 13.19785979, trajectory::Interpolation::Linear);
  EXPECT_NEAR(p.mach, 1.10, 1e-12);
  // Lagrange (eq. 4.3) reproduces the rows and a cubic exactly.
  EXPECT_NEAR(trajectory::at(t, t.tau[5], trajectory::Interpolation::Lagrange).lambda, t.lambda[5], 1e-12);
}

TEST(TrajectoryFile, LagrangeIsExactForCubics) {
  std::string text = "header line\n";
  for (int i = 0; i < 8; ++i) {
    const double x = i * 0.7;
    text += std::to_string(x) + "\t" + std::to_string(2 + x * x * x) + " 5\n";
  }
  const trajectory::Trajectory t = trajectory::parse(text, "cubic.traj", 2);
  const double x = 2.345;
  EXPECT_NEAR(trajectory::at(t, x, trajectory::Interpolation::Lagrange).mach, 2 + x * x * x, 1e-4);
}

TEST(TrajectoryFile, MalformedLinesNameFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      trajectory::parse(text, "bad.traj", 2);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("h\n0 1.2 20\n1 1.3 x\n").find("bad.traj:3"), std::string::npos);
  EXPECT_NE(message("h\n0 1.2 20\n0 1.3 21\n").find("bad.traj:3: tau = 0 does not increase"), std::string::npos);
  EXPECT_NE(message("h\n0 1.2 20\n").find("at least two"), std::string::npos);
}

namespace {
// 2-D pinned, nonlinear, piston theory, M = 2, mu = 0.02; lambda follows lambda(tau).
struct Ramp {
  double envelope_at_crossing = 0;  // max |w/h| at xi = 0.75 over the period after lambda < 0.95 lambda_c
};
Ramp ramp(double lambda0, double lambda1, double T, double lambda_c) {
  structure::PlateSpec s;
  s.edges = modes::Family::Pinned;
  s.modes_x = 6;
  s.nonlinear = true;
  s.immovable_edges = true;
  const structure::PlateModel p(s);
  auto a = aero::make_piston(p);
  integrate::IntegratorOptions o;
  o.dtau = 2e-4;
  o.max_tau = 10 + T;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6), v0 = q0;
  v0(0) = 0.01;
  // Constant lambda0 for tau < 10 (the LCO settles), then linear to lambda1 over T.
  auto lam = [&](double tau) {
    return tau < 10 ? lambda0 : lambda0 + (lambda1 - lambda0) * std::min(1.0, (tau - 10) / T);
  };
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  Ramp r;
  double crossed = -1;
  integrate::integrate(
      p, *a, {2.0, lambda0, 0.02}, o, q0, v0,
      [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        if (crossed < 0 && lam(tau) < 0.95 * lambda_c) crossed = tau;
        if (crossed >= 0 && tau < crossed + 0.5)
          r.envelope_at_crossing = std::max(r.envelope_at_crossing, std::abs(row.dot(q)));
        return true;
      },
      [&](double tau) { return aero::FlowState{2.0, lam(tau), 0.02}; });
  return r;
}
}  // namespace

TEST(TrajectoryFlow, DecayAfterCrossingLagsTheSteadyResult) {
  structure::PlateSpec s;
  s.modes_x = 6;
  s.nonlinear = false;
  const double lc = 2.0 * stability::piston_flutter_onset(structure::PlateModel(s), 0.01).value;
  // Steady result at 0.95 lambda_c: damped, the steady amplitude is zero. Along the ramp from
  // 1.4 lambda_c down to 0.8 lambda_c the panel still oscillates when it crosses 0.95 lambda_c
  // (thesis 5.4.2), and more so the faster the ramp (5.4.6).
  const Ramp fast = ramp(1.4 * lc, 0.8 * lc, 2.0, lc);
  const Ramp slow = ramp(1.4 * lc, 0.8 * lc, 40.0, lc);
  std::printf("[ delay    ] lambda_c %.2f: |w/h| after crossing 0.95 lambda_c: fast %.4f, slow %.4f\n", lc,
              fast.envelope_at_crossing, slow.envelope_at_crossing);
  EXPECT_GT(fast.envelope_at_crossing, 0.05);
  EXPECT_GT(fast.envelope_at_crossing, slow.envelope_at_crossing);
}
