// Time-variable flow (thesis 4.2, 5.4) with piston theory: trajectory files, interpolation,
// constant trajectories reproduce constant flow, and the delay of the decay after the
// boundary is crossed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "aero/aero_model.hpp"
#include "core/error.hpp"
#include "integrate/integrate.hpp"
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
  EXPECT_NEAR(trajectory::at(t, t.tau[5], trajectory::Interpolation::Lagrange).lambda, t.lambda[5],
              1e-12);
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
  EXPECT_NE(message("h\n0 1.2 20\n0 1.3 21\n").find("bad.traj:3: tau = 0 does not increase"),
            std::string::npos);
  EXPECT_NE(message("h\n0 1.2 20\n").find("at least two"), std::string::npos);
}

namespace {
// 2-D pinned, nonlinear, piston theory, M = 2, mu = 0.02; lambda follows lambda(tau).
struct Ramp {
  double envelope_at_crossing =
      0;  // max |w/h| at xi = 0.75 over the period after lambda < 0.95 lambda_c
};
Ramp ramp(double lambda0, double lambda1, double T, double lambda_c) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = modes::Edge::Pinned;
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
      [&](double tau) {
        return aero::FlowState{2.0, lam(tau), 0.02};
      });
  return r;
}
}  // namespace

TEST(TrajectoryFlow, DecayAfterCrossingLagsTheSteadyResult) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.modes_x = 6;
  s.nonlinear = false;
  const double lc = 2.0 * stability::piston_flutter_onset(structure::PlateModel(s), 0.01).value;
  // Steady result at 0.95 lambda_c: damped, the steady amplitude is zero. Along the ramp from
  // 1.4 lambda_c down to 0.8 lambda_c the panel still oscillates when it crosses 0.95 lambda_c
  // (thesis 5.4.2), and more so the faster the ramp (5.4.6).
  const Ramp fast = ramp(1.4 * lc, 0.8 * lc, 2.0, lc);
  const Ramp slow = ramp(1.4 * lc, 0.8 * lc, 40.0, lc);
  std::printf(
      "[ delay    ] lambda_c %.2f: |w/h| after crossing 0.95 lambda_c: fast %.4f, slow %.4f\n", lc,
      fast.envelope_at_crossing, slow.envelope_at_crossing);
  EXPECT_GT(fast.envelope_at_crossing, 0.05);
  EXPECT_GT(fast.envelope_at_crossing, slow.envelope_at_crossing);
}

// Dimensional trajectories (eq. 5.2, 5.3) and the a^3/D shift of 5.4.1, by hand:
//   a = 0.5 m, E = 70 GPa, h = 2 mm, nu = 0.3, rho_m = 2700 kg/m^3
//   D = E h^3 / (12 (1 - nu^2)) = 70e9 * 8e-9 / 10.92 = 51.282 N m, m = 5.4 kg/m^2
//   t0 = sqrt(m a^4 / D) = sqrt(5.4 * 0.0625 / 51.282) = 0.081125 s per unit tau
//   dynamic q = 30 kPa: lambda = 2 q a^3 / D = 60000 * 0.125 / 51.282 = 146.25
//   static p = 20 kPa at M = 1.5, kappa = 1.4: lambda = 1.4 * 2.25 * 20000 * 0.125 / 51.282
TEST(TrajectoryFile, DimensionalRowsAndShiftFactor) {
  const std::string text = "t M p\n0 1.2 30000\n10 1.5 20000\n";
  trajectory::Scaling s;
  s.dimensional = true;
  s.edge_a = 0.5;
  s.bending_stiffness = 70e9 * 8e-9 / (12 * (1 - 0.09));
  s.mass_per_area = 2700 * 2e-3;
  const double D = s.bending_stiffness, t0 = std::sqrt(5.4 * 0.0625 / D);
  trajectory::Trajectory dyn = trajectory::parse(text, "si.traj", 2);
  trajectory::apply(dyn, s);
  EXPECT_NEAR(dyn.seconds_per_tau, t0, 1e-15);
  EXPECT_NEAR(t0, 0.081125, 1e-6);
  EXPECT_NEAR(dyn.tau[1], 10 / t0, 1e-9);
  EXPECT_NEAR(dyn.lambda[0], 2 * 30000 * 0.125 / D, 1e-9);
  EXPECT_NEAR(dyn.lambda[0], 146.25, 1e-2);
  EXPECT_DOUBLE_EQ(dyn.time_s[1], 10.0);
  s.static_pressure = true;
  s.isentropic_exponent = 1.4;
  trajectory::Trajectory st = trajectory::parse(text, "si.traj", 2);
  trajectory::apply(st, s);
  EXPECT_NEAR(st.lambda[1], 1.4 * 2.25 * 20000 * 0.125 / D, 1e-9);
  // The shift: a^3/D x 2 through D / 2: lambda doubles, tau shrinks by sqrt(2), in both forms.
  s.static_pressure = false;
  s.a3_over_d_factor = 2;
  trajectory::Trajectory shifted = trajectory::parse(text, "si.traj", 2);
  trajectory::apply(shifted, s);
  EXPECT_NEAR(shifted.lambda[0], 2 * dyn.lambda[0], 1e-9);
  EXPECT_NEAR(shifted.tau[1], dyn.tau[1] / std::sqrt(2.0), 1e-9);  // t0 grows by sqrt(2)
  trajectory::Trajectory nd = trajectory::parse("h\n0 1.2 20\n4 1.3 22\n", "nd.traj", 2);
  trajectory::Scaling f;
  f.a3_over_d_factor = 4;
  trajectory::apply(nd, f);
  EXPECT_DOUBLE_EQ(nd.lambda[1], 88.0);
  EXPECT_DOUBLE_EQ(nd.tau[1], 2.0);
  // The atmosphere form (t, M, rho, p): lambda by eq. 5.2, mu = rho a / m per row, and mu is
  // interpolated like M and lambda.
  s.a3_over_d_factor = 1;
  trajectory::Trajectory atm =
      trajectory::parse("t M rho p\n0 1.2 0.4 20000\n10 1.5 0.2 10000\n", "atm.traj", 2, 4);
  trajectory::apply(atm, s);
  EXPECT_NEAR(atm.lambda[1], 1.4 * 2.25 * 10000 * 0.125 / D, 1e-9);
  EXPECT_NEAR(atm.mu[0], 0.4 * 0.5 / 5.4, 1e-15);
  EXPECT_NEAR(trajectory::at(atm, 0.5 * atm.tau[1], trajectory::Interpolation::Linear).mu,
              0.3 * 0.5 / 5.4, 1e-15);
  // A negative pressure names its row.
  try {
    trajectory::parse("t M p\n0 1.2 1\n1 1.3 -5\n", "neg.traj", 2);
    ADD_FAILURE() << "negative pressure accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("neg.traj:3"), std::string::npos) << e.what();
  }
}
