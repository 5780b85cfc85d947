#pragma once
// One-dimensional Galerkin functions of the plate (thesis eq. 3.10–3.13) and the
// Gauss–Legendre quadrature used for every modal integral.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace taifun::modes {

// Families of 1-D functions on [0, 1].
//  Pinned : X_m = sin(m pi x)                                   eq. (3.10), (3.11)
//  Clamped: X_m = cos((m-1) pi x) - cos((m+1) pi x)             eq. (3.12), (3.13)
//           (= 2 sin(pi x) sin(m pi x): X = X' = 0 at both ends; not orthogonal)
//  Unit   : X = 1, the spanwise "mode" of the exact two-dimensional panel (a/b = 0).
enum class Family { Pinned, Clamped, Unit };

std::string to_string(Family f);

// Value (deriv = 0) or derivative d^k/dx^k (k = 1..4) of function index m >= 1 at x.
double eval(Family family, int m, double x, int deriv = 0);

// Largest |X_m(x)| on [0, 1] (1 for pinned, <= 2 for clamped), used for divergence bounds.
double max_abs(Family family, int m);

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
