// Piston theory's three forms (lib/aero/piston.cpp, docs/piston.md): the third-order pressure
// against the simple-wave relation it expands, its generalized force against a direct
// quadrature, the supersonic form's onset against Dowell's lambda/beta and an exact mapping
// onto the classical form (which checks the damping factor), the third-order form's
// linearization, its limit cycle's asymmetry, and the input rules of `Piston theory`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "aero/aero_model.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/detail/exponential.hpp"
#include "panel_util.hpp"
#include "stability/boundary.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;
using taifun::test::near_rel;

namespace {

aero::PistonOptions form(aero::PistonTheory t, double eps = 0.0) {
  aero::PistonOptions o;
  o.theory = t;
  o.thickness_ratio = eps;
  return o;
}

// Onset lambda from the exact eigenvalues with the model's own linear operators (mu = 0
// allowed: the coalescence, where root tracking meets an exceptional point).
double onset(const structure::PlateModel& p, double mach, double mu, aero::PistonTheory t) {
  auto a = aero::make_piston(p, form(t));
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(p.size());
  const double floor = 1e-9 * stability::natural_frequencies(p).maxCoeff();
  auto growth = [&](double lambda, double*) {
    a->init({mach, lambda, mu}, 0, z, z);
    Eigen::MatrixXd Ks, Cs;
    a->linearization(Ks, Cs);
    return stability::growth_rate(p, Ks, Cs) - floor;
  };
  stability::OnsetOptions o;
  o.step = 20;
  o.rel_tolerance = 1e-12;
  const auto r = stability::find_onset(growth, o);
  EXPECT_TRUE(r.found);
  return r.value;
}

std::string violation(const std::string& text) {
  try {
    input::configure(input::ParameterSet::parse(text, "case.inp"));
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(ErrorKind::Input)) << e.what();
    return e.what();
  }
  return "";
}

const std::string kPiston =
    "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
    "Number of modes = 6\nNonlinear = .false.\n";

}  // namespace

// Delta p / (rho U^2) of the simple wave, p/p_inf = (1 + (g-1)/2 v/a)^(2g/(g-1)), with
// rho U^2 = g p_inf M^2, is the third-order form plus O((M v/U)^4).
TEST(AeroPiston, ThirdOrderPressureIsTheSimpleWaveExpansion) {
  const double g = 1.4;
  for (double mach : {2.0, 5.0}) {
    double prev = 0;
    for (double v : {0.02, 0.01, 0.005}) {
      for (double sgn : {1.0, -1.0}) {
        const double x = sgn * v * mach;  // v/a
        const double exact =
            (std::pow(1 + 0.5 * (g - 1) * x, 2 * g / (g - 1)) - 1) / (g * mach * mach);
        const double err = std::abs(aero::third_order_pressure(sgn * v, mach, g) - exact);
        EXPECT_LT(err, 0.1 * std::pow(x, 4) / (mach * mach)) << mach << " " << v;
        if (sgn > 0 && prev > 0) {
          EXPECT_GT(prev / err, 12.0) << "fourth order " << mach << " " << v;
        }
        if (sgn > 0) prev = err;
      }
    }
  }
  // The first-order term is the classical one, the second the (g+1)/4 M of Lighthill.
  EXPECT_DOUBLE_EQ(aero::third_order_pressure(1e-3, 3.0, 1.4),
                   (1e-3 + 0.6 * 3.0 * 1e-6 + 0.2 * 9.0 * 1e-9) / 3.0);
}

