// Potential flow along a trajectory (thesis 4.2, Fig. 4.2): the memory of past states with
// their own Mach number, lambda and ds. Checked against the constant-flow model (a constant
// trajectory must reproduce it) and against the exact kernels of every past state's own Mach
// number (an independent quadrature of the memory integral).
#include "aero/potential_trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "run/simulation.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

using namespace taifun;

namespace {

structure::PlateModel panel(int n) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = modes::Edge::Pinned;
  s.modes_x = n;
  s.nonlinear = false;
  return structure::PlateModel(s);
}

aero::AdmittanceSpec spec(double mach, int n, double ds) {
  aero::AdmittanceSpec a;
  a.mach = mach;
  a.modes_x = n;
  a.ds = ds;
  return a;
}

aero::MachNodeTables node_tables(const std::vector<double>& machs, int n, double ds) {
  aero::MachNodeTables t;
  for (double m : machs) {
    t.mach.push_back(m);
    t.tables.push_back(
        std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(spec(m, n, ds))));
  }
  return t;
}

}  // namespace

TEST(MachNodes, RefineNearMachOneAndKeepTrajectoryRows) {
  const std::vector<double> rows{1.07, 1.13, 1.19, 1.27, 1.35};
  const std::vector<double> m = aero::mach_nodes(1.07, 1.35, rows, 0.1);
  ASSERT_GE(m.size(), 4u);
  EXPECT_DOUBLE_EQ(m.front(), 1.07);
  EXPECT_DOUBLE_EQ(m.back(), 1.35);
  for (double r : rows)  // every trajectory row is a node
    EXPECT_TRUE(std::any_of(m.begin(), m.end(), [r](double x) { return std::abs(x - r) < 1e-12; }))
        << r;
  for (std::size_t k = 0; k + 1 < m.size(); ++k) {
    EXPECT_GT(m[k + 1], m[k]);
    EXPECT_LE(m[k + 1] - m[k], 0.1 * (m[k] - 1) * (1 + 1e-9) + 1e-12) << "gap at M = " << m[k];
  }
  EXPECT_EQ(aero::mach_nodes(1.5, 1.5, rows).size(), 1u);  // constant Mach number: one table
  EXPECT_THROW(aero::mach_nodes(1.0, 1.2, rows), Error);
}

// A trajectory with constant M and lambda is the constant-flow run: same grid, same kernels.
// Adams-Bashforth order 1 has no Runge-Kutta start-up, so the two agree to round-off; with the
// default order 4 the start-up stages differ: the constant-flow model takes the state just
// accepted at age ds at every stage, the trajectory model at its true age c ds (c = 1/2, 1).
double constant_trajectory_difference(int order) {
  const int n = 4;
  const structure::PlateModel p = panel(n);
  const aero::FlowState f{1.8, 300.0, 0.1};
  const double dtau = 5e-4;
  const double ds = aero::aerodynamic_step(dtau, f);
  auto table =
      std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(spec(f.mach, n, ds)));
  aero::PotentialFlowOptions po;
  po.dtau = dtau;
  auto constant = aero::make_potential(table, po);
  aero::MachNodeTables nodes;
  nodes.mach = {f.mach};
  nodes.tables = {table};
  aero::TrajectoryFlowOptions to;
  auto along = aero::make_potential_trajectory(nodes, to);

  integrate::IntegratorOptions o;
  o.dtau = order == 1 ? 2e-5 : dtau;  // Euler needs the small step to stay bounded
  o.max_tau = order == 1 ? 0.2 : 2.0;
  o.order = order;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n), v0 = q0;
  v0(0) = 0.01;
  std::vector<Eigen::VectorXd> qa, qb;
  if (order == 1) {  // the models must see the step of the run
    po.dtau = o.dtau;
    table = std::make_shared<const aero::AdmittanceTable>(
        aero::compute_admittance(spec(f.mach, n, aero::aerodynamic_step(o.dtau, f))));
    constant = aero::make_potential(table, po);
    nodes.tables = {table};
    along = aero::make_potential_trajectory(nodes, to);
  }
  integrate::integrate(p, *constant, f, o, q0, v0,
                       [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
                         qa.push_back(q);
                         return true;
                       });
  integrate::integrate(
      p, *along, f, o, q0, v0,
      [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        qb.push_back(q);
        return true;
      },
      [&](double) { return f; });
  EXPECT_EQ(qa.size(), qb.size());
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < qa.size() && k < qb.size(); ++k) {
    diff = std::max(diff, (qa[k] - qb[k]).cwiseAbs().maxCoeff());
    scale = std::max(scale, qa[k].cwiseAbs().maxCoeff());
  }
  return diff / scale;
}

