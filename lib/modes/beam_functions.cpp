#include "modes/beam_functions.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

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

using Kind = Family::Kind;

Family Family::elastic(double k) {
  if (!(k >= 0.0) || !std::isfinite(k))
    throw Error(ErrorKind::Internal, "modes::Family::elastic",
                fmt::format("the rotational stiffness must be finite and >= 0 (got {})", k));
  if (k == 0.0) return Family::Pinned;
  return Family{Kind::Elastic, k};
}

std::string to_string(Family f) {
  switch (f.kind) {
    case Kind::Pinned:
      return "pinned";
    case Kind::Clamped:
      return "clamped";
    case Kind::Unit:
      return "unit";
    case Kind::Elastic:
      return fmt::format("elastic(k={})", f.stiffness);
  }
  return "?";
}

Family family(Edge edge, double stiffness) {
  switch (edge) {
    case Edge::Pinned:
      return Family::Pinned;
    case Edge::Clamped:
      return Family::Clamped;
    case Edge::Elastic:
      return Family::elastic(stiffness);
  }
  throw Error(ErrorKind::Internal, "modes::family", "edge condition out of range");
}

int quadrature_index(Family family, int count) {
  return family.kind == Kind::Elastic ? kElasticSines : count;
}

int max_wavenumber(Family family, int m) {
  switch (family.kind) {
    case Kind::Pinned:
      return m;
    case Kind::Clamped:
      return m + 1;
    case Kind::Unit:
      return 0;
    case Kind::Elastic:
      return kElasticSines;
  }
  throw Error(ErrorKind::Internal, "modes::max_wavenumber", "family out of range");
}

namespace {
// The elastic family of one stiffness k: X_m = sum_q s_{m,q} sin(q pi x) + sum_p c_{m,p} cos(p pi x)
// (q = 1..kElasticSines, p = 0..3), the Ritz eigenvectors of beam_functions.hpp's functional.
struct ElasticFamily {
  Eigen::MatrixXd sine;    // kElasticSines x kMaxElasticModes
  Eigen::MatrixXd cosine;  // 4 x kMaxElasticModes
  std::vector<double> max_abs;
  Eigen::VectorXd omega;   // beta_m^2 = sqrt(Rayleigh quotient)
};

ElasticFamily compute_elastic(double k) {
  const int S = kElasticSines, R = S + 2;
  // Ritz functions: sin(q pi x), q = 1..S; then C_1 = 1 - cos 2 pi x, C_2 = cos pi x - cos 3 pi x.
  // Their cosine coefficients (p = 0..3) for the clamped two:
  const double ccos[2][4] = {{1.0, 0.0, -1.0, 0.0}, {0.0, 1.0, 0.0, -1.0}};
  auto value = [&](int r, double x, int d) {
    if (r < S) return dsin((r + 1) * kPi, x, d);
    double v = 0.0;
    for (int p = 0; p < 4; ++p)
      if (ccos[r - S][p] != 0.0) v += ccos[r - S][p] * dcos(p * kPi, x, d);
    return v;
  };
  const Quadrature q = rule_for(S, 2);
  Eigen::MatrixXd V0(q.x.size(), R), V2(q.x.size(), R);
  for (std::size_t i = 0; i < q.x.size(); ++i)
    for (int r = 0; r < R; ++r) {
      V0(i, r) = value(r, q.x[i], 0);
      V2(i, r) = value(r, q.x[i], 2);
    }
  const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), q.w.size());
  const Eigen::MatrixXd M = V0.transpose() * w.asDiagonal() * V0;
  Eigen::MatrixXd K = V2.transpose() * w.asDiagonal() * V2;
  // The springs: k [X'(0)^2 + X'(1)^2]; slopes of the Ritz functions at the ends (the clamped
  // two have none).
  Eigen::VectorXd s0 = Eigen::VectorXd::Zero(R), s1 = Eigen::VectorXd::Zero(R);
  for (int r = 0; r < S; ++r) {
    s0(r) = (r + 1) * kPi;
    s1(r) = (r + 1) * kPi * ((r + 1) % 2 == 0 ? 1.0 : -1.0);
  }
  K += k * (s0 * s0.transpose() + s1 * s1.transpose());
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success)
    throw Error(ErrorKind::Internal, "modes::elastic",
                fmt::format("the Ritz eigenproblem of k = {} did not converge", k));
  ElasticFamily f;
  f.sine.resize(S, kMaxElasticModes);
  f.cosine = Eigen::MatrixXd::Zero(4, kMaxElasticModes);
  f.omega.resize(kMaxElasticModes);
  for (int m = 0; m < kMaxElasticModes; ++m) {
    Eigen::VectorXd u = es.eigenvectors().col(m);
    // int X^2 = 1/2 (as sin m pi x), and int X sin(m pi x) > 0 (row m of M u).
    u /= std::sqrt(2.0 * u.dot(M * u));
    if ((M * u)(m) < 0.0) u = -u;
    f.sine.col(m) = u.head(S);
    for (int c = 0; c < 2; ++c)
      for (int p = 0; p < 4; ++p) f.cosine(p, m) += ccos[c][p] * u(S + c);
    f.omega(m) = std::sqrt(es.eigenvalues()(m));
  }
  return f;
}

