#include "stability/contour.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/linalg.hpp"

namespace taifun::stability {

using cd = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;

// log h(p) (the argument only mod 2 pi) and d(log h)/dp at one point of the path.
struct Sample {
  cd p;
  cd log_h;  // log det T - sum e_j log(p - z_j)
  cd dlog_h;
  bool finite = false;
};

class Evaluator {
 public:
  Evaluator(const MatrixFunction& T, const std::vector<Deflation>& d) : T_(T), d_(d) {}
  Sample operator()(cd p) {
    ++evaluations;
    T_(p, A_, &dA_);
    Sample s;
    s.p = p;
    lu_.compute(A_);
    const Eigen::MatrixXcd& f = lu_.matrixLU();
    cd logdet = lu_.permutationP().determinant() < 0 ? cd(0.0, kPi) : cd(0.0);
    bool finite = A_.allFinite() && dA_.allFinite();
    for (Eigen::Index i = 0; i < f.rows(); ++i) {
      if (f(i, i) == cd(0.0)) finite = false;
      logdet += std::log(f(i, i));
    }
    // tr(T^-1 T'): d(log det T)/dp (Jacobi's formula).
    cd trace = 0.0;
    if (finite) {
      const Eigen::MatrixXcd X = lu_.solve(dA_);
      trace = X.trace();
    }
    for (const Deflation& q : d_) {
      logdet -= static_cast<double>(q.power) * std::log(p - q.z);
      trace -= static_cast<double>(q.power) / (p - q.z);
    }
    s.log_h = logdet;
    s.dlog_h = trace;
    s.finite = finite && std::isfinite(logdet.real()) && std::isfinite(logdet.imag()) &&
               std::isfinite(trace.real()) && std::isfinite(trace.imag());
    return s;
  }
  long evaluations = 0;