// The claims of README "Validation" (trajectories) these tests check, at the stated tolerance.
constexpr double kReadmeConstantAb1 =
    7e-16;  // "reproduces the constant-flow run (to 7e-16 with AB1)"
// "the memory along a fast M(tau) equals an independent quadrature ... to 7e-4" (measured
// 6.3e-4; the README said 6e-4, below the measurement; asserted at 2e-3 before).
constexpr double kReadmeMemoryRel = 7e-4;
constexpr double kReadmeTurnUp = 1.144,
                 kReadmeTurnDown = 1.287;    // "it turns at M = 1.144 and 1.287"
constexpr double kReadmeMachDigit = 5e-4;    // the rounding of 3 decimals
constexpr double kReadmePeakPercent = 0.05;  // "peaks at 0.05% of the steady LCO"
constexpr double kReadmePeakPercentTol = 0.005;
// "converged to 0.31% in dtau, Mach nodes and moments" (measured 3.01e-3 for the Mach term
// always dropped; the README said 0.3%, and this test asserted 1%).
constexpr double kReadmeConvergedRel = 3.1e-3;

TEST(PotentialTrajectory, ConstantTrajectoryReproducesConstantFlow) {
  const double exact = constant_trajectory_difference(1);
  const double startup = constant_trajectory_difference(4);
  const double roundoff = kReadmeConstantAb1, start_up_tolerance = 1e-4;
  std::printf(
      "[ constant ] max |q_traj - q_const| / max |q|: AB1 %.3g (tolerance %.1g), AB4 %.3g "
      "(tolerance %.1g)\n",
      exact, roundoff, startup, start_up_tolerance);
  EXPECT_LT(exact, roundoff);
  EXPECT_LT(startup, start_up_tolerance);
}

namespace {

// The memory part of the force for a prescribed motion q(tau) along M(tau), lambda constant:
// the model (fed by commits) against an independent quadrature with the exact kernels of each
// past state's own Mach number.
struct MemoryCheck {
  double rel_error = 0, magnitude = 0;
  // With the current state passed to force(): the memory is f/lambda - S(M) q - D(M) q_s, so
  // it includes the Euler-Maclaurin end correction (which acts on the current state).
  double rel_error_current = 0;
};
MemoryCheck memory_against_exact(double m0, double dmdtau, int moment_order) {
  const int n = 3;
  const double lambda = 200, mu = 0.1, dtau = 2e-4, T = 0.12;
  const double r = std::sqrt(lambda / mu);
  auto mach = [&](double tau) { return m0 + dmdtau * tau; };
  auto q = [&](double tau, int i) { return std::sin(9.0 * (i + 1) * tau + i) * (1.0 + tau); };
  auto qd = [&](double tau, int i) {
    return 9.0 * (i + 1) * std::cos(9.0 * (i + 1) * tau + i) * (1.0 + tau) +
           std::sin(9.0 * (i + 1) * tau + i);
  };
  const double mlo = std::min(mach(0), mach(T)), mhi = std::max(mach(0), mach(T));
  const double h = aero::trajectory_grid_spacing(dtau, lambda, mu);
  aero::TrajectoryFlowOptions to;
  to.moment_order = moment_order;
  auto model =
      aero::make_potential_trajectory(node_tables(aero::mach_nodes(mlo, mhi, {}, 0.1), n, h), to);
  const int N = static_cast<int>(std::lround(T / dtau));
  Eigen::VectorXd qv(n), vv(n), f(n);
  auto state = [&](double tau) {
    for (int i = 0; i < n; ++i) qv(i) = q(tau, i), vv(i) = qd(tau, i);
  };
  state(0);
  model->init({mach(0), lambda, mu}, 0.0, qv, vv);
  for (int k = 0; k < N; ++k) {
    const double tau = k * dtau;
    model->set_flow({mach(tau), lambda, mu});
    state(tau);
    model->commit(tau, qv, vv);
  }
  const double tend = N * dtau;
  model->set_flow({mach(tend), lambda, mu});
  model->force(tend, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), f);
  const Eigen::VectorXd memory = f / lambda;
  // The same with the current state: the instantaneous piston part S(M) q + D(M) q_s removed.
  state(tend);
  model->force(tend, qv, vv, f);
  Eigen::MatrixXd S, D;
  aero::piston_matrices(spec(mach(tend), n, 0.01), S, D);
  const Eigen::VectorXd memory_current = f / lambda - S * qv - D * (vv / r);

