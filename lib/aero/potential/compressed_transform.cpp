#include "aero/potential/compressed_transform.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"

namespace taifun::aero {

using cd = std::complex<double>;

void legendre_exp_moments(cd z, int D, cd* J) {
  // J_0 = int e^{-zx} dx = 2 sinh(z)/z, J_1 = int x e^{-zx} dx = -2 (z cosh z - sinh z)/z^2
  // (series below |z| = 0.1, where the difference cancels), and the recurrence of the
  // modified spherical Bessel functions, J_m = 2 (-1)^m i_m(z):
  //   J_{m+1} = J_{m-1} + (2m+1)/z J_m.
  const double az = std::abs(z);
  if (az < 1e-300) {
    J[0] = 2.0;
    for (int m = 1; m <= D; ++m) J[m] = 0.0;
    return;
  }
  cd j0, j1;
  if (az < 0.1) {
    const cd z2 = z * z;
    j0 = 2.0 * (1.0 + z2 / 6.0 * (1.0 + z2 / 20.0 * (1.0 + z2 / 42.0 * (1.0 + z2 / 72.0))));
    j1 = -2.0 * z / 3.0 * (1.0 + z2 / 10.0 * (1.0 + z2 / 28.0 * (1.0 + z2 / 54.0)));
  } else {
    const cd sh = std::sinh(z), ch = std::cosh(z);
    j0 = 2.0 * sh / z;
    j1 = -2.0 * (z * ch - sh) / (z * z);
  }
  J[0] = j0;
  if (D == 0) return;
  J[1] = j1;
  if (D <= 0.5 * az) {
    // Forward: stable while m <= |z|/2 (no solution dominates there; 1e-14 relative measured
    // against 3000-point quadrature for |z| up to 600, Re z up to +-60).
    const cd iz = 1.0 / z;
    for (int m = 1; m < D; ++m) J[m + 1] = J[m - 1] + ((2.0 * m + 1.0) * iz) * J[m];
    return;
  }
  // Miller: J_m decays like z^m / (2m+1)!! beyond m ~ |z|; backward from far enough above
  // both D and |z| that the start's error has died out, normalized by the larger of J_0, J_1
  // (they have no common zero). Rescaled against overflow (small |z| grows fast).
  const int start = D + 20 + static_cast<int>(std::ceil(az));
  const cd iz = 1.0 / z;
  cd f1 = 0.0, f0 = 1e-250;  // f_{m+1}, f_m
  for (int m = start; m >= 1; --m) {
    const cd fm1 = f1 - ((2.0 * m + 1.0) * iz) * f0;
    if (m <= D) J[m] = f0;
    f1 = f0;
    f0 = fm1;
    if (std::abs(f0.real()) + std::abs(f0.imag()) > 1e250) {
      f0 *= 1e-250;
      f1 *= 1e-250;
      for (int k = m; k <= D; ++k) J[k] *= 1e-250;
    }
  }
  J[0] = f0;
  const cd scale = std::abs(J[0]) >= std::abs(J[1]) ? j0 / J[0] : j1 / J[1];
  for (int m = 0; m <= D; ++m) J[m] *= scale;
}

namespace {

// phi_m(s_q) * w_q for the nodes of one piece: Phi(q, m), m = 0..n-1 (n = nodes), so that the
// coefficients of the values G (rows x n) are G * Phi.
Eigen::MatrixXd legendre_analysis(const Eigen::VectorXd& x, const Eigen::VectorXd& w, double half) {
  const Eigen::Index n = x.size();
  Eigen::MatrixXd Phi(n, n);
  for (Eigen::Index q = 0; q < n; ++q) {
    double pm2 = 0.0, pm1 = 0.0;  // P_{m-2}, P_{m-1}
    for (Eigen::Index m = 0; m < n; ++m) {
      const double dm = static_cast<double>(m);
      const double P = m == 0   ? 1.0
                       : m == 1 ? x(q)
                                : ((2.0 * dm - 1.0) * x(q) * pm1 - (dm - 1.0) * pm2) / dm;
      pm2 = pm1;
      pm1 = P;
      Phi(q, m) = std::sqrt((2.0 * dm + 1.0) / (2.0 * half)) * P * w(q);
    }
  }
  return Phi;
}

// T = W N and Y = US T with C columns, all row-major: the small dense products written out
// (a library matrix product would repack W and US at every call; these are 26 x 181 and
// 288 x 26 for appendix D, evaluated thousands of times).
// One row of the product: sum_j a[j] B.row(j) for j < len, B row-major with C columns (whole
// SIMD packets), four independent sums (the additions' latency, not their number, bounds one).
template <int C>
Eigen::Matrix<double, C, 1> row_times(const double* a, const double* B, Eigen::Index len) {
  using Row = Eigen::Matrix<double, C, 1>;
  Row s0 = Row::Zero(), s1 = Row::Zero(), s2 = Row::Zero(), s3 = Row::Zero();
  Eigen::Index j = 0;
  for (; j + 4 <= len; j += 4) {
    s0 += a[j] * Eigen::Map<const Row>(B + j * C);
    s1 += a[j + 1] * Eigen::Map<const Row>(B + (j + 1) * C);
    s2 += a[j + 2] * Eigen::Map<const Row>(B + (j + 2) * C);
    s3 += a[j + 3] * Eigen::Map<const Row>(B + (j + 3) * C);
  }
  for (; j < len; ++j) s0 += a[j] * Eigen::Map<const Row>(B + j * C);
  return (s0 + s1) + (s2 + s3);
}

template <int C>
void products(const CompressedTransform::RowMatrix& W, const CompressedTransform::RowMatrix& US,
              const double* N, double* T, double* Y) {
  using Row = Eigen::Matrix<double, C, 1>;
  const Eigen::Index r = W.rows(), M = W.cols(), R = US.rows();
  for (Eigen::Index k = 0; k < r; ++k)
    Eigen::Map<Row>(T + k * C) = row_times<C>(W.data() + k * M, N, M);
  for (Eigen::Index e = 0; e < R; ++e)
    Eigen::Map<Row>(Y + e * C) = row_times<C>(US.data() + e * r, T, r);
}

#if defined(__GNUC__) && defined(__x86_64__)
// products<4> with 256-bit AVX registers where the CPU has them (the build targets SSE2): a row
// of 4 columns is one register instead of two. The same multiplications and additions in the
// same order (no FMA: target "avx" alone, so nothing is contracted), so Q^ is bit-identical to
// products<4>; two output rows at a time, each with its own four sums, for more independent
// additions in flight. About 45 % of the compressed transform's time was these products.
#define TAIFUN_HAVE_AVX_PRODUCTS 1
__attribute__((target("avx"))) inline void rows2_avx(const double* a0, const double* a1,
                                                     const double* B, Eigen::Index len,
                                                     double* out0, double* out1) {
  __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  __m256d t0 = s0, t1 = s0, t2 = s0, t3 = s0;
  Eigen::Index j = 0;
  for (; j + 4 <= len; j += 4) {
    const __m256d b0 = _mm256_loadu_pd(B + j * 4), b1 = _mm256_loadu_pd(B + (j + 1) * 4);
    const __m256d b2 = _mm256_loadu_pd(B + (j + 2) * 4), b3 = _mm256_loadu_pd(B + (j + 3) * 4);
    s0 = _mm256_add_pd(s0, _mm256_mul_pd(_mm256_set1_pd(a0[j]), b0));
    s1 = _mm256_add_pd(s1, _mm256_mul_pd(_mm256_set1_pd(a0[j + 1]), b1));
    s2 = _mm256_add_pd(s2, _mm256_mul_pd(_mm256_set1_pd(a0[j + 2]), b2));
    s3 = _mm256_add_pd(s3, _mm256_mul_pd(_mm256_set1_pd(a0[j + 3]), b3));
    t0 = _mm256_add_pd(t0, _mm256_mul_pd(_mm256_set1_pd(a1[j]), b0));
    t1 = _mm256_add_pd(t1, _mm256_mul_pd(_mm256_set1_pd(a1[j + 1]), b1));
    t2 = _mm256_add_pd(t2, _mm256_mul_pd(_mm256_set1_pd(a1[j + 2]), b2));
    t3 = _mm256_add_pd(t3, _mm256_mul_pd(_mm256_set1_pd(a1[j + 3]), b3));
  }
  for (; j < len; ++j) {
    const __m256d b = _mm256_loadu_pd(B + j * 4);
    s0 = _mm256_add_pd(s0, _mm256_mul_pd(_mm256_set1_pd(a0[j]), b));
    t0 = _mm256_add_pd(t0, _mm256_mul_pd(_mm256_set1_pd(a1[j]), b));
  }
  _mm256_storeu_pd(out0, _mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)));
  _mm256_storeu_pd(out1, _mm256_add_pd(_mm256_add_pd(t0, t1), _mm256_add_pd(t2, t3)));
}