// f_j = lambda/eps int psi_j P3(eps V) dxi, V = W_xi + sqrt(mu/lambda) W_tau, by a midpoint rule.
TEST(AeroPiston, ThirdOrderForceMatchesDirectQuadrature) {
  for (auto edge : modes::kEdges) {
    const structure::PlateModel p(test::panel_spec(edge, 0.0, 5, false));
    const modes::Family edges = modes::family(edge);
    const double eps = 0.02, mach = 4.0, lambda = 1500, mu = 0.04;
    auto a = aero::make_piston(p, form(aero::PistonTheory::ThirdOrder, eps));
    Eigen::VectorXd q(5), v(5), f;
    q << 0.8, -0.3, 0.2, 0.05, -0.02;
    v << 10, 25, -40, 5, 30;
    a->init({mach, lambda, mu}, 0, q, v);
    a->force(0, q, v, f);
    const int N = 20000;
    Eigen::VectorXd ref = Eigen::VectorXd::Zero(5);
    for (int i = 0; i < N; ++i) {
      const double xi = (i + 0.5) / N;
      double V = 0;
      for (int k = 0; k < 5; ++k)
        V += q(k) * modes::eval(edges, k + 1, xi, 1) +
             std::sqrt(mu / lambda) * v(k) * modes::eval(edges, k + 1, xi);
      const double P = aero::third_order_pressure(eps * V, mach, 1.4) / eps;
      for (int j = 0; j < 5; ++j) ref(j) += lambda * modes::eval(edges, j + 1, xi) * P / N;
    }
    EXPECT_LT((f - ref).norm(), 1e-6 * ref.norm()) << f.transpose() << " | " << ref.transpose();
    // The linear part alone would be off by the nonlinear terms (the test can fail).
    Eigen::MatrixXd Ks, Cs;
    a->linearization(Ks, Cs);
    EXPECT_GT((Ks * q + Cs * v - ref).norm(), 1e-3 * ref.norm());
  }
}

// Without aerodynamic damping the supersonic form is the classical one with lambda/M replaced
// by lambda/beta: the onset lambda/beta is Dowell's 343.3 (2-D pinned, 6 modes).
TEST(AeroPiston, SupersonicOnsetIsDowellsLambdaOverBeta) {
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 6, false));
  for (double mach : {1.2, 2.0, 5.0}) {
    const double beta = std::sqrt(mach * mach - 1);
    const double lc = onset(p, mach, 0.0, aero::PistonTheory::Classical);
    const double ls = onset(p, mach, 0.0, aero::PistonTheory::Supersonic);
    EXPECT_TRUE(near_rel(ls, lc * beta / mach, 1e-6)) << mach;
    EXPECT_TRUE(near_rel(ls / beta, 343.3, 5e-3)) << mach;
  }
}

// With damping: supersonic (lambda, mu) has the operators lambda/beta S and
// f sqrt(lambda mu)/beta D, f = (M^2-2)/(M^2-1), i.e. those of classical (lambda', mu') with
// lambda' = lambda M/beta and mu' = f^2 (M/beta) mu: lambda_s(mu) = beta/M lambda_c(mu').
TEST(AeroPiston, SupersonicDampingFactor) {
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 6, false));
  for (double mach : {2.0, 3.0}) {
    const double beta = std::sqrt(mach * mach - 1), f = (mach * mach - 2) / (mach * mach - 1);
    const double mu = 0.1;
    const double ls = onset(p, mach, mu, aero::PistonTheory::Supersonic);
    const double lc = onset(p, mach, f * f * mach / beta * mu, aero::PistonTheory::Classical);
    EXPECT_TRUE(near_rel(ls, lc * beta / mach, 1e-7)) << mach;
    // Without the factor (f = 1) the onset would be another one.
    const double l1 = onset(p, mach, mach / beta * mu, aero::PistonTheory::Classical);
    EXPECT_FALSE(near_rel(ls, l1 * beta / mach, 1e-3)) << mach;
  }
}

// taifun-boundary: third-order piston theory enters by its linearization, the classical one.
TEST(AeroPiston, ThirdOrderLinearizationIsClassical) {
  const input::Configuration cc = input::configure(input::ParameterSet::parse(kPiston, "c.inp"));
  const input::Configuration c3 = input::configure(input::ParameterSet::parse(
      kPiston + "Piston theory = 'third-order'\nThickness ratio = 0.01\n", "c.inp"));
  const input::Configuration cs = input::configure(
      input::ParameterSet::parse(kPiston + "Piston theory = 'supersonic'\n", "c.inp"));
  const auto bc = stability::flutter_boundary(cc, {2.0, 4.0});
  const auto b3 = stability::flutter_boundary(c3, {2.0, 4.0});
  const auto bs = stability::flutter_boundary(cs, {2.0, 4.0});
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b3[i].lambda_crit, bc[i].lambda_crit);
    EXPECT_FALSE(near_rel(bs[i].lambda_crit, bc[i].lambda_crit, 1e-3));
  }
}