  // Reference: int H(s_end - s(tau); M(tau)) q(tau) + I(...) q_s(tau) ds, Gauss-Legendre
  // (4 points) on every step interval, exact kernels at each point's own Mach number.
  const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                        0.8611363115940526};
  const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                        0.3478548451374538};
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(n), x(2 * n);
  Eigen::MatrixXd H, I;
  const double send = tend * r;
  for (int k = 0; k < N; ++k) {
    for (int g = 0; g < 4; ++g) {
      const double tau = (k + 0.5 + 0.5 * gx[g]) * dtau;
      const double age = send - tau * r;
      const double m = mach(tau);
      if (age >= m / (m - 1)) continue;
      const aero::AdmittanceKernels ker(spec(m, n, 0.01));
      ker.evaluate(age, H, I);
      for (int i = 0; i < n; ++i) x(i) = q(tau, i), x(n + i) = qd(tau, i) / r;
      ref += (0.5 * gw[g] * dtau * r) * (H * x.head(n) + I * x.tail(n));
    }
  }
  MemoryCheck c;
  c.magnitude = ref.cwiseAbs().maxCoeff();
  c.rel_error = (memory - ref).cwiseAbs().maxCoeff() / c.magnitude;
  c.rel_error_current = (memory_current - ref).cwiseAbs().maxCoeff() / c.magnitude;
  return c;
}

}  // namespace

TEST(PotentialTrajectory, MemoryMatchesExactKernelsOfEachPastMach) {
  // Constant M: the error of the grid quadrature and the s-interpolation alone.
  const MemoryCheck flat = memory_against_exact(1.6, 0.0, 2);
  // M from 1.6 to 1.36 within the 0.12 time units of memory (s_max 2.7 .. 3.8 panel lengths):
  // far faster than any launch trajectory, so the Mach interpolation is exercised hard.
  const MemoryCheck fast2 = memory_against_exact(1.6, -2.0, 2);
  const MemoryCheck fast3 = memory_against_exact(1.6, -2.0, 3);
  const MemoryCheck fast1 = memory_against_exact(1.6, -2.0, 1);
  const MemoryCheck adaptive = memory_against_exact(1.6, -2.0, -1);  // the default
  std::printf(
      "[ memory   ] rel. error vs exact kernels: constant M %.2e; M(tau) moments<=1 %.2e, "
      "<=2 %.2e, <=3 %.2e, adaptive %.2e (|memory| %.3g)\n",
      flat.rel_error, fast1.rel_error, fast2.rel_error, fast3.rel_error, adaptive.rel_error,
      fast2.magnitude);
  std::printf(
      "[ memory   ] with the current state (end correction): constant M %.2e, M(tau) exact "
      "cubic %.2e\n",
      flat.rel_error_current, fast3.rel_error_current);
  // The quadrature error of the constant-M case sets the scale; the exact cubic in M
  // (moment order 3) and the adaptive order (the default) must stay within a few times it.
  const double tolerance = kReadmeMemoryRel;
  EXPECT_LT(flat.rel_error, tolerance);
  EXPECT_LT(fast3.rel_error, tolerance);
  EXPECT_LT(fast3.rel_error, fast2.rel_error);  // the cubic term matters at this rate
  EXPECT_LT(adaptive.rel_error, tolerance);     // and the adaptive order sees that
  // The end correction (h^2/12) K'(0; M) x(s) removes the O(h^2) part of the quadrature error.
  EXPECT_LT(flat.rel_error_current, 0.2 * flat.rel_error);
  EXPECT_LT(fast3.rel_error_current, tolerance);
}

