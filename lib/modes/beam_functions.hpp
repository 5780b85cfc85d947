#pragma once
// One-dimensional Galerkin functions of the plate (thesis eq. 3.10–3.13) and the
// Gauss–Legendre quadrature used for every modal integral.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "modes/basis.hpp"
#include "modes/edge.hpp"

namespace taifun::modes {

// Families of 1-D functions on [0, 1].
//  Pinned : X_m = sin(m pi x)                                   eq. (3.10), (3.11)
//  Clamped: X_m = cos((m-1) pi x) - cos((m+1) pi x)             eq. (3.12), (3.13)
//           (= 2 sin(pi x) sin(m pi x): X = X' = 0 at both ends; not orthogonal)
//  Unit   : X = 1, the spanwise "mode" of the exact two-dimensional panel (a/b = 0).
//  Elastic: X_m = the m-th eigenfunction of the beam with rotational edge springs k (both ends),
//           docs/structure.md "Elastically restrained edges":
//             stationary  int X''^2 + k [X'(0)^2 + X'(1)^2]  at  int X^2 fixed,
//           X(0) = X(1) = 0, X'' = k X' at 0 and X'' = -k X' at 1; omega_m^2 = the Rayleigh
//           quotient (omega = beta^2: (m pi)^2 at k = 0, the clamped beam's 22.373, 61.673, ...
//           as k -> infinity). Computed by Ritz in {sin q pi x, q = 1..kElasticSines} U
//           {cos 0 - cos 2 pi x, cos pi x - cos 3 pi x} (the two clamped functions carry the
//           end curvature X'' = +-k X' that no sine has), normalized to int X^2 = 1/2 with
//           int X sin(m pi x) > 0. k = 0 is the pinned family itself (sin m pi x, exactly).
struct Family {
  enum class Kind { Pinned, Clamped, Unit, Elastic };
  Kind kind = Kind::Pinned;
  double stiffness = 0.0;  // k of the Elastic family; 0 for the others

  static const Family Pinned, Clamped, Unit;
  // The restrained family of stiffness k (finite, >= 0; k = 0 returns Pinned).
  static Family elastic(double k);
  friend bool operator==(const Family&, const Family&) = default;
  friend auto operator<=>(const Family&, const Family&) = default;
};
inline const Family Family::Pinned{Family::Kind::Pinned, 0.0};
inline const Family Family::Clamped{Family::Kind::Clamped, 0.0};
inline const Family Family::Unit{Family::Kind::Unit, 0.0};

// Sines of the elastic family's Ritz space (its wave numbers reach kElasticSines), and the most
// functions per direction it offers (the Ritz space is 2.5 times larger: modes up to 12 converge
// to < 1e-6 in frequency for every k; tests/modes_elastic_test.cpp).
inline constexpr int kElasticSines = 32;
inline constexpr int kMaxElasticModes = 12;

// "pinned", "clamped", "unit", "elastic(k=<k>)".
std::string to_string(Family f);

// The streamwise (and, for a/b > 0, spanwise) family of an edge condition; `stiffness` is the
// rotational stiffness k of Edge::Elastic (ignored for the others).
Family family(Edge edge, double stiffness = 0.0);

// The streamwise and spanwise families of a basis (family_y: Unit for the 2-D panel, a/b = 0);
// defined in basis.cpp.
Family family_x(const Basis& basis);
Family family_y(const Basis& basis);

// The index to size a quadrature rule by (rule_for): the function count for the trigonometric
// families (whose wave numbers follow the index), kElasticSines for the elastic one.
int quadrature_index(Family family, int count);

// Value (deriv = 0) or derivative d^k/dx^k (k = 1..4) of function index m >= 1 at x.
double eval(Family family, int m, double x, int deriv = 0);

// beta_m^2 of the elastic family of stiffness k: the m-th Ritz frequency of the restrained beam,
// omega_m = beta_m^2 sqrt(EI / (rho A L^4)) in SI (the plate's non-dimensional frequency of a
// 2-D panel), m = 1..kMaxElasticModes.
double elastic_frequency(double k, int m);

// Largest |X_m(x)| on [0, 1] (1 for pinned, <= 2 for clamped), used for divergence bounds.
double max_abs(Family family, int m);

// Largest wave number |q| of function m in its exponential-sum form (below): m for pinned,
// m + 1 for clamped, 0 for unit, kElasticSines for elastic.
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
