#include "aero/potential/detail/correlation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace taifun::aero::potential_detail {

namespace {
constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;
}  // namespace

int TrigPoly::kmax() const {
  int r = 0;
  for (int q : k) r = std::max(r, q);
  return r;
}

double TrigPoly::eval(double v) const {
  const int K = kmax();
  std::vector<double> cs(K + 1), sn(K + 1);
  trig_table(v, K, cs.data(), sn.data());
  return eval(v, cs.data(), sn.data());
}

TrigPoly correlate(const ExpSum& f, const ExpSum& g) {
  int K = 0;
  for (const auto& t : f.terms) K = std::max(K, std::abs(t.first));
  for (const auto& t : g.terms) K = std::max(K, std::abs(t.first));
  // complex coefficients A_k, B_k of sum_k (A_k + B_k v) exp(i pi k v), k in [-K, K]
  std::vector<cd> A(2 * K + 1, 0.0), B(2 * K + 1, 0.0);
  auto at = [K](int k) { return static_cast<std::size_t>(k + K); };
  for (const auto& [p, a] : f.terms) {
    for (const auto& [q, b] : g.terms) {
      const int n = p + q;
      const cd ab = a * b;
      if (n == 0) {
        // exp(i pi q v) (1 - v)
        A[at(q)] += ab;
        B[at(q)] -= ab;
      } else {
        // [(-1)^n exp(-i pi p v) - exp(i pi q v)] / (i pi n)
        const cd fac = ab / cd(0.0, kPi * n);
        const double sgn = (n % 2 == 0) ? 1.0 : -1.0;
        A[at(-p)] += sgn * fac;
        A[at(q)] -= fac;
      }
    }
  }
  TrigPoly r;
  double scale = 0.0;
  for (int k = -K; k <= K; ++k) scale = std::max({scale, std::abs(A[at(k)]), std::abs(B[at(k)])});
  const double tiny = 1e-15 * std::max(scale, 1e-300);
  for (int k = 0; k <= K; ++k) {
    double a, b, c, d;
    if (k == 0) {
      a = A[at(0)].real();
      b = B[at(0)].real();
      c = d = 0.0;
    } else {
      const cd Ap = A[at(k)], Am = A[at(-k)], Bp = B[at(k)], Bm = B[at(-k)];
      a = (Ap + Am).real();
      b = (Bp + Bm).real();
      c = -(Ap - Am).imag();
      d = -(Bp - Bm).imag();
    }
    if (std::abs(a) > tiny || std::abs(b) > tiny || std::abs(c) > tiny || std::abs(d) > tiny) {
      r.k.push_back(k);
      r.a.push_back(a);
      r.b.push_back(b);
      r.c.push_back(c);
      r.d.push_back(d);
    }
  }
  return r;
}

FamilyCorrelation::FamilyCorrelation(modes::Family e, int nmodes) : family(e), n(nmodes) {
  if (n < 1) throw Error(ErrorKind::Input, "FamilyCorrelation", "need at least one mode");
  std::vector<ExpSum> X, Xp;
  for (int m = 1; m <= n; ++m) {
    X.push_back(modes::exp_sum(e, m));
    Xp.push_back(X.back().derivative());
    // C' and C'' above hold only for modes that vanish at both edges (the zero-extended mode
    // is continuous); an edge condition with edge deflection needs the jump terms.
    if (std::abs(X.back()(0.0)) > 1e-12 || std::abs(X.back()(1.0)) > 1e-12)
      throw Error(ErrorKind::Input, "potential flow",
                  fmt::format("the '{}' modes do not vanish at the leading and trailing edges; the "
                              "correlation kernels assume they do",
                              modes::to_string(e)));
  }
  c0.resize(n * n);
  c1.resize(n * n);
  c2.resize(n * n);
  auto negate = [](TrigPoly t) {
    for (auto* v : {&t.a, &t.b, &t.c, &t.d})
      for (double& x : *v) x = -x;
    return t;
  };
  kmax = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      c0[i * n + j] = correlate(X[i], X[j]);
      c1[i * n + j] = negate(correlate(Xp[i], X[j]));
      c2[i * n + j] = negate(correlate(Xp[i], Xp[j]));
      kmax = std::max({kmax, c0[i * n + j].kmax(), c1[i * n + j].kmax(), c2[i * n + j].kmax()});
    }
  }
}

void trig_table(double v, int kmax, double* cs, double* sn) {
  // direct evaluation every 8 steps, angle-addition recurrence in between (error ~ 1e-15)
  const double c1 = std::cos(kPi * v), s1 = std::sin(kPi * v);
  cs[0] = 1.0;
  sn[0] = 0.0;
  for (int k = 1; k <= kmax; ++k) {
    if (k % 8 == 0) {
      cs[k] = std::cos(k * kPi * v);
      sn[k] = std::sin(k * kPi * v);
    } else {
      cs[k] = cs[k - 1] * c1 - sn[k - 1] * s1;
      sn[k] = sn[k - 1] * c1 + cs[k - 1] * s1;
    }
  }
}

}  // namespace taifun::aero::potential_detail
