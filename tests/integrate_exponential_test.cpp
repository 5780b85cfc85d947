// Exponential Adams–Bashforth (ETD-AB, lib/integrate/detail/exponential.*): the linear part exact,
// observed orders 1..4 with membrane forces, stability independent of the stiffest mode, the
// limit cycle and the potential-flow growth rate at steps the explicit scheme cannot take.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "input/config.hpp"
#include "integrate/integrate.hpp"
#include "integrate/detail/exponential.hpp"
#include "run/simulation.hpp"
#include "panel_util.hpp"
#include "potential_growth.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;
using taifun::test::near_rel;

namespace {

integrate::IntegratorOptions options(integrate::Method m, int order, double dtau, double T) {
  integrate::IntegratorOptions o;
  o.method = m;
  o.order = order;
  o.dtau = dtau;
  o.max_tau = T;
  return o;
}

constexpr auto kExp = integrate::Method::Exponential;
constexpr auto kAB = integrate::Method::AdamsBashforth;

struct Marched {
  integrate::RunSummary summary;
  double growth = 0;     // least-squares slope of ln(energy)/2 over the second half
  double amplitude = 0;  // max |w/h| at xi = 0.75 over the last quarter
  Eigen::VectorXd q;     // last state
};

Marched march(const structure::PlateModel& p, aero::AeroModel& aero, const aero::FlowState& flow,
              const integrate::IntegratorOptions& o, const Eigen::VectorXd& q0,
              const Eigen::VectorXd& v0) {
  const double T = o.max_tau;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  Marched m;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  m.summary = integrate::integrate(
      p, aero, flow, o, q0, v0,
      [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
        if (t > 0.75 * T) m.amplitude = std::max(m.amplitude, std::abs(row.dot(q)));
        if (t > 0.5 * T) {
          const double e = std::log(q.dot(p.bending_stiffness() * q) + v.dot(p.mass() * v));
          n += 1, sx += t, sy += e, sxx += t * t, sxy += t * e;
        }
        m.q = q;
        return true;
      });
  m.growth = 0.5 * (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return m;
}

// Piston theory at M = 2, lambda = 2 lm, mu = 2 mom, q(0) = 1e-4 in mode 1.
Marched march_piston(const structure::PlateModel& p, double lm, double mom,
                     const integrate::IntegratorOptions& o) {
  auto aero = aero::make_piston(p);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 1e-4;
  return march(p, *aero, {2.0, 2.0 * lm, 2.0 * mom}, o, q0, v0);
}

}  // namespace

TEST(IntegrateExponential, PhiFunctionsAtSmallAndLargeArguments) {
  // Scalar z: phi_1 = (e^z - 1)/z etc. in closed form for |z| large enough to be accurate,
  // Taylor series 1/j! + z/(j+1)! for tiny z, where the closed forms cancel.
  for (double z : {-30.0, -1.0, 0.5, 3.0}) {
    const auto ph = integrate::phi_functions(Eigen::MatrixXd::Constant(1, 1, z),
                                             Eigen::MatrixXd::Ones(1, 1), 3);
    const double e = std::exp(z);
    EXPECT_TRUE(near_rel(ph[0](0, 0), e, 1e-13)) << z;
    EXPECT_TRUE(near_rel(ph[1](0, 0), (e - 1) / z, 1e-13)) << z;
    EXPECT_TRUE(near_rel(ph[2](0, 0), (e - 1 - z) / (z * z), 1e-12)) << z;
    EXPECT_TRUE(near_rel(ph[3](0, 0), (e - 1 - z - z * z / 2) / (z * z * z), 1e-11)) << z;
  }
  const double z = 1e-9;
  const auto ph =
      integrate::phi_functions(Eigen::MatrixXd::Constant(1, 1, z), Eigen::MatrixXd::Ones(1, 1), 4);
  EXPECT_TRUE(near_rel(ph[1](0, 0), 1 + z / 2, 1e-15));
  EXPECT_TRUE(near_rel(ph[2](0, 0), 0.5 + z / 6, 1e-15));
  EXPECT_TRUE(near_rel(ph[3](0, 0), 1.0 / 6 + z / 24, 1e-15));
  EXPECT_TRUE(near_rel(ph[4](0, 0), 1.0 / 24 + z / 120, 1e-15));
}

TEST(IntegrateExponential, FreeModeKeepsItsAmplitudeOver1000Periods) {
  // One undamped pinned mode, q = cos(pi^2 tau), ten steps per period: the linear part is
  // integrated exactly, so only round-off remains (AB4 at this step diverges at once).
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 1, false));
  auto none = aero::make_no_aero(p);
  const double w = std::numbers::pi * std::numbers::pi, period = 2 * std::numbers::pi / w;
  for (int order = 1; order <= 4; ++order) {
    Eigen::VectorXd q0(1), v0(1);
    q0 << 1.0;
    v0 << 0.0;
    double worst = 0, phase = 0;
    const auto s = integrate::integrate(
        p, *none, {}, options(kExp, order, 0.1 * period, 1000 * period), q0, v0,
        [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
          worst = std::max(worst, std::abs(std::hypot(q(0), v(0) / w) - 1.0));
          phase = std::max(phase, std::abs(q(0) - std::cos(w * t)));
          return true;
        });
    EXPECT_EQ(s.status, integrate::Status::Completed);
    EXPECT_EQ(s.steps, 10000u);
    EXPECT_LT(worst, 1e-10) << "order " << order;
    EXPECT_LT(phase, 1e-9) << "order " << order;
  }
  Eigen::VectorXd q0 = Eigen::VectorXd::Ones(1), v0 = Eigen::VectorXd::Zero(1);
  const auto ab =
      integrate::integrate(p, *none, {}, options(kAB, 4, 0.1 * period, 1000 * period), q0, v0, {});
  EXPECT_EQ(ab.status, integrate::Status::Diverged);
}

