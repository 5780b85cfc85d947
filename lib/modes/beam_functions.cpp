#include "modes/beam_functions.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"

namespace taifun::modes {

namespace {
constexpr double kPi = std::numbers::pi;

// d^k/dx^k of sin(c x) and cos(c x).
double dsin(double c, double x, int k) {
  const double ck = std::pow(c, k);
  switch (k % 4) {
    case 0:
      return ck * std::sin(c * x);
    case 1:
      return ck * std::cos(c * x);
    case 2:
      return -ck * std::sin(c * x);
    default:
      return -ck * std::cos(c * x);
  }
}
double dcos(double c, double x, int k) {
  if (k == 0) return std::cos(c * x);
  const double ck = std::pow(c, k);
  switch (k % 4) {
    case 0:
      return ck * std::cos(c * x);
    case 1:
      return -ck * std::sin(c * x);
    case 2:
      return -ck * std::cos(c * x);
    default:
      return ck * std::sin(c * x);
  }
}
}  // namespace

std::string to_string(Family f) {
  switch (f) {
    case Family::Pinned:
      return "pinned";
    case Family::Clamped:
      return "clamped";
    case Family::Unit:
      return "unit";
  }
  return "?";
}

double eval(Family family, int m, double x, int deriv) {
  if (m < 1) throw Error(ErrorKind::Internal, "modes::eval", "mode index must be >= 1");
  switch (family) {
    case Family::Pinned:
      return dsin(m * kPi, x, deriv);
    case Family::Clamped:
      return dcos((m - 1) * kPi, x, deriv) - dcos((m + 1) * kPi, x, deriv);
    case Family::Unit:
      return deriv == 0 ? 1.0 : 0.0;
  }
  return 0.0;
}

double max_abs(Family family, int m) {
  switch (family) {
    case Family::Pinned:
    case Family::Unit:
      return 1.0;
    case Family::Clamped: {
      // 2 sin(pi x) sin(m pi x): sample finely (cheap, called once per mode).
      double best = 0.0;
      for (int i = 0; i <= 4000; ++i) best = std::max(best, std::abs(eval(family, m, i / 4000.0)));
      return best;
    }
  }
  return 1.0;
}

Quadrature Quadrature::gauss_legendre(int order, int panels, double a, double b) {
  if (order < 1 || panels < 1)
    throw Error(ErrorKind::Internal, "Quadrature", "order and panels must be >= 1");
  // Nodes on [-1, 1] by Newton iteration on P_n (Golub–Welsch is not needed at these sizes).
  std::vector<double> t(order), wt(order);
  for (int i = 0; i < order; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (order + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= order; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = order * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    t[i] = z;
    wt[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  Quadrature q;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double lo = a + p * h;
    for (int i = 0; i < order; ++i) {
      q.x.push_back(lo + 0.5 * h * (t[i] + 1.0));
      q.w.push_back(0.5 * h * wt[i]);
    }
  }
  return q;
}

Quadrature rule_for(int max_index, int terms) {
  // Highest wave number of a product: terms * (max_index + 1) * pi. One panel per half wave
  // with 12 points integrates such trigonometric products to round-off.
  const int panels = std::max(4, terms * (max_index + 1));
  return Quadrature::gauss_legendre(12, panels);
}

SampledFamily sample(Family family, int count, const Quadrature& q, int max_deriv) {
  SampledFamily s;
  s.family = family;
  s.count = count;
  for (int d = 0; d <= max_deriv; ++d) {
    Eigen::MatrixXd v(q.x.size(), count);
    for (int m = 1; m <= count; ++m)
      for (std::size_t i = 0; i < q.x.size(); ++i) v(i, m - 1) = eval(family, m, q.x[i], d);
    s.values.push_back(std::move(v));
  }
  return s;
}

}  // namespace taifun::modes
