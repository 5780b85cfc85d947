#pragma once
// One-dimensional Galerkin functions of the plate (thesis eq. 3.10–3.13) and the
// Gauss–Legendre quadrature used for every modal integral.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "modes/edge.hpp"

namespace taifun::modes {

// Families of 1-D functions on [0, 1].
//  Pinned : X_m = sin(m pi x)                                   eq. (3.10), (3.11)
//  Clamped: X_m = cos((m-1) pi x) - cos((m+1) pi x)             eq. (3.12), (3.13)
//           (= 2 sin(pi x) sin(m pi x): X = X' = 0 at both ends; not orthogonal)
//  Unit   : X = 1, the spanwise "mode" of the exact two-dimensional panel (a/b = 0).
enum class Family { Pinned, Clamped, Unit };

std::string to_string(Family f);

// The streamwise (and, for a/b > 0, spanwise) family of an edge condition.
Family family(Edge edge);

// Value (deriv = 0) or derivative d^k/dx^k (k = 1..4) of function index m >= 1 at x.
double eval(Family family, int m, double x, int deriv = 0);

// Largest |X_m(x)| on [0, 1] (1 for pinned, <= 2 for clamped), used for divergence bounds.
double max_abs(Family family, int m);

// Largest wave number |q| of function m in its exponential-sum form (below): m for pinned,
// m + 1 for clamped, 0 for unit.
int max_wavenumber(Family family, int m);

// A function of the family as a finite sum of complex exponentials on [0, 1],
//   X(xi) = sum_t coef_t exp(i pi q_t xi)   (integer q_t),
// the form in which the potential-flow kernels correlate modes in closed form
// (aero/potential/detail/correlation.hpp): pinned sin(m pi xi) = (e^{i m pi xi} - e^{-i m pi xi})/2i,
// clamped cos((m-1) pi xi) - cos((m+1) pi xi), unit 1.
struct ExpSum {
  std::vector<std::pair<int, std::complex<double>>> terms;
  ExpSum derivative() const;
  std::complex<double> operator()(double xi) const;
};
ExpSum exp_sum(Family family, int m);

// Gauss–Legendre rule with n points on [-1, 1] (Newton on P_n, nodes ascending and exactly
// symmetric, weights from P_n' at the converged node): the one implementation of the rule.
struct GaussRule {
  std::vector<double> x, w;
};
GaussRule gauss_legendre(int n);

// Composite Gauss–Legendre rule on [a, b]: `panels` equal panels with `order` points each.
struct Quadrature {
  std::vector<double> x;
  std::vector<double> w;
  static Quadrature gauss_legendre(int order, int panels = 1, double a = 0.0, double b = 1.0);
};

// A family sampled on a quadrature rule: values[d](i, m-1) = d-th derivative of X_m at x_i.
struct SampledFamily {
  Family family;
  int count = 0;
  std::vector<Eigen::MatrixXd> values;  // derivative order 0..2
};
SampledFamily sample(Family family, int count, const Quadrature& q, int max_deriv = 2);

// Quadrature rule sized for products of up to `terms` functions with wave numbers up to
// `max_index`: accurate to round-off for the trigonometric integrands used here.
Quadrature rule_for(int max_index, int terms);

}  // namespace taifun::modes