// Remembered per stiffness (a run asks for one or two).
const ElasticFamily& elastic_family(double k) {
  static std::mutex mutex;
  static std::map<double, std::unique_ptr<ElasticFamily>> known;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = known.find(k);
  if (it == known.end())
    it = known.emplace(k, std::make_unique<ElasticFamily>(compute_elastic(k))).first;
  return *it->second;
}

void check_elastic_index(int m) {
  if (m > kMaxElasticModes)
    throw Error(ErrorKind::Input, "modes",
                fmt::format("the elastic-edge family has {} functions per direction (asked for {})",
                            kMaxElasticModes, m));
}

double eval_elastic(double k, int m, double x, int d) {
  check_elastic_index(m);
  const ElasticFamily& f = elastic_family(k);
  double v = 0.0;
  for (int q = 0; q < kElasticSines; ++q) v += f.sine(q, m - 1) * dsin((q + 1) * kPi, x, d);
  for (int p = 0; p < 4; ++p) v += f.cosine(p, m - 1) * dcos(p * kPi, x, d);
  return v;
}
}  // namespace

double elastic_frequency(double k, int m) {
  check_elastic_index(m);
  return elastic_family(k).omega(m - 1);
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
  switch (family.kind) {
    case Kind::Elastic: {
      check_elastic_index(m);
      const ElasticFamily& f = elastic_family(family.stiffness);
      // cos(p pi x) = (e^{i p} + e^{-i p}) / 2, sin(q pi x) = (e^{i q} - e^{-i q}) / 2i
      std::map<int, cd> c;
      c[0] += f.cosine(0, m - 1);
      for (int p = 1; p < 4; ++p) {
        c[p] += 0.5 * f.cosine(p, m - 1);
        c[-p] += 0.5 * f.cosine(p, m - 1);
      }
      for (int q = 1; q <= kElasticSines; ++q) {
        c[q] += cd(0.0, -0.5) * f.sine(q - 1, m - 1);
        c[-q] += cd(0.0, 0.5) * f.sine(q - 1, m - 1);
      }
      for (const auto& [q, v] : c)
        if (v != 0.0) e.terms.emplace_back(q, v);
      break;
    }
    case Kind::Pinned:
      e.terms = {{m, cd(0.0, -0.5)}, {-m, cd(0.0, 0.5)}};  // sin = (e^{i} - e^{-i}) / 2i
      break;
    case Kind::Clamped:
      if (m == 1)
        e.terms = {{0, 1.0}, {2, -0.5}, {-2, -0.5}};
      else
        e.terms = {{m - 1, 0.5}, {-(m - 1), 0.5}, {m + 1, -0.5}, {-(m + 1), -0.5}};
      break;
    case Kind::Unit:
      e.terms = {{0, 1.0}};
      break;
  }
  return e;
}

double eval(Family family, int m, double x, int deriv) {
  if (m < 1) throw Error(ErrorKind::Internal, "modes::eval", "mode index must be >= 1");
  switch (family.kind) {
    case Kind::Pinned:
      return dsin(m * kPi, x, deriv);
    case Kind::Clamped:
      return dcos((m - 1) * kPi, x, deriv) - dcos((m + 1) * kPi, x, deriv);
    case Kind::Unit:
      return deriv == 0 ? 1.0 : 0.0;
    case Kind::Elastic:
      return eval_elastic(family.stiffness, m, x, deriv);
  }
  return 0.0;
}

double max_abs(Family family, int m) {
  switch (family.kind) {
    case Kind::Pinned:
    case Kind::Unit:
      return 1.0;
    case Kind::Elastic: {
      // Sampled as the clamped family's; remembered with the family (per stiffness).
      static std::mutex mutex;
      static std::map<std::pair<double, int>, double> known;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        const auto it = known.find({family.stiffness, m});
        if (it != known.end()) return it->second;
      }
      double best = 0.0;
      for (int i = 0; i <= 4000; ++i) best = std::max(best, std::abs(eval(family, m, i / 4000.0)));
      const std::lock_guard<std::mutex> lock(mutex);
      known.emplace(std::make_pair(family.stiffness, m), best);
      return best;
    }
    case Kind::Clamped: {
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