 private:
  const MatrixFunction& T_;
  const std::vector<Deflation>& d_;
  Eigen::MatrixXcd A_, dA_;
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu_;
};

// The principal value of an angle, in (-pi, pi].
double principal(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

std::string to_text(cd p) { return fmt::format("{:.6g}{:+.6g}i", p.real(), p.imag()); }

ArgumentChange argument_change(const MatrixFunction& T, const std::vector<cd>& vertices,
                               const std::vector<Deflation>& deflation, const ArgumentOptions& o,
                               int pieces) {
  ArgumentChange res;
  Evaluator eval(T, deflation);
  double length = 0;
  for (std::size_t i = 1; i < vertices.size(); ++i) length += std::abs(vertices[i] - vertices[i - 1]);
  const double hmin = o.min_segment * std::max(length, 1e-300);
  res.min_abs_log = 1e300;
  std::vector<Sample> stack;
  auto fail = [&](const std::string& why) {
    res.ok = false;
    res.why = why;
    res.evaluations = eval.evaluations;
    return res;
  };
  Sample left = eval(vertices.front());
  if (!left.finite) return fail(fmt::format("det T is 0 or not finite at p = {}", to_text(vertices.front())));
  for (std::size_t v = 1; v < vertices.size(); ++v) {
    const cd a = vertices[v - 1], b = vertices[v];
    // The edge's points, pushed from its end so that the nearest is on top.
    for (int k = pieces; k >= 1; --k) {
      const cd q = a + (b - a) * (static_cast<double>(k) / pieces);
      Sample s = eval(q);
      if (!s.finite) return fail(fmt::format("det T is 0 or not finite at p = {}", to_text(q)));
      stack.push_back(s);
    }
    while (!stack.empty()) {
      if (eval.evaluations > o.max_evaluations)
        return fail(fmt::format("more than {} evaluations", o.max_evaluations));
      const Sample right = stack.back();
      const cd step = right.p - left.p;
      const cd d = right.log_h - left.log_h;
      const double darg = principal(d.imag());
      const cd est = 0.5 * step * (left.dlog_h + right.dlog_h);
      const bool good = std::abs(darg) <= o.max_arg_step &&
                        std::abs(darg - est.imag()) <= o.max_mismatch &&
                        std::abs(d.real() - est.real()) <= o.max_mismatch;
      if (good) {
        res.change += darg;
        res.min_abs_log = std::min(res.min_abs_log, right.log_h.real());
        left = right;
        stack.pop_back();
        continue;
      }
      if (std::abs(step) < hmin)
        return fail(fmt::format("the argument of det T is not resolved between p = {} and {}: a "
                                "root on the path",
                                to_text(left.p), to_text(right.p)));
      const cd mid = left.p + 0.5 * step;
      Sample s = eval(mid);
      if (!s.finite) return fail(fmt::format("det T is 0 or not finite at p = {}", to_text(mid)));
      stack.push_back(s);
    }
  }
  res.ok = true;
  res.evaluations = eval.evaluations;
  return res;
}

BoxCount box_winding(const MatrixFunction& T, double x0, double x1, double y0, double y1,
                     const std::vector<Deflation>& deflation, const ArgumentOptions& o) {
  BoxCount c;
  const std::vector<cd> path{cd(x0, y0), cd(x1, y0), cd(x1, y1), cd(x0, y1), cd(x0, y0)};
  const ArgumentChange a = argument_change(T, path, deflation, o, 2);
  c.evaluations = a.evaluations;
  if (!a.ok) {
    c.why = a.why;
    return c;
  }
  const double turns = a.change / (2.0 * kPi);
  c.winding = static_cast<int>(std::lround(turns));
  c.ok = std::abs(turns - c.winding) <= 0.05;
  if (!c.ok) c.why = fmt::format("the winding number {} is not an integer", turns);
  return c;
}

ContourRoots beyn_circle(const MatrixFunction& T, cd center, double radius, int probes, int nodes) {
  ContourRoots out;
  Eigen::MatrixXcd A;
  T(center, A, nullptr);
  const Eigen::Index n = A.rows();
  const int L = std::clamp<int>(probes, 1, static_cast<int>(n));
  // Fixed probing vectors (a linear congruential sequence): the result is reproducible.
  Eigen::MatrixXcd V(n, L);
  std::uint64_t s = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5;
  };
  for (Eigen::Index j = 0; j < L; ++j)
    for (Eigen::Index i = 0; i < n; ++i) V(i, j) = cd(next(), next());
  // Moments in the scaled variable w = (z - center) / radius (the unit circle): eigenvalues of
  // the small pencil are then O(1), whatever the circle's size.
  Eigen::MatrixXcd A0 = Eigen::MatrixXcd::Zero(n, L), A1 = Eigen::MatrixXcd::Zero(n, L);
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu;
  double scale = 0;
  for (int k = 0; k < nodes; ++k) {
    const double th = 2.0 * kPi * (k + 0.5) / nodes;
    const cd w(std::cos(th), std::sin(th));
    const cd z = center + radius * w;
    T(z, A, nullptr);
    ++out.evaluations;
    lu.compute(A);
    const Eigen::MatrixXcd X = lu.solve(V);
    // (1/2 pi i) closed-integral f(z) dz = (radius/N) sum w_k f(z_k) (dz = i radius w dth).
    const cd weight = radius * w / static_cast<double>(nodes);
    A0 += weight * X;
    A1 += (weight * w) * X;
    scale = std::max(scale, radius * X.norm() / nodes);
  }
  const linalg::ComplexThinSvd svd = linalg::complex_thin_svd(A0);
  const Eigen::VectorXd& sv = svd.singular_values;
  // Rank: singular values above 1e-9 of the largest, and above the quadrature's noise.
  const double tol = std::max(1e-9 * (sv.size() ? sv(0) : 0.0), 1e-13 * scale);
  int r = 0;
  while (r < sv.size() && sv(r) > tol) ++r;
  out.rank = r;
  out.saturated = r >= L;
  if (r == 0) return out;
  const Eigen::MatrixXcd U = svd.U.leftCols(r), W = svd.V.leftCols(r);
  const Eigen::MatrixXcd B =
      U.adjoint() * A1 * W * sv.head(r).cwiseInverse().asDiagonal();
  const linalg::ComplexEigen es = linalg::complex_eigen(B, true);
  for (Eigen::Index j = 0; j < es.values.size(); ++j) {
    const cd p = center + radius * es.values(j);
    if (std::abs(es.values(j)) > 1.0 + 1e-6) continue;  // outside: an artefact of the rule
    out.p.push_back(p);
    out.x.push_back(U * es.vectors.col(j));
  }
  return out;
}

}  // namespace taifun::stability