TEST(AeroPiston, InputRules) {
  const auto bad = input::ParameterSet::parse("Piston theory = 'newtonian'\n", "c.inp");
  ASSERT_EQ(bad.diagnostics().size(), 1u);
  EXPECT_EQ(bad.diagnostics()[0].to_string(),
            "c.inp:1: Piston theory: not one of 'classical', 'supersonic', 'third-order' (got "
            "'newtonian')");
  const std::string m1 = violation(kPiston + "Mach number = 1\nPiston theory = 'supersonic'\n");
  EXPECT_NE(m1.find("Piston theory"), std::string::npos) << m1;
  EXPECT_NE(m1.find("Mach number > 1"), std::string::npos) << m1;
  EXPECT_NE(violation(kPiston + "Mach number = 1\nPiston theory = 'third-order'\nThickness "
                                "ratio = 0.01\n")
                .find("Piston theory"),
            std::string::npos);
  EXPECT_NE(violation(kPiston + "Piston theory = 'third-order'\n").find("Thickness ratio"),
            std::string::npos);
  EXPECT_EQ(violation(kPiston + "Mach number = 1\n"), "");  // classical: M = 1 allowed
  const input::Configuration c = input::configure(input::ParameterSet::parse(
      kPiston + "Piston theory = 'third-order'\nThickness ratio = 0.01\n", "c.inp"));
  EXPECT_EQ(c.aero.piston.theory, aero::PistonTheory::ThirdOrder);
  EXPECT_DOUBLE_EQ(c.aero.piston.gamma, 1.4);
  EXPECT_DOUBLE_EQ(c.aero.piston.thickness_ratio, 0.01);
  // The library refuses M <= 1 too (a boundary asked at M = 1 with --mach).
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 2, false));
  auto a = aero::make_piston(p, form(aero::PistonTheory::Supersonic));
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(a->init({1.0, 100, 0.1}, 0, z, z), Error);
}

// Limit cycle, 2-D pinned, mu/M = 0.01, lambda/M = 500 at M = 5 (the README's classical cycle):
// the third-order form's quadratic term (g+1)/4 M (v/U)^2 >= 0 is a mean pressure on the flow
// side, so the cycle's mean deflection moves away from the flow (w < 0); the classical cycle is
// symmetric. With h/a -> 0 the third-order cycle tends to the classical one.
TEST(AeroPiston, ThirdOrderLimitCycleIsPushedAwayFromTheFlow) {
  const structure::PlateModel p(test::panel_spec(modes::Edge::Pinned, 0.0, 6, true));
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  integrate::IntegratorOptions o;
  o.method = integrate::Method::Exponential;
  o.dtau = 2e-3;
  o.max_tau = 30;
  struct Cycle {
    double mean = 0, amplitude = 0;
  };
  auto cycle = [&](const aero::PistonOptions& po) {
    auto a = aero::make_piston(p, po);
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6), v0 = q0;
    q0(0) = 0.1;
    double s = 0, n = 0, lo = 1e300, hi = -1e300;
    const auto sum = integrate::integrate(
        p, *a, {5.0, 2500.0, 0.05}, o, q0, v0,
        [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
          if (t > 20) {
            const double w = row.dot(q);
            s += w, n += 1, lo = std::min(lo, w), hi = std::max(hi, w);
          }
          return true;
        });
    EXPECT_EQ(sum.status, integrate::Status::Completed);
    return Cycle{s / n, 0.5 * (hi - lo)};
  };
  const Cycle c = cycle(form(aero::PistonTheory::Classical));
  const Cycle t = cycle(form(aero::PistonTheory::ThirdOrder, 0.01));
  const Cycle t0 = cycle(form(aero::PistonTheory::ThirdOrder, 1e-6));
  std::printf(
      "classical mean %.5f amp %.5f | third-order h/a 0.01 mean %.5f amp %.5f | 1e-6 %.6f %.6f\n",
      c.mean, c.amplitude, t.mean, t.amplitude, t0.mean, t0.amplitude);
  EXPECT_GT(c.amplitude, 0.3);
  EXPECT_LT(std::abs(c.mean), 0.02 * c.amplitude);
  EXPECT_LT(t.mean, -0.02 * t.amplitude);
  EXPECT_TRUE(near_rel(t0.amplitude, c.amplitude, 1e-3));
  EXPECT_LT(std::abs(t0.mean), 0.02 * c.amplitude);
}