TEST(IntegrateExponential, ObservedOrderWithMembraneForces) {
  // 2-D pinned panel, 4 modes, immovable edges, piston theory below flutter, large amplitude
  // (membrane forces of the order of the bending forces): the error at tau = 1 against a
  // fine-step solution falls like dtau^k.
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 4, true));
  auto aero = aero::make_piston(p);
  const aero::FlowState flow{2.0, 400.0, 0.02};
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(4), v0 = q0;
  q0(0) = 1.0;
  q0(1) = 0.3;
  auto end_state = [&](int order, double dtau) {
    Eigen::VectorXd last;
    integrate::integrate(
        p, *aero, flow, options(kExp, order, dtau, 1.0), q0, v0,
        [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
          last = q;
          return true;
        });
    return last;
  };
  const Eigen::VectorXd ref = end_state(4, 1.0 / 25600);
  for (int order = 1; order <= 4; ++order) {
    const double h = order == 1 ? 1.0 / 12800 : order == 4 ? 1.0 / 800 : 1.0 / 1600;
    const double e1 = (end_state(order, h) - ref).norm();
    const double e2 = (end_state(order, h / 2) - ref).norm();
    const double observed = std::log2(e1 / e2);
    std::printf("[ ETD-AB   ] order %d: errors %.3e %.3e, observed order %.2f\n", order, e1, e2,
                observed);
    EXPECT_GT(observed, order - 0.3) << "order " << order;
    EXPECT_LT(observed, order + 0.5) << "order " << order;
  }
}

TEST(IntegrateExponential, StabilityDoesNotDependOnTheStiffestMode) {
  // 24 clamped modes (omega_max dtau ~ 12 at dtau = 2e-3, far outside every AB region):
  // below the piston flutter boundary the run stays bounded and decays at the eigenvalue rate,
  // above it grows at the eigenvalue rate. AB4 at the same step diverges.
  const structure::PlateModel p(test::panel_spec(modes::Edge::Clamped, 0.0, 24, false));
  const auto onset = stability::piston_flutter_onset(p, 0.01);
  ASSERT_TRUE(onset.found);
  const double dtau = 2e-3;
  EXPECT_GT(stability::natural_frequencies(p).maxCoeff() * dtau, 10.0);
  for (double factor : {0.9, 1.05}) {
    const double lm = factor * onset.value;
    const double ge = stability::growth_rate(p, lm * p.slope(), std::sqrt(lm * 0.01) * p.mass());
    // Long enough for the least-damped (flutter) mode to dominate, short enough not to overflow.
    const Marched m = march_piston(p, lm, 0.01, options(kExp, 4, dtau, ge < 0 ? 10.0 : 8.0 / ge));
    ASSERT_EQ(m.summary.status, integrate::Status::Completed) << m.summary.message;
    if (factor < 1) {
      EXPECT_LT(m.growth, 0.0);
      EXPECT_LT(m.q.norm(), 1e-4) << "bounded and decaying";
    } else {
      EXPECT_GT(m.growth, 0.0);
    }
    EXPECT_TRUE(near_rel(m.growth, ge, 0.05)) << "lambda/M = " << lm;
  }
  const Marched ab = march_piston(p, 0.9 * onset.value, 0.01, options(kAB, 4, dtau, 10.0));
  EXPECT_EQ(ab.summary.status, integrate::Status::Diverged);
}

