// The elastically restrained family (modes/beam_functions.hpp): its limits, orthogonality, the
// exact frequency equation of the restrained beam, and its exponential-sum form.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "modes/beam_functions.hpp"

namespace {
using taifun::modes::Edge;
using taifun::modes::Family;
namespace modes = taifun::modes;
constexpr double kPi = std::numbers::pi;

// Roots of f in (lo, hi) by bisection (f changes sign once inside).
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi), fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// beta of the m-th mode of the beam with rotational springs k at both ends, from the exact
// frequency equations (u = x - 1/2, c = cos(beta/2), s = sin(beta/2), t = tanh(beta/2)):
//   symmetric (m odd):      X = cos(beta u) - (c / cosh) cosh(beta u):  2 beta c + k (s + c t) = 0
//   antisymmetric (m even): X = sin(beta u) - (s / sinh) sinh(beta u):  2 beta s - k (c - s / t) = 0
// (from X(1) = 0 and X''(1) = -k X'(1); k = 0 gives beta = m pi, k -> infinity cos b cosh b = 1).
// The m-th root lies in (m pi, (m + 1/2) pi + 0.03) (clamped: beta_1 = 4.7300 > 1.5 pi).
double exact_beta(double k, int m) {
  auto f = [k, m](double b) {
    const double c = std::cos(b / 2), s = std::sin(b / 2), t = std::tanh(b / 2);
    if (k == HUGE_VAL) return m % 2 ? s + c * t : c - s / t;
    return m % 2 ? 2 * b * c + k * (s + c * t) : 2 * b * s - k * (c - s / t);
  };
  return bisect(f, m * kPi + 1e-9, (m + 0.5) * kPi + 0.03);
}

}  // namespace

TEST(ModesElastic, ZeroStiffnessIsThePinnedFamily) {
  EXPECT_EQ(modes::family(Edge::Elastic, 0.0), Family::Pinned);
  // and a vanishing stiffness is continuous with it: the Ritz functions equal sin(m pi x).
  const Family f = modes::family(Edge::Elastic, 1e-12);
  EXPECT_EQ(f.kind, Family::Kind::Elastic);
  for (int m = 1; m <= modes::kMaxElasticModes; ++m)
    for (double x : {0.0, 0.1, 0.37, 0.5, 0.91, 1.0})
      for (int d = 0; d <= 2; ++d)
        EXPECT_NEAR(modes::eval(f, m, x, d), modes::eval(Family::Pinned, m, x, d),
                    1e-10 * std::pow(m * kPi, d))
            << "m=" << m << " x=" << x << " d=" << d;
}

TEST(ModesElastic, FrequenciesSolveTheExactFrequencyEquation) {
  for (double k : {0.5, 1.0, 10.0, 100.0, 1e3, 1e4})
    for (int m = 1; m <= modes::kMaxElasticModes; ++m) {
      const double b = exact_beta(k, m);
      EXPECT_NEAR(modes::elastic_frequency(k, m) / (b * b) - 1.0, 0.0, 1e-6)
          << "k=" << k << " m=" << m << " exact beta^2 " << b * b;
    }
}

TEST(ModesElastic, LargeStiffnessApproachesTheClampedBeam) {
  // beta^2 of the clamped-clamped beam (cos b cosh b = 1): 22.3733, 61.6728, 120.9034, ...
  EXPECT_NEAR(exact_beta(HUGE_VAL, 1) * exact_beta(HUGE_VAL, 1), 22.3733, 1e-4);
  EXPECT_NEAR(exact_beta(HUGE_VAL, 2) * exact_beta(HUGE_VAL, 2), 61.6728, 1e-4);
  for (int m = 1; m <= modes::kMaxElasticModes; ++m) {
    const double b = exact_beta(HUGE_VAL, m);
    // The restrained beam approaches the clamped one like 1 - 4 / k (first order in 1/k).
    EXPECT_NEAR(modes::elastic_frequency(1e6, m) / (b * b) - 1.0, 0.0, 1e-5) << "m=" << m;
    EXPECT_NEAR(modes::elastic_frequency(1e4, m) / (b * b) - 1.0, 0.0, 5e-4) << "m=" << m;
  }
}

TEST(ModesElastic, FunctionsAreOrthogonalAndSatisfyTheEdgeConditions) {
  for (double k : {1.0, 100.0, 1e4}) {
    const Family f = Family::elastic(k);
    const int n = modes::kMaxElasticModes;
    const modes::Quadrature q = modes::rule_for(modes::kElasticSines, 2);
    const modes::SampledFamily v = modes::sample(f, n, q, 2);
    const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), q.w.size());
    const Eigen::MatrixXd mass = v.values[0].transpose() * w.asDiagonal() * v.values[0];
    Eigen::MatrixXd stiff = v.values[2].transpose() * w.asDiagonal() * v.values[2];
    for (int a = 1; a <= n; ++a) {
      EXPECT_NEAR(modes::eval(f, a, 0.0), 0.0, 1e-12);
      EXPECT_NEAR(modes::eval(f, a, 1.0), 0.0, 1e-12);
      for (int b = 1; b <= n; ++b)
        stiff(a - 1, b - 1) += k * (modes::eval(f, a, 0.0, 1) * modes::eval(f, b, 0.0, 1) +
                                    modes::eval(f, a, 1.0, 1) * modes::eval(f, b, 1.0, 1));
    }
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double w2 = std::pow(modes::elastic_frequency(k, a + 1), 2);
        EXPECT_NEAR(mass(a, b), a == b ? 0.5 : 0.0, 1e-11) << "k=" << k << " m=" << a + 1 << " n=" << b + 1;
        EXPECT_NEAR(stiff(a, b) / w2, a == b ? 0.5 : 0.0, 1e-9) << "k=" << k << " m=" << a + 1 << " n=" << b + 1;
      }
    // The natural condition X''(0) = k X'(0) holds in the limit of the Ritz space: to 1 %
    // of the curvature scale for the low modes.
    for (int m = 1; m <= 4; ++m) {
      const double om = modes::elastic_frequency(k, m);
      EXPECT_NEAR(modes::eval(f, m, 0.0, 2) - k * modes::eval(f, m, 0.0, 1), 0.0, 1e-2 * om)
          << "k=" << k << " m=" << m;
    }
  }
}

TEST(ModesElastic, ExponentialSumEqualsTheFunction) {
  const Family f = Family::elastic(10.0);
  for (int m = 1; m <= modes::kMaxElasticModes; ++m) {
    const modes::ExpSum e = modes::exp_sum(f, m);
    int qmax = 0;
    for (const auto& [q, c] : e.terms) qmax = std::max(qmax, std::abs(q));
    EXPECT_EQ(qmax, modes::max_wavenumber(f, m));
    for (double x : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      EXPECT_NEAR(e(x).real(), modes::eval(f, m, x), 1e-13);
      EXPECT_NEAR(e(x).imag(), 0.0, 1e-13);
      EXPECT_NEAR(e.derivative()(x).real(), modes::eval(f, m, x, 1), 1e-11);
    }
  }
  EXPECT_THROW(modes::eval(f, modes::kMaxElasticModes + 1, 0.5), taifun::Error);
  EXPECT_THROW(Family::elastic(-1.0), taifun::Error);
}