namespace {

// The appendix C trajectory through the transonic dip (thesis 5.4.3, Fig. 5.20), run from the
// shipped example input: the envelope of w/h at xi = 0.75 per unit of tau, with M and lambda.
struct DipRun {
  std::vector<double> tau, mach, lambda, envelope;
};
DipRun run_dip(double dtau = 0, double node_spacing = 0.1, int moment_order = -1) {
  const std::string file = test::source_dir() + "/examples/appendix-c-dip.inp";
  input::Configuration c = input::configure_located(input::ParameterSet::parse_file(file), file);
  if (dtau > 0) c.integrator.dtau = dtau;
  integrate::AeroResources res;
  res.moment_order = moment_order;
  res.trajectory = std::make_shared<const trajectory::Trajectory>(trajectory::read(
      test::source_dir() + "/examples/" + c.trajectory.file, c.trajectory.first_data_line));
  for (const aero::AdmittanceSpec& s :
       integrate::trajectory_admittance_specs(c, *res.trajectory, node_spacing)) {
    res.mach_nodes.mach.push_back(s.mach);
    res.mach_nodes.tables.push_back(
        std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(s)));
  }
  integrate::Simulation sim = integrate::assemble(c, res);
  DipRun d;
  const Eigen::RowVectorXd row = sim.shapes.row(2);  // xi = 0.75
  double peak = 0;
  int window = 0;
  integrate::integrate(
      *sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
      [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        peak = std::max(peak, std::abs(row.dot(q)));
        if (tau >= window + 1 - 1e-9) {
          d.tau.push_back(window + 0.5);
          const aero::FlowState f = sim.schedule(window + 0.5);
          d.mach.push_back(f.mach);
          d.lambda.push_back(f.lambda);
          d.envelope.push_back(peak);
          peak = 0;
          ++window;
        }
        return true;
      },
      sim.schedule);
  return d;
}

// Steady limit cycle of the same case at constant (M, lambda): max |w/h| at xi = 0.75 over
// 100 <= tau < 150 (settled: the same to 4 digits over 100..400 in a longer run).
double steady_lco(double mach, double lambda) {
  const std::string file = test::source_dir() + "/examples/appendix-c-dip.inp";
  input::Configuration c = input::configure_located(input::ParameterSet::parse_file(file), file);
  c.trajectory.enabled = false;
  c.aero.flow.mach = mach;
  c.aero.flow.lambda = lambda;
  c.integrator.max_tau = 150;
  integrate::AeroResources res;
  res.table = std::make_shared<const aero::AdmittanceTable>(
      aero::compute_admittance(integrate::admittance_spec(c)));
  integrate::Simulation sim = integrate::assemble(c, res);
  const Eigen::RowVectorXd row = sim.shapes.row(2);
  double amp = 0;
  integrate::integrate(
      *sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
      [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        if (tau >= 100) amp = std::max(amp, std::abs(row.dot(q)));
        return true;
      });
  return amp;
}

}  // namespace