TEST(IntegrateExponential, LimitCycleAtCoarseStep) {
  // The LCO of IntegrateMarching.LimitCycleConvergesInModesAndTimeStep (2-D pinned, piston,
  // lambda/M = 500, mu/M = 0.01, 8 modes, converged 0.7565) at dtau = 1e-3, where AB4 is
  // unstable (omega_8 dtau = 0.63 > 0.43).
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 8, true));
  const Marched m = march_piston(p, 500.0, 0.01, options(kExp, 4, 1e-3, 20.0));
  ASSERT_EQ(m.summary.status, integrate::Status::Completed);
  EXPECT_NEAR(m.growth, 0.0, 1e-3) << "not a limit cycle";
  std::printf("[ ETD-AB   ] LCO amplitude at dtau = 1e-3: %.6f\n", m.amplitude);
  EXPECT_TRUE(near_rel(m.amplitude, 0.7565, 5e-3));
  const Marched ab = march_piston(p, 500.0, 0.01, options(kAB, 4, 1e-3, 20.0));
  EXPECT_NE(ab.summary.status, integrate::Status::Completed);
}

// The growth rate of a linear potential-flow run: tests/potential_growth.hpp (marched_growth).

TEST(IntegrateExponential, PotentialFlowGrowthRateMatchesPMethod) {
  // Table 5.4 case M = 1.6, 2-D pinned, 4 modes, mu = 0.1: growth rate at 1.05 lambda_crit
  // from time marching against the Laplace-domain roots (p-method). The memory convolution is
  // the trapezoid rule on its s-grid ds = dtau sqrt(lambda/mu) = 0.067 with the Euler-Maclaurin
  // end correction (without it: -0.91 % at dtau = 1e-3, -0.22 % at 5e-4, ratio 4.2 on halving;
  // with it -0.05 % and -0.005 %); ETD-AB4 and AB4 agree to 1e-4 there.
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 4, false));
  const double mach = 1.6, mu = 0.1;
  aero::AdmittanceSpec ks;
  ks.mach = mach;
  ks.aspect_ratio = 0.0;
  ks.modes_x = 4;
  ks.ds = 0.01;
  const aero::AdmittanceKernels kernels(ks);
  stability::OnsetOptions oo;
  oo.start = 360.0;
  oo.step = 16.0;
  oo.limit = 1e4;
  oo.rel_tolerance = 1e-6;
  const auto crit = stability::potential_flutter_onset(p, kernels, mu, oo);
  ASSERT_TRUE(crit.found);
  const double lambda = 1.05 * crit.value;
  double expected = -1e300, omega = 0;
  for (const auto& r : stability::potential_roots(p, kernels, lambda, mu))
    if (r.real() > expected) expected = r.real(), omega = std::abs(r.imag());
  const double e1 = test::marched_growth(p, mach, lambda, mu, omega, 1e-3, 6.0, {}, kExp);
  const double a1 = test::marched_growth(p, mach, lambda, mu, omega, 1e-3, 6.0, {}, kAB);
  const double e2 = test::marched_growth(p, mach, lambda, mu, omega, 5e-4, 6.0, {}, kExp);
  std::printf(
      "[ ETD-AB   ] M=1.6 lambda=%.2f (1.05 lambda_crit): p-method %.5f, ETD-AB4 %.5f (dtau "
      "1e-3), AB4 %.5f (1e-3), ETD-AB4 %.5f (5e-4)\n",
      lambda, expected, e1, a1, e2);
  EXPECT_TRUE(near_rel(e1, a1, 1e-4)) << "the integrator is not what limits the accuracy";
  EXPECT_TRUE(near_rel(e1, expected, 1e-3));
  EXPECT_TRUE(near_rel(e2, expected, 2e-4));
  const double ratio = (expected - e1) / (expected - e2);
  EXPECT_GT(ratio, 5.0) << "better than second order in ds (the ds^2 term is corrected)";
}