__attribute__((target("avx"))) void products4_avx(const CompressedTransform::RowMatrix& W,
                                                  const CompressedTransform::RowMatrix& US,
                                                  const double* N, double* T, double* Y) {
  const Eigen::Index r = W.rows(), M = W.cols(), R = US.rows();
  auto pass = [](const double* A, Eigen::Index rows, Eigen::Index len, const double* B,
                 double* out) {
    Eigen::Index k = 0;
    for (; k + 2 <= rows; k += 2)
      rows2_avx(A + k * len, A + (k + 1) * len, B, len, out + k * 4, out + (k + 1) * 4);
    if (k < rows) {  // the last row alone: computed twice, the same sums
      double scratch[4];
      rows2_avx(A + k * len, A + k * len, B, len, out + k * 4, scratch);
    }
  };
  pass(W.data(), r, M, N, T);
  pass(US.data(), R, r, T, Y);
}

bool have_avx() {
  static const bool yes = __builtin_cpu_supports("avx");
  return yes;
}
#endif

}  // namespace

CompressedTransform::CompressedTransform(const KernelTransform& k, const CompressionOptions& o)
    : n_(k.n_), S_(k.S_), D_(k.D_) {
  if (!(o.tolerance > 0) || o.max_rank < 0)
    throw Error(ErrorKind::Input, "CompressedTransform", "tolerance must be > 0 and max_rank >= 0");
  const int nn = n_ * n_, rows = 2 * nn;
  const std::size_t nb = k.pieces_.size() - 1;
  s_max_ = k.pieces_.back();
  // Coefficients of every piece from a rule: columns m = 0 .. nodes - 1.
  auto coefficients = [&](const KernelTransform::Rule& R, std::size_t b) {
    int first = 0;
    for (std::size_t i = 0; i < b; ++i) first += R.count[i];
    const int np = R.count[b];
    const Eigen::Index nq = R.s.size();
    const double half = 0.5 * (k.pieces_[b + 1] - k.pieces_[b]);
    const double mid = 0.5 * (k.pieces_[b + 1] + k.pieces_[b]);
    const Eigen::VectorXd x = (R.s.segment(first, np).array() - mid) / half;
    const Eigen::MatrixXd Phi = legendre_analysis(x, R.wt.segment(first, np), half);
    Eigen::MatrixXd A(rows, np);
    A.topRows(nn).noalias() = R.HI.middleCols(first, np) * Phi;
    A.bottomRows(nn).noalias() = R.HI.middleCols(nq + first, np) * Phi;
    return A;
  };
  // The base rule sets the scale ||(H, I)||_L2 (Parseval: the coefficients' norm).
  const KernelTransform::Rule* rule = &k.rule_for(0.0);
  std::vector<Eigen::MatrixXd> A(nb);
  double norm2 = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    A[b] = coefficients(*rule, b);
    norm2 += A[b].squaredNorm();
  }
  norm_ = std::sqrt(norm2);
  const double tau = o.tolerance * norm_;
  const double tau_b = tau / std::sqrt(static_cast<double>(nb));
  // A piece is resolved when its last eighth of coefficients is below tau_b. Otherwise it is
  // taken from the next rule (more nodes) while that helps: where the rule does not yet
  // resolve the kernels' oscillation, the coefficients have not started to fall and one
  // refinement cuts the last eighth by orders of magnitude (kept on while it gains 100x); at
  // an algebraic endpoint singularity (2-D panels at s_max: coefficients ~ m^-3.3, 10x per
  // doubling of the nodes) more nodes gain too little for their cost, and the
  // estimate below carries what is left (the Filon sum of the interpolant is still as accurate
  // as the Gauss sum there: for small |p| the two differ by far less than the estimate).
  auto unresolved_part = [](const Eigen::MatrixXd& a) {
    const Eigen::Index np = a.cols(), last = std::max<Eigen::Index>(2, np / 8);
    return a.rightCols(last);
  };
  std::vector<double> est(nb);
  std::vector<bool> done(nb, false);
  for (std::size_t b = 0; b < nb; ++b) est[b] = unresolved_part(A[b]).norm();
  for (;;) {
    bool all = true;
    for (std::size_t b = 0; b < nb; ++b) {
      if (est[b] <= tau_b) done[b] = true;
      all = all && done[b];
    }
    if (all || rule->w >= 1e300) break;
    rule = &k.rule_for(1.5 * rule->w);  // the next rule (2 w)
    for (std::size_t b = 0; b < nb; ++b) {
      if (done[b]) continue;
      Eigen::MatrixXd a = coefficients(*rule, b);
      const double e = unresolved_part(a).norm();
      if (e <= est[b]) {
        A[b] = std::move(a);
        if (e > 0.01 * est[b]) done[b] = true;  // not exponential: refining does not pay
        est[b] = e;
      } else {
        done[b] = true;
      }
    }
  }
  // Degrees: the smallest D_b whose discarded tail is below tau_b; the error estimate of the
  // piece is that tail plus twice the last eighth (what the rule did not resolve: beyond the
  // nodes the coefficients are below the last ones, by a factor that an algebraic decay keeps
  // near 1), H and I rows apart.
  double dh2 = 0, di2 = 0;
  int total = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const Eigen::MatrixXd& a = A[b];
    const Eigen::Index np = a.cols();
    Eigen::Index d = np;
    double tail2 = 0;
    while (d > 1) {
      const double c = a.col(d - 1).squaredNorm();
      if (tail2 + c > tau_b * tau_b) break;
      tail2 += c;
      --d;
    }
    const Eigen::MatrixXd last = unresolved_part(a);
    const double th = a.topRows(nn).rightCols(np - d).norm() + 2.0 * last.topRows(nn).norm();
    const double ti = a.bottomRows(nn).rightCols(np - d).norm() + 2.0 * last.bottomRows(nn).norm();
    dh2 += th * th;
    di2 += ti * ti;
    Piece pc;
    pc.half = 0.5 * (k.pieces_[b + 1] - k.pieces_[b]);
    pc.mid = 0.5 * (k.pieces_[b + 1] + k.pieces_[b]);
    pc.degree = static_cast<int>(d);
    pc.offset = total;
    for (int m = 0; m < pc.degree; ++m)
      pc.norm.push_back(std::sqrt((2.0 * m + 1.0) / (2.0 * pc.half)));
    total += pc.degree;
    pieces_.push_back(pc);
  }
  Eigen::MatrixXd C(rows, total);
  for (std::size_t b = 0; b < nb; ++b)
    C.middleCols(pieces_[b].offset, pieces_[b].degree) = A[b].leftCols(pieces_[b].degree);
  // Rank: the smallest r whose discarded singular values have a norm below tau.
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index r = sv.size();
  double t2 = 0;
  while (r > 1 && t2 + sv(r - 1) * sv(r - 1) <= tau * tau) {
    t2 += sv(r - 1) * sv(r - 1);
    --r;
  }
  if (o.max_rank > 0) r = std::min<Eigen::Index>(r, o.max_rank);
  US_ = svd.matrixU().leftCols(r) * sv.head(r).asDiagonal();
  W_ = svd.matrixV().leftCols(r).transpose();
  const Eigen::MatrixXd E = C - US_ * W_;  // the discarded part, exactly
  eps_h_ = std::sqrt(dh2) + E.topRows(nn).norm();
  eps_i_ = std::sqrt(di2) + E.bottomRows(nn).norm();
}