// Appendix C: the excitation decays while the panel is below the boundary, grows once the
// trajectory is above it (M ~ 1.115 in the thesis) and decays after it leaves (M ~ 1.315).
// Checked against the p-method (independent: exact kernels in the Laplace domain) at the
// trajectory's own (M, lambda): the envelope's growth rate must follow the instantaneous
// growth rate, and the Mach numbers where the envelope turns must lie just after the
// p-method's crossings (the motion lags the flow: thesis 5.4.2).
TEST(PotentialTrajectory, AppendixCTransonicDip) {
  const DipRun d = run_dip();
  ASSERT_GE(d.envelope.size(), 79u);
  // Envelope growth rate per unit tau, central differences of log(envelope) over 4 tau.
  auto growth = [&](std::size_t k) {
    return (std::log(d.envelope[k + 2]) - std::log(d.envelope[k - 2])) /
           (d.tau[k + 2] - d.tau[k - 2]);
  };
  structure::PlateSpec ps;
  ps.poisson = 0.3;  // the nu of the references (Dowell's panels)
  ps.modes_x = 4;
  ps.nonlinear = false;
  const structure::PlateModel linear(ps);
  auto pmethod = [&](double mach, double lambda) {
    const aero::AdmittanceKernels k(spec(mach, 4, 0.01));
    double g = -1e300;
    for (const auto& r : stability::potential_roots(linear, k, lambda, 0.1))
      g = std::max(g, r.real());
    return g;
  };
  // Crossings of the quasi-steady boundary along the path (sign changes of the p-method
  // growth), and the turning points of the envelope.
  double cross_in = 0, cross_out = 0, turn_up = 0, turn_down = 0, prev_g = 0, prev_e = 0;
  for (std::size_t k = 4; k + 4 < d.envelope.size(); k += 2) {
    const double g = pmethod(d.mach[k], d.lambda[k]);
    const double e = growth(k);
    if (k > 4 && prev_g < 0 && g >= 0 && cross_in == 0) cross_in = d.mach[k];
    if (k > 4 && prev_g >= 0 && g < 0 && cross_in > 0 && cross_out == 0) cross_out = d.mach[k];
    if (k > 4 && prev_e < 0 && e >= 0 && turn_up == 0) turn_up = d.mach[k];
    if (k > 4 && prev_e >= 0 && e < 0 && turn_up > 0 && turn_down == 0) turn_down = d.mach[k];
    if (k % 8 == 0)
      std::printf(
          "[ dip      ] tau %5.1f M %.4f lambda %.3f: max|w/h| %.3e, growth %+.4f, "
          "p-method %+.4f\n",
          d.tau[k], d.mach[k], d.lambda[k], d.envelope[k], e, g);
    prev_g = g;
    prev_e = e;
  }
  double peak = 0, peak_mach = 0;
  for (std::size_t k = 10; k < d.envelope.size(); ++k)
    if (d.envelope[k] > peak) peak = d.envelope[k], peak_mach = d.mach[k];
  std::printf(
      "[ dip      ] p-method boundary crossed at M %.3f and %.3f (thesis 1.115, 1.315); "
      "envelope turns at M %.3f and %.3f; peak %.3e at M %.3f; start %.3e\n",
      cross_in, cross_out, turn_up, turn_down, peak, peak_mach, d.envelope[0]);
  // Our boundaries lie 3-5% above the thesis' (table 5.4); the trajectory runs nearly
  // parallel to the boundary in the dip, so that shifts the crossings by about 0.03 in M.
  EXPECT_NEAR(cross_in, 1.115, 0.04);
  EXPECT_NEAR(cross_out, 1.315, 0.04);
  // The motion lags the flow: it turns after the boundary, within a short Mach interval.
  EXPECT_GE(turn_up, cross_in - 0.005);
  EXPECT_LT(turn_up, cross_in + 0.05);
  EXPECT_GE(turn_down, cross_out - 0.005);
  EXPECT_LT(turn_down, cross_out + 0.05);
  EXPECT_NEAR(turn_up, kReadmeTurnUp, kReadmeMachDigit) << "README: turns at M = 1.144";
  EXPECT_NEAR(turn_down, kReadmeTurnDown, kReadmeMachDigit) << "README: turns at M = 1.287";
  // The initial excitation has decayed before the growth starts; the peak stays a small
  // fraction of it and of the steady LCO at the point of fastest growth (5.4.3).
  EXPECT_LT(peak, 0.2 * d.envelope[0]);
  const double lco = steady_lco(1.18, 19.531);
  std::printf(
      "[ dip      ] steady LCO at M 1.18, lambda 19.531: max|w/h| %.4f; trajectory peak "
      "%.2e = %.3f%% of it (thesis: about 2%%)\n",
      lco, peak, 100 * peak / lco);
  EXPECT_GT(lco, 0.05);
  EXPECT_LT(peak, 0.02 * lco);
  EXPECT_NEAR(100 * peak / lco, kReadmePeakPercent, kReadmePeakPercentTol)
      << "README: peaks at 0.05% of the steady LCO";
}