TEST(IntegrateExponential, SelectedByTheCaseWithoutStepSizeWarning) {
  // 'Integration method' reaches the integrator; the AB step-size warning (12 clamped modes,
  // Delta tau = 1e-3: |s| dtau ~ 1.6 > 0.43) is given for 'adams-bashforth' only.
  const std::string base =
      "Aerodynamic model = 'piston'\nInitial velocity (1) = 0.01\nDelta tau = 0.001\n";
  auto assembled = [&](const std::string& extra) {
    return integrate::assemble(
        input::configure(input::ParameterSet::parse(base + extra, "case.inp")));
  };
  auto step_warning = [](const integrate::Simulation& sim) {
    return std::any_of(sim.warnings.begin(), sim.warnings.end(),
                       [](const std::string& w) { return w.rfind("Delta tau:", 0) == 0; });
  };
  EXPECT_EQ(assembled("").options.method, integrate::Method::Exponential);  // the default
  const std::string ab_text = "Integration method = 'adams-bashforth'\n";
  const integrate::Simulation ab = assembled(ab_text);
  EXPECT_EQ(ab.options.method, integrate::Method::AdamsBashforth);
  EXPECT_TRUE(step_warning(ab));
  const integrate::Simulation ex = assembled("Integration method = 'exponential'\n");
  EXPECT_EQ(ex.options.method, integrate::Method::Exponential);
  EXPECT_FALSE(step_warning(ex));
  EXPECT_FALSE(integrate::check_time_step(ex).applies);
  EXPECT_GT(integrate::check_time_step(ex).omega_dtau, 1.0);
  const auto bad = input::ParameterSet::parse("Integration method = 'rk4'\n", "c.inp");
  ASSERT_EQ(bad.diagnostics().size(), 1u);
  EXPECT_EQ(bad.diagnostics()[0].to_string(),
            "c.inp:1: Integration method: not one of 'adams-bashforth', 'exponential' (got 'rk4')");
  // The run itself: bounded, where AB4 diverges.
  auto run = [](integrate::Simulation& sim) {
    sim.options.max_tau = 1.0;
    return integrate::integrate(*sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
                                {});
  };
  integrate::Simulation ab_run = assembled(ab_text),
                        ex_run = assembled("Integration method = 'exponential'\n");
  EXPECT_EQ(run(ab_run).status, integrate::Status::Diverged);
  EXPECT_EQ(run(ex_run).status, integrate::Status::Completed);
}

TEST(IntegrateExponential, TrajectoryFlowChangingEveryStep) {
  // Piston theory with M(tau), lambda(tau) changing every step through the flutter onset
  // (lambda/M 200 -> 600) into the limit cycle: ETD-AB4 at dtau = 1e-3, its linear part kept at
  // a reference flow and rebuilt when the aerodynamic operators moved by 1 %, against AB4 at
  // dtau = 1e-4 (converged), and against rebuilding at every step (measured: 0.984169 both, AB4
  // 0.984226).
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 4, true));
  auto aero = aero::make_piston(p);
  const integrate::FlowSchedule schedule = [](double t) {
    const double mach = 2.0 + 0.25 * t;
    return aero::FlowState{mach, mach * (200.0 + 40.0 * t), 0.01 * mach};
  };
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(4), v0 = q0;
  q0(0) = 1e-3;
  auto run = [&](integrate::Method m, double dtau, double tolerance, integrate::RunSummary* out) {
    integrate::IntegratorOptions o = options(m, 4, dtau, 10.0);
    o.flow_tolerance = tolerance;
    double peak = 0;
    const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
    *out = integrate::integrate(
        p, *aero, schedule(0.0), o, q0, v0,
        [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
          peak = std::max(peak, std::abs(row.dot(q)));
          return true;
        },
        schedule);
    return peak;
  };
  integrate::RunSummary ref_s, ex_s, every_s;
  const double ref = run(kAB, 1e-4, 0.0, &ref_s);
  const double ex = run(kExp, 1e-3, 1e-2, &ex_s);
  const double every = run(kExp, 1e-3, 0.0, &every_s);
  std::printf(
      "[ ETD-AB   ] trajectory peak |w/h|: AB4 1e-4 %.6f, ETD-AB4 1e-3 %.6f (%zu builds), "
      "rebuilt every step %.6f (%zu builds)\n",
      ref, ex, ex_s.linear_updates, every, every_s.linear_updates);
  ASSERT_EQ(ex_s.status, integrate::Status::Completed);
  EXPECT_GT(ref, 0.1) << "the run must reach the limit cycle";
  EXPECT_TRUE(near_rel(ex, ref, 2e-4));
  EXPECT_TRUE(near_rel(every, ref, 2e-4));
  EXPECT_EQ(every_s.linear_updates, 10000u);  // the initial build, one per later step
  EXPECT_GT(ex_s.linear_updates, 10u);
  EXPECT_LT(ex_s.linear_updates, 500u);
}
