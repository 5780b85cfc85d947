// Closed-form mode cross-correlations (lib/aero/potential/detail/correlation.hpp) against brute-force
// Gauss quadrature of their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aero/potential/detail/correlation.hpp"
#include "test_util.hpp"

namespace {

using namespace taifun::aero;
using namespace taifun::aero::potential_detail;
using taifun::modes::Family;
using taifun::modes::gauss_legendre;
using taifun::modes::GaussRule;

// The families whose exponential sums the kernels correlate (the elastic one with 34 terms).
const Family kFamilies[] = {Family::Pinned, Family::Clamped, Family::elastic(10.0)};
constexpr double kClosedFormTol = 1e-11;  // absolute, values are O(1 .. (N pi)^2)

// int_0^{1-v} f(xi) g(xi + v) dxi by a 200-point Gauss rule (exact for these trig polynomials)
template <class F, class G>
double brute(double v, F f, G g) {
  static const GaussRule r = gauss_legendre(200);
  const double L = 1.0 - v;
  double sum = 0.0;
  for (std::size_t q = 0; q < r.x.size(); ++q) {
    const double xi = 0.5 * L * (r.x[q] + 1.0);
    sum += 0.5 * L * r.w[q] * f(xi) * g(xi + v);
  }
  return sum;
}

TEST(PotentialCorrelation, GaussLegendreIntegratesPolynomials) {
  for (int n : {1, 2, 5, 16, 64}) {
    const GaussRule g = gauss_legendre(n);
    double s0 = 0.0, s2 = 0.0;
    for (int q = 0; q < n; ++q) {
      s0 += g.w[q];
      s2 += g.w[q] * std::pow(g.x[q], 2 * n - 2);
    }
    EXPECT_NEAR(s0, 2.0, 1e-14) << "n=" << n;
    EXPECT_NEAR(s2, 2.0 / (2 * n - 1), 1e-14) << "n=" << n;
  }
}

TEST(PotentialCorrelation, ModeExpSumMatchesModeFunction) {
  for (const Family e : kFamilies)
    for (int m : {1, 2, 3, 7, 12})
      for (double xi : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
        const ExpSum X = taifun::modes::exp_sum(e, m);
        EXPECT_NEAR(X(xi).real(), taifun::modes::eval(e, m, xi), 1e-13);
        EXPECT_NEAR(X(xi).imag(), 0.0, 1e-13);
        EXPECT_NEAR(X.derivative()(xi).real(),
                    taifun::modes::eval(e, m, xi, 1), 1e-11);
      }
}

TEST(PotentialCorrelation, ClosedFormsMatchQuadrature) {
  const int n = 6;
  double worst = 0.0;
  for (const Family e : kFamilies) {
    const FamilyCorrelation fc(e, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (double v : {0.0, 1e-3, 0.13, 0.5, 0.77, 0.999}) {
          auto Xi = [&](double x) {
            return taifun::modes::eval(e, i + 1, x);
          };
          auto Xj = [&](double x) {
            return taifun::modes::eval(e, j + 1, x);
          };
          auto Xpi = [&](double x) {
            return taifun::modes::eval(e, i + 1, x, 1);
          };
          auto Xpj = [&](double x) {
            return taifun::modes::eval(e, j + 1, x, 1);
          };
          const double c0 = brute(v, Xi, Xj);
          const double c1 = -brute(v, Xpi, Xj);
          const double c2 = -brute(v, Xpi, Xpj);
          const int p = i * n + j;
          const double e0 = std::abs(fc.c0[p].eval(v) - c0);
          const double e1 = std::abs(fc.c1[p].eval(v) - c1);
          const double e2 = std::abs(fc.c2[p].eval(v) - c2);
          worst = std::max({worst, e0, e1, e2});
          ASSERT_LE(e0, kClosedFormTol) << "C edge=" << taifun::modes::to_string(e) << " i=" << i << " j=" << j
                                        << " v=" << v << " expected " << c0;
          ASSERT_LE(e1, kClosedFormTol) << "C' i=" << i << " j=" << j << " v=" << v;
          ASSERT_LE(e2, kClosedFormTol) << "C'' i=" << i << " j=" << j << " v=" << v;
        }
  }
  std::printf("max |closed form - quadrature| = %.2e (tol %.0e)\n", worst, kClosedFormTol);
}

TEST(PotentialCorrelation, DerivativesAreConsistent) {
  // C' and C'' (built from correlations of derivatives) against central differences of C, C'.
  const FamilyCorrelation fc(Family::Pinned, 4);
  const double h = 1e-5;
  for (int p = 0; p < 16; ++p)
    for (double v : {0.2, 0.6, 0.9}) {
      const double d1 = (fc.c0[p].eval(v + h) - fc.c0[p].eval(v - h)) / (2 * h);
      const double d2 = (fc.c1[p].eval(v + h) - fc.c1[p].eval(v - h)) / (2 * h);
      EXPECT_NEAR(fc.c1[p].eval(v), d1, 1e-7 * (1 + std::abs(d1)));
      EXPECT_NEAR(fc.c2[p].eval(v), d2, 1e-6 * (1 + std::abs(d2)));
    }
}

TEST(PotentialCorrelation, VanishesAtFullOffset) {
  for (const Family e : kFamilies) {
    const FamilyCorrelation fc(e, 5);
    for (int p = 0; p < 25; ++p) {
      EXPECT_NEAR(fc.c0[p].eval(1.0), 0.0, 1e-12);
      EXPECT_NEAR(fc.c1[p].eval(1.0), 0.0, 1e-12);
      EXPECT_NEAR(fc.c2[p].eval(1.0), 0.0, 1e-10);
    }
  }
}

}  // namespace