namespace {
struct Peak {
  double amplitude = 0, mach = 0, minimum = 1e300, minimum_mach = 0;
};
Peak peak_of(const DipRun& d) {
  Peak p;
  for (std::size_t k = 10; k < d.envelope.size(); ++k) {
    if (d.envelope[k] > p.amplitude) p.amplitude = d.envelope[k], p.mach = d.mach[k];
    if (d.mach[k] < 1.2 && d.envelope[k] < p.minimum)
      p.minimum = d.envelope[k], p.minimum_mach = d.mach[k];
  }
  return p;
}
}  // namespace

// The appendix C result converges: halving Delta tau, halving the Mach-node spacing and
// always dropping the cubic Mach term each change the peak and the minimum of the envelope by
// less than the stated tolerance; the adaptive Mach order (default) equals the exact cubic.
TEST(PotentialTrajectory, AppendixCConvergesInStepNodesAndMoments) {
  const Peak base = peak_of(run_dip());
  const Peak fine_step = peak_of(run_dip(5e-4));
  const Peak fine_nodes = peak_of(run_dip(0, 0.05));
  const Peak quadratic = peak_of(run_dip(0, 0.1, 2));
  const Peak exact = peak_of(run_dip(0, 0.1, 3));
  auto rel = [](double a, double b) { return std::abs(a - b) / std::abs(b); };
  std::printf(
      "[ converge ] peak max|w/h| (M) / minimum (M): base %.5e (%.3f) / %.5e (%.3f)\n"
      "[ converge ] dtau/2 %.5e (%.3f) / %.5e: %.4e / %.4e\n"
      "[ converge ] nodes/2 %.5e (%.3f) / %.5e: %.4e / %.4e\n"
      "[ converge ] moments<=2 %.5e (%.3f) / %.5e: %.4e / %.4e\n"
      "[ converge ] moments<=3 (exact cubic) %.5e / %.5e: %.4e / %.4e\n",
      base.amplitude, base.mach, base.minimum, base.minimum_mach, fine_step.amplitude,
      fine_step.mach, fine_step.minimum, rel(base.amplitude, fine_step.amplitude),
      rel(base.minimum, fine_step.minimum), fine_nodes.amplitude, fine_nodes.mach,
      fine_nodes.minimum, rel(base.amplitude, fine_nodes.amplitude),
      rel(base.minimum, fine_nodes.minimum), quadratic.amplitude, quadratic.mach, quadratic.minimum,
      rel(base.amplitude, quadratic.amplitude), rel(base.minimum, quadratic.minimum),
      exact.amplitude, exact.minimum, rel(base.amplitude, exact.amplitude),
      rel(base.minimum, exact.minimum));
  // The adaptive order (the default, base) equals the exact cubic far inside the tolerance.
  EXPECT_LT(rel(exact.amplitude, base.amplitude), 1e-4);
  EXPECT_LT(rel(exact.minimum, base.minimum), 1e-4);
  // The envelope is exp(int growth dtau) over ~60 units of tau: 1% in it is 1.7e-4 in the
  // mean growth rate, a tenth of a percent of the rates along the path.
  const double tolerance = kReadmeConvergedRel;
  for (const Peak& p : {fine_step, fine_nodes, quadratic}) {
    EXPECT_LT(rel(p.amplitude, base.amplitude), tolerance);
    EXPECT_LT(rel(p.minimum, base.minimum), tolerance);
    EXPECT_NEAR(p.mach, base.mach, 0.011);
  }
}