double CompressedTransform::exp_norm(cd p) const {
  const double a = 2.0 * p.real() * s_max_;
  // int_0^smax e^{-2 Re(p) s} ds = smax (1 - e^{-a}) / a, a = 2 Re(p) smax
  const double f = std::abs(a) < 1e-8 ? 1.0 - 0.5 * a : -std::expm1(-a) / a;
  return std::sqrt(s_max_ * f);
}

double CompressedTransform::error_bound(cd p) const {
  return (eps_h_ + std::abs(p) * eps_i_) * exp_norm(p);
}

double CompressedTransform::derivative_error_bound(cd p) const {
  return (s_max_ * (eps_h_ + std::abs(p) * eps_i_) + eps_i_) * exp_norm(p);
}

void CompressedTransform::evaluate(cd p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ) const {
  const Eigen::Index M = W_.cols();
  const int cols = dQ ? 4 : 2;
  // nu_m = int phi_m e^{-ps} ds = c_m h e^{-p mid} J_m(p h), and for dQ^/dp
  // nu'_m = int phi_m (-s) e^{-ps} ds = -mid nu_m - c_m h^2 e^{-p mid} int x P_m e^{-zx} dx.
  thread_local std::vector<double> N, T, Y;  // row-major, `cols` columns
  thread_local std::vector<cd> J;
  N.resize(static_cast<std::size_t>(M) * cols);
  for (const Piece& pc : pieces_) {
    const int D = pc.degree;
    J.resize(static_cast<std::size_t>(D) + 1);
    legendre_exp_moments(p * pc.half, D, J.data());
    const cd e = pc.half * std::exp(-p * pc.mid);
    for (int m = 0; m < D; ++m) {
      const double dm = m, c = pc.norm[static_cast<std::size_t>(m)];
      const cd nu = c * e * J[m];
      double* row = N.data() + static_cast<std::size_t>(pc.offset + m) * cols;
      row[0] = nu.real();
      row[1] = nu.imag();
      if (dQ) {
        const cd xj =
            ((dm + 1.0) * J[m + 1] + (m > 0 ? dm * J[m - 1] : cd(0.0))) / (2.0 * dm + 1.0);
        const cd d = -pc.mid * nu - c * pc.half * e * xj;
        row[2] = d.real();
        row[3] = d.imag();
      }
    }
  }
  T.resize(static_cast<std::size_t>(W_.rows()) * cols);
  Y.resize(static_cast<std::size_t>(US_.rows()) * cols);
  if (dQ) {
#ifdef TAIFUN_HAVE_AVX_PRODUCTS
    if (have_avx())
      products4_avx(W_, US_, N.data(), T.data(), Y.data());
    else
#endif
      products<4>(W_, US_, N.data(), T.data(), Y.data());
  } else {
    products<2>(W_, US_, N.data(), T.data(), Y.data());
  }
  const int nn = n_ * n_;
  Q.resize(n_, n_);
  if (dQ) dQ->resize(n_, n_);
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) {
      const int e = a * n_ + b;
      const double* yh = Y.data() + static_cast<std::size_t>(e) * cols;
      const double* yi = Y.data() + static_cast<std::size_t>(nn + e) * cols;
      const cd h(yh[0], yh[1]), i(yi[0], yi[1]);
      Q(a, b) = S_(a, b) + p * D_(a, b) + h + p * i;
      if (dQ) {
        const cd dh(yh[2], yh[3]), di(yi[2], yi[3]);
        (*dQ)(a, b) = D_(a, b) + dh + i + p * di;
      }
    }
}

Eigen::MatrixXcd CompressedTransform::operator()(cd p) const {
  Eigen::MatrixXcd Q;
  evaluate(p, Q, nullptr);
  return Q;
}

}  // namespace taifun::aero
