#include "modes/beam_functions.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "core/error.hpp"

namespace taifun::modes {

namespace {
constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;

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

Family family(Edge edge) {
  switch (edge) {
    case Edge::Pinned:
      return Family::Pinned;
    case Edge::Clamped:
      return Family::Clamped;
  }
  throw Error(ErrorKind::Internal, "modes::family", "edge condition out of range");
}

int max_wavenumber(Family family, int m) {
  switch (family) {
    case Family::Pinned:
      return m;
    case Family::Clamped:
      return m + 1;
    case Family::Unit:
      return 0;
  }
  throw Error(ErrorKind::Internal, "modes::max_wavenumber", "family out of range");
}

ExpSum ExpSum::derivative() const {
  ExpSum r;
  for (const auto& [q, c] : terms) {
    if (q != 0) r.terms.emplace_back(q, c * cd(0.0, kPi * q));
  }
  return r;
}

cd ExpSum::operator()(double xi) const {
  cd r = 0.0;
  for (const auto& [q, c] : terms) r += c * std::exp(cd(0.0, kPi * q * xi));
  return r;
}

ExpSum exp_sum(Family family, int m) {
  if (m < 1) throw Error(ErrorKind::Internal, "modes::exp_sum", "mode index must be >= 1");
  ExpSum e;
  switch (family) {
    case Family::Pinned:
      e.terms = {{m, cd(0.0, -0.5)}, {-m, cd(0.0, 0.5)}};  // sin = (e^{i} - e^{-i}) / 2i
      break;
    case Family::Clamped:
      if (m == 1)
        e.terms = {{0, 1.0}, {2, -0.5}, {-2, -0.5}};
      else
        e.terms = {{m - 1, 0.5}, {-(m - 1), 0.5}, {m + 1, -0.5}, {-(m + 1), -0.5}};
      break;
    case Family::Unit:
      e.terms = {{0, 1.0}};
      break;
  }
  return e;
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
      // 2 sin(pi x) sin(m pi x): sample finely. Remembered per m: every PlateModel asks for
      // each of its modes, and stability::flutter_point builds one per boundary point (appendix
      // D: 24 calls, 8000 cosines each, 1.7 ms of the 15 ms p-method).
      static std::mutex mutex;
      static std::unordered_map<int, double> known;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        const auto it = known.find(m);
        if (it != known.end()) return it->second;
      }
      double best = 0.0;
      for (int i = 0; i <= 4000; ++i) best = std::max(best, std::abs(eval(family, m, i / 4000.0)));
      const std::lock_guard<std::mutex> lock(mutex);
      known.emplace(m, best);
      return best;
    }
  }
  return 1.0;
}

namespace {
GaussRule compute_gauss_legendre(int n);
}  // namespace

GaussRule gauss_legendre(int n) {
  if (n < 1) throw Error(ErrorKind::Internal, "gauss_legendre", "n must be >= 1");
  // Remembered per n (the same rule every time): a plate model, the piston matrices and every
  // flutter point ask for the same few rules, whose Newton iterations were 1 % of a p-method
  // point served from the transform cache.
  static std::mutex m;
  static std::map<int, GaussRule> rules;
  std::lock_guard<std::mutex> lock(m);
  auto it = rules.find(n);
  if (it == rules.end()) it = rules.emplace(n, compute_gauss_legendre(n)).first;
  return it->second;
}

namespace {
GaussRule compute_gauss_legendre(int n) {
  GaussRule r;
  r.x.resize(n);
  r.w.resize(n);
  // P_n and P_{n-1} at z by the three-term recurrence (P_0 = 1 stands in for P_{n-1} at n = 1).
  auto legendre = [n](double z, double& p_n, double& p_nm1) {
    double p0 = 1.0, p1 = z;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    p_n = p1;
    p_nm1 = n == 1 ? 1.0 : p0;
  };
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double p = 0.0, q = 0.0;
    for (int it = 0; it < 100; ++it) {
      legendre(x, p, q);
      const double dp = n * (x * p - q) / (x * x - 1.0);
      const double dx = p / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // The weight from the derivative at the converged node, not at the last iterate.
    legendre(x, p, q);
    const double dp = n * (x * p - q) / (x * x - 1.0);
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    r.x[i] = -x;
    r.w[i] = w;
    r.x[n - 1 - i] = x;
    r.w[n - 1 - i] = w;
  }
  return r;
}
}  // namespace

Quadrature Quadrature::gauss_legendre(int order, int panels, double a, double b) {
  if (order < 1 || panels < 1)
    throw Error(ErrorKind::Internal, "Quadrature", "order and panels must be >= 1");
  const GaussRule g = modes::gauss_legendre(order);
  Quadrature q;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double lo = a + p * h;
    for (int i = 0; i < order; ++i) {
      q.x.push_back(lo + 0.5 * h * (g.x[i] + 1.0));
      q.w.push_back(0.5 * h * g.w[i]);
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