namespace {

// lambda ramp at M = 1.8 (2-D pinned, 4 modes, mu = 0.1, immovable edges), potential flow:
// lambda0 for tau < 10 (the LCO settles), then linearly to lambda1 over T, then held.
struct RampResult {
  double at_crossing = 0;  // max |w/h| at xi = 0.75 within 0.5 after lambda < 0.95 lambda_c
  double at_probe = 0;     // max |w/h| within +-0.5 of the time lambda passes `probe`
};
RampResult potential_ramp(double lambda0, double lambda1, double T, double lambda_c, double probe) {
  structure::PlateSpec ps;
  ps.poisson = 0.3;  // the nu of the references (Dowell's panels)
  ps.modes_x = 4;
  ps.nonlinear = true;
  ps.immovable_edges = true;
  const structure::PlateModel p(ps);
  const double mu = 0.1, dtau = 5e-4, mach = 1.8;
  const double h = aero::trajectory_grid_spacing(dtau, std::max(lambda0, lambda1), mu);
  aero::TrajectoryFlowOptions to;
  auto model = aero::make_potential_trajectory(node_tables({mach}, 4, h), to);
  auto lam = [&](double tau) {
    return tau < 10 ? lambda0 : lambda0 + (lambda1 - lambda0) * std::min(1.0, (tau - 10) / T);
  };
  integrate::IntegratorOptions o;
  o.dtau = dtau;
  o.max_tau = 10 + T + 1;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(4), v0 = q0;
  v0(0) = 0.01;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  double crossed = -1, probe_time = -1;
  for (double t = 10; t <= 10 + T; t += 1e-3)
    if (probe_time < 0 && lam(t) <= probe) probe_time = t;
  RampResult r;
  integrate::integrate(
      p, *model, {mach, lambda0, mu}, o, q0, v0,
      [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        const double w = std::abs(row.dot(q));
        if (crossed < 0 && lam(tau) < 0.95 * lambda_c) crossed = tau;
        if (crossed >= 0 && tau < crossed + 0.5) r.at_crossing = std::max(r.at_crossing, w);
        if (std::abs(tau - probe_time) < 0.5) r.at_probe = std::max(r.at_probe, w);
        return true;
      },
      [&](double tau) {
        return aero::FlowState{mach, lam(tau), mu};
      });
  return r;
}

}  // namespace

// The delay of 5.4.2 with potential flow: ramping lambda down through the boundary, the panel
// still oscillates when the steady result (below the boundary: at rest) says it should not, and
// more so for a fast ramp; a slow ramp follows the steady LCO.
TEST(PotentialTrajectory, SlowRampFollowsTheLcoFastRampLags) {
  structure::PlateSpec ps;
  ps.poisson = 0.3;  // the nu of the references (Dowell's panels)
  ps.modes_x = 4;
  ps.nonlinear = false;
  const aero::AdmittanceKernels k(spec(1.8, 4, 0.01));
  stability::OnsetOptions oo;
  oo.start = 300;
  oo.step = 50;
  oo.limit = 2000;
  oo.rel_tolerance = 1e-5;
  const double lc = stability::potential_flutter_onset(structure::PlateModel(ps), k, 0.1, oo).value;
  const double probe = 1.2 * lc;
  const RampResult steady = potential_ramp(probe, probe, 30.0, lc, probe);  // constant 1.2 lc
  const RampResult fast = potential_ramp(1.4 * lc, 0.8 * lc, 2.0, lc, probe);
  const RampResult slow = potential_ramp(1.4 * lc, 0.8 * lc, 40.0, lc, probe);
  std::printf(
      "[ delay    ] M 1.8, lambda_c %.2f: steady LCO at 1.2 lambda_c %.4f; slow ramp "
      "there %.4f; |w/h| after crossing 0.95 lambda_c: fast %.4f, slow %.4f\n",
      lc, steady.at_probe, slow.at_probe, fast.at_crossing, slow.at_crossing);
  EXPECT_NEAR(slow.at_probe, steady.at_probe, 0.1 * steady.at_probe);
  // The steady result there is 0; the fast ramp still carries a tenth of the LCO or more.
  EXPECT_GT(fast.at_crossing, 0.1 * steady.at_probe);
  EXPECT_GT(fast.at_crossing, 3 * slow.at_crossing);
}
