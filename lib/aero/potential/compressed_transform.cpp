#include "aero/potential/compressed_transform.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include <fmt/format.h>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"

namespace taifun::aero {

using cd = std::complex<double>;

namespace {

// legendre_exp_moments in three steps, so that CompressedTransform::evaluate can run the
// backward recurrences of all its pieces interleaved: each is one long chain of dependent
// multiply-adds (about 7 cycles a step), and independent chains overlap in the CPU. Every
// piece's arithmetic is the same whether it runs alone or with others, so the same bits.
struct Moments {
  double* j = nullptr;  // Re, Im of J_0 .. J_D
  int D = 0;
  int start = 0;  // > 0: Miller's recurrence from m = start still to run (miller, finish)
  // true: J_m e^{-z} is stored, not J_m (Re z large: sinh z overflows; moments_begin's `scaled`)
  bool scaled = false;
  cd j0, j1;
  double izr = 0, izi = 0;                    // 1/z
  double f1r = 0, f1i = 0, f0r = 0, f0i = 0;  // f_{m+1}, f_m
};

// std::abs (hypot) costs about as much as ten steps of a recurrence (three per piece: about 2 %
// of the p-method's time). Its results here only decide (a threshold, an integer part, which of
// two is larger), so a square root of the sum of squares serves wherever it lies more than
// 1e-13 (relative) from the decision's edge: it and hypot (errors below 2 and 1 ulp, 4e-16) then
// decide alike, and the results are those of std::abs. Near an edge (or out of the range where
// the squares are exact to rounding), std::abs. tests/aero_compressed_transform_test.cpp
// compares the bits with the std::complex form on both sides of every edge.
double squared_norm(cd a) { return a.real() * a.real() + a.imag() * a.imag(); }
bool normal_range(double s) { return s > 1e-280 && s < 1e280; }

// |z| for moments_begin's decisions: |z| < 1e-300, |z| < 0.1, D <= |z|/2, ceil(|z|).
double decision_abs(cd z, int D) {
  const double s = squared_norm(z);
  if (normal_range(s)) {
    const double a = std::sqrt(s), tol = 1e-13 * a;
    const auto clear = [&](double edge) { return std::abs(a - edge) > tol; };
    if (clear(0.1) && clear(2.0 * D) && clear(std::round(a))) return a;
  }
  return std::abs(z);
}

// std::abs(a) >= std::abs(b). Miller's J_0, J_1 before the normalization lie anywhere in
// 1e-250 .. 1e250: both scaled by one power of two first (exact).
bool abs_not_less(cd a, cd b) {
  const double big = std::max(std::max(std::abs(a.real()), std::abs(a.imag())),
                              std::max(std::abs(b.real()), std::abs(b.imag())));
  const double f = big > 0 && std::isfinite(big) ? std::ldexp(1.0, -std::ilogb(big)) : 1.0;
  const double sa = squared_norm(f * a), sb = squared_norm(f * b);
  if (normal_range(sa) && normal_range(sb)) {
    if (sa > sb * (1.0 + 1e-12)) return true;
    if (sb > sa * (1.0 + 1e-12)) return false;
  }
  return std::abs(a) >= std::abs(b);
}

// J_0 = int e^{-zx} dx = 2 sinh(z)/z, J_1 = int x e^{-zx} dx = -2 (z cosh z - sinh z)/z^2
// (series below |z| = 0.1, where the difference cancels), and the recurrence of the
// modified spherical Bessel functions, J_m = 2 (-1)^m i_m(z):
//   J_{m+1} = J_{m-1} + (2m+1)/z J_m.
// The recurrences' complex products are written out in real arithmetic, the operations of
// std::complex (GCC's inline (a + bi)(c + di) = (ac - bd) + (ad + bc) i; a real factor
// componentwise), so the same bits as the std::complex code they replace, without its NaN
// checks (the values here are finite).
// Here: everything but Miller's recurrence (J complete unless s.start > 0).
// With `scaled` and Re z > kScaledAbove, J_m e^{-z} instead of J_m (s.scaled): J_0 = 2 sinh(z)/z
// overflows beyond Re z = 710, though the piece's moment c_m h e^{-p mid} J_m(p h) =
// c_m h e^{-p (mid - h)} (J_m e^{-z}) is finite for every Re p > 0 (the potential flow's root
// count evaluates Q^ at Re p up to the growth bound). The recurrences are linear, so they carry
// the scale; below the threshold nothing changes (the same bits as before).
constexpr double kScaledAbove = 600.0;
void moments_begin(cd z, int D, cd* J, Moments& s, bool scaled = false) {
  s.start = 0;
  s.scaled = scaled && z.real() > kScaledAbove;
  const double az = decision_abs(z, D);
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
  } else if (s.scaled) {
    // e^{-z} sinh z = (1 - e^{-2z})/2, e^{-z} cosh z = (1 + e^{-2z})/2.
    const cd e2 = std::exp(-2.0 * z);
    j0 = (1.0 - e2) / z;
    j1 = -(z * (1.0 + e2) - (1.0 - e2)) / (z * z);
  } else {
    const cd sh = std::sinh(z), ch = std::cosh(z);
    j0 = 2.0 * sh / z;
    j1 = -2.0 * (z * ch - sh) / (z * z);
  }
  J[0] = j0;
  if (D == 0) return;
  J[1] = j1;
  const cd iz = 1.0 / z;
  const double izr = iz.real(), izi = iz.imag();
  double* j = reinterpret_cast<double*>(J);
  if (D <= 0.5 * az) {
    // Forward: stable while m <= |z|/2 (no solution dominates there; 1e-14 relative measured
    // against 3000-point quadrature for |z| up to 600, Re z up to +-60).
    for (int m = 1; m < D; ++m) {
      const double k = 2.0 * m + 1.0, kr = k * izr, ki = k * izi;  // (2m+1)/z
      const double ar = j[2 * m], ai = j[2 * m + 1];
      j[2 * m + 2] = j[2 * m - 2] + (kr * ar - ki * ai);
      j[2 * m + 3] = j[2 * m - 1] + (kr * ai + ki * ar);
    }
    return;
  }
  // Miller: J_m decays like z^m / (2m+1)!! beyond m ~ |z|; backward from far enough above
  // both D and |z| that the start's error has died out, normalized by the larger of J_0, J_1
  // (they have no common zero). Rescaled against overflow (small |z| grows fast).
  s.j = j;
  s.D = D;
  s.start = D + 20 + static_cast<int>(std::ceil(az));
  s.j0 = j0;
  s.j1 = j1;
  s.izr = izr;
  s.izi = izi;
  s.f1r = 0.0;
  s.f1i = 0.0;
  s.f0r = 1e-250;
  s.f0i = 0.0;
}

// One step m of Miller's recurrence: f_{m-1} = f_{m+1} - (2m+1)/z f_m, f_m stored as J_m for
// m <= D.
inline void miller_step(Moments& s, int m, double k) {
  const double kr = k * s.izr, ki = k * s.izi;  // k = 2m + 1
  const double gr = s.f1r - (kr * s.f0r - ki * s.f0i), gi = s.f1i - (kr * s.f0i + ki * s.f0r);
  if (m <= s.D) {
    s.j[2 * m] = s.f0r;
    s.j[2 * m + 1] = s.f0i;
  }
  s.f1r = s.f0r;
  s.f1i = s.f0i;
  s.f0r = gr;
  s.f0i = gi;
  if (std::abs(s.f0r) + std::abs(s.f0i) > 1e250) {
    s.f0r *= 1e-250;
    s.f0i *= 1e-250;
    s.f1r *= 1e-250;
    s.f1i *= 1e-250;
    for (int q = 2 * m; q < 2 * s.D + 2; ++q) s.j[q] *= 1e-250;
  }
}

// Miller's recurrences of K pieces (start > 0), interleaved: each runs from its own start
// down to m = 1. The states are copied to locals so that they stay in registers.
template <int K>
void miller(Moments* const* pieces) {
  Moments s[K];
  int top = 0;
  for (int q = 0; q < K; ++q) {
    s[q] = *pieces[q];
    top = std::max(top, s[q].start);
  }
  for (int m = top; m >= 1; --m) {
    const double k = 2.0 * m + 1.0;
#pragma GCC unroll 4
    for (int q = 0; q < K; ++q)
      if (m <= s[q].start) miller_step(s[q], m, k);
  }
  for (int q = 0; q < K; ++q) *pieces[q] = s[q];
}

// After Miller's recurrence: J_0 and the normalization.
void moments_finish(Moments& s) {
  double* j = s.j;
  j[0] = s.f0r;
  j[1] = s.f0i;
  const cd J0(j[0], j[1]), J1(j[2], j[3]);
  const cd scale = abs_not_less(J0, J1) ? s.j0 / J0 : s.j1 / J1;
  const double sr = scale.real(), si = scale.imag();
  for (int m = 0; m <= s.D; ++m) {
    const double ar = j[2 * m], ai = j[2 * m + 1];
    j[2 * m] = ar * sr - ai * si;
    j[2 * m + 1] = ar * si + ai * sr;
  }
}

}  // namespace

void legendre_exp_moments(cd z, int D, cd* J) {
  Moments s;
  moments_begin(z, D, J, s);
  if (s.start == 0) return;
  Moments* one = &s;
  miller<1>(&one);
  moments_finish(s);
}

namespace {

// c_m = sqrt((2m+1)/(2h)), m = 0 .. degree - 1: phi_m = c_m P_m(x) on a piece of half-length h.
std::vector<double> legendre_norms(int degree, double half) {
  std::vector<double> c;
  for (int m = 0; m < degree; ++m) c.push_back(std::sqrt((2.0 * m + 1.0) / (2.0 * half)));
  return c;
}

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

// The evaluation's two small dense products, T = W N (r x sum_b D_b times sum_b D_b x C) and
// Y = US T (2 n^2 x r times r x C), C = 2 columns (Re, Im of nu) or 4 (and of nu'): 26 x 181 and
// 288 x 26 for appendix D, evaluated thousands of times (about 40 % of the p-method's tracking).
//
// The arithmetic, defined once: every output entry is one chain of fused multiply-adds over the
// inner index in ascending order,
//   out(i, c) = s_len,  s_0 = +0,  s_{j+1} = fma(A(i, j), X(j, c), s_j),
// each fma exactly rounded. Every implementation below computes exactly these chains, so they
// give the same bits on every CPU (the p-method's scout of a boundary such as 2-D pinned,
// 8 modes, M = 1.05 depends on the last digits: tests/stability_pmethod_test.cpp), and the
// columns are independent, so the 2-column evaluation (Q^ alone) gives the same Q^ as the
// 4-column one. The SIMD paths vectorize ACROSS the output rows i (a column of A, padded with
// zeros to whole registers, times a broadcast X(j, c)), never along a chain; the padding rows'
// outputs are never read. A is column-major with leading dimension lda (a multiple of 8 for
// the SIMD paths), X(j, c) = X[j xj + c xc], out(i, c) = out[i + c ldo].
struct Product {
  const double* A;
  Eigen::Index lda, rows, len;  // rows: the rows wanted (the SIMD paths compute lda of them)
  const double* X;
  Eigen::Index xj, xc;
  double* out;
  Eigen::Index ldo;
};

// Portable: std::fma is exactly rounded everywhere (an instruction with FMA hardware, glibc's
// exact emulation without: slow there, but right).
template <int C>
void product_portable(const Product& p) {
  for (int c = 0; c < C; ++c)
    for (Eigen::Index i = 0; i < p.rows; ++i) {
      double s = 0.0;
      for (Eigen::Index j = 0; j < p.len; ++j)
        s = std::fma(p.A[j * p.lda + i], p.X[j * p.xj + c * p.xc], s);
      p.out[i + c * p.ldo] = s;
    }
}

#if defined(__GNUC__) && defined(__x86_64__)
#define TAIFUN_HAVE_X86_PRODUCTS 1
// B register blocks of rows (4 rows each with AVX2, 8 with AVX-512) times C columns: B C
// independent chains in flight (the fma latency, not their number, bounds one chain), B loads
// of A and C broadcasts of X per step j.
#define TAIFUN_PRODUCT_BLOCK(NAME, TARGET, VEC, WIDTH, ZERO, LOAD, BCAST, FMA, STORE)   \
  template <int B, int C>                                                               \
  __attribute__((target(TARGET))) void NAME(const Product& p, Eigen::Index i0) {        \
    VEC acc[C][B];                                                                      \
    _Pragma("GCC unroll 16") for (int c = 0; c < C; ++c)                                \
        _Pragma("GCC unroll 16") for (int b = 0; b < B; ++b) acc[c][b] = ZERO();        \
    const double* a = p.A + i0;                                                         \
    const double* x = p.X;                                                              \
    for (Eigen::Index j = 0; j < p.len; ++j, a += p.lda, x += p.xj) {                   \
      VEC av[B];                                                                        \
      _Pragma("GCC unroll 16") for (int b = 0; b < B; ++b) av[b] = LOAD(a + WIDTH * b); \
      _Pragma("GCC unroll 16") for (int c = 0; c < C; ++c) {                            \
        const VEC xv = BCAST(x[c * p.xc]);                                              \
        _Pragma("GCC unroll 16") for (int b = 0; b < B; ++b) acc[c][b] =                \
            FMA(av[b], xv, acc[c][b]);                                                  \
      }                                                                                 \
    }                                                                                   \
    _Pragma("GCC unroll 16") for (int c = 0; c < C; ++c)                                \
        _Pragma("GCC unroll 16") for (int b = 0; b < B; ++b)                            \
            STORE(p.out + c * p.ldo + i0 + WIDTH * b, acc[c][b]);                       \
  }

TAIFUN_PRODUCT_BLOCK(block_avx2, "avx2,fma", __m256d, 4, _mm256_setzero_pd, _mm256_load_pd,
                     _mm256_set1_pd, _mm256_fmadd_pd, _mm256_store_pd)
TAIFUN_PRODUCT_BLOCK(block_avx512, "avx512f", __m512d, 8, _mm512_setzero_pd, _mm512_load_pd,
                     _mm512_set1_pd, _mm512_fmadd_pd, _mm512_store_pd)
#undef TAIFUN_PRODUCT_BLOCK

// All lda rows in groups of B blocks, the rest with fewer.
template <int B, int C>
__attribute__((target("avx2,fma"))) void product_avx2(const Product& p, Eigen::Index i0 = 0) {
  for (; i0 + 4 * B <= p.lda; i0 += 4 * B) block_avx2<B, C>(p, i0);
  if constexpr (B > 1)
    if (i0 < p.lda) product_avx2<B - 1, C>(p, i0);
}

template <int B, int C>
__attribute__((target("avx512f"))) void product_avx512(const Product& p, Eigen::Index i0 = 0) {
  for (; i0 + 8 * B <= p.lda; i0 += 8 * B) block_avx512<B, C>(p, i0);
  if constexpr (B > 1)
    if (i0 < p.lda) product_avx512<B - 1, C>(p, i0);
}
#endif

// The columns of N (evaluate): nu_m = (c_m e) J_m and nu'_m = -mid nu_m - ((c_m h) e) xj_m,
// xj_m = ((m + 1) J_{m+1} + m J_{m-1}) / (2m + 1) (+ 0 at m = 0) = int x P_m e^{-zx} dx, for
// m in [from, to) of one piece: the complex products and quotients written out in real
// arithmetic, the same operations as std::complex's (GCC's inline forms: (a + bi)(c + di) =
// (ac - bd) + (ad + bc) i, a real factor or divisor componentwise), so the same bits as the
// std::complex code this replaces, without its NaN checks (the values here are finite). n2, n3
// null: nu alone. j: Re, Im of J_0 .. J_D.
struct Fill {
  const double* j;
  const double* norm;  // c_m
  double er, ei, half, neg_mid;
  double *n0, *n1, *n2, *n3;  // Re nu, Im nu, Re nu', Im nu' (from m = 0 of the piece)
};

void fill_scalar(const Fill& f, int from, int to) {
  const double* j = f.j;
  for (int m = from; m < to; ++m) {
    const double dm = m, c = f.norm[m];
    const double ar = c * f.er, ai = c * f.ei;  // c e
    const double nr = ar * j[2 * m] - ai * j[2 * m + 1], ni = ar * j[2 * m + 1] + ai * j[2 * m];
    f.n0[m] = nr;
    f.n1[m] = ni;
    if (!f.n2) continue;
    const double pr = m > 0 ? dm * j[2 * m - 2] : 0.0, pi = m > 0 ? dm * j[2 * m - 1] : 0.0;
    const double q = 2.0 * dm + 1.0;
    const double xr = ((dm + 1.0) * j[2 * m + 2] + pr) / q,
                 xi = ((dm + 1.0) * j[2 * m + 3] + pi) / q;
    const double ch = c * f.half, br = ch * f.er, bi = ch * f.ei;
    f.n2[m] = f.neg_mid * nr - (br * xr - bi * xi);
    f.n3[m] = f.neg_mid * ni - (br * xi + bi * xr);
  }
}

#ifdef TAIFUN_HAVE_X86_PRODUCTS
// fill_scalar for 8 m at a time (m >= 1, m + 8 <= D: J_{m+8} is the last read), the same
// operations lane by lane; fp-contract=off: AVX-512F brings FMA, and a contracted a b - c d
// would round differently from the scalar code. Returns the first m left to fill_scalar.
#define TAIFUN_AVX512_EXACT __attribute__((target("avx512f"), optimize("fp-contract=off")))
TAIFUN_AVX512_EXACT inline __m512d real8(const double* p) {  // Re of 8 complex from p
  return _mm512_permutex2var_pd(_mm512_loadu_pd(p), _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0),
                                _mm512_loadu_pd(p + 8));
}
TAIFUN_AVX512_EXACT inline __m512d imag8(const double* p) {
  return _mm512_permutex2var_pd(_mm512_loadu_pd(p), _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1),
                                _mm512_loadu_pd(p + 8));
}
TAIFUN_AVX512_EXACT int fill_avx512(const Fill& f, int D) {
  const double* j = f.j;
  const __m512d er = _mm512_set1_pd(f.er), ei = _mm512_set1_pd(f.ei);
  const __m512d half = _mm512_set1_pd(f.half), neg_mid = _mm512_set1_pd(f.neg_mid);
  const __m512d one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
  const __m512d lanes = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
  int m = 1;
  for (; m + 8 <= D; m += 8) {
    const __m512d dm = _mm512_add_pd(_mm512_set1_pd(m), lanes);  // exact
    const __m512d c = _mm512_loadu_pd(f.norm + m);
    const __m512d ar = _mm512_mul_pd(c, er), ai = _mm512_mul_pd(c, ei);
    const __m512d jr = real8(j + 2 * m), ji = imag8(j + 2 * m);
    const __m512d nr = _mm512_sub_pd(_mm512_mul_pd(ar, jr), _mm512_mul_pd(ai, ji));
    const __m512d ni = _mm512_add_pd(_mm512_mul_pd(ar, ji), _mm512_mul_pd(ai, jr));
    _mm512_storeu_pd(f.n0 + m, nr);
    _mm512_storeu_pd(f.n1 + m, ni);
    if (!f.n2) continue;
    const __m512d pr = _mm512_mul_pd(dm, real8(j + 2 * m - 2));
    const __m512d pi = _mm512_mul_pd(dm, imag8(j + 2 * m - 2));
    const __m512d q = _mm512_add_pd(_mm512_mul_pd(two, dm), one);
    const __m512d dm1 = _mm512_add_pd(dm, one);
    const __m512d xr =
        _mm512_div_pd(_mm512_add_pd(_mm512_mul_pd(dm1, real8(j + 2 * m + 2)), pr), q);
    const __m512d xi =
        _mm512_div_pd(_mm512_add_pd(_mm512_mul_pd(dm1, imag8(j + 2 * m + 2)), pi), q);
    const __m512d ch = _mm512_mul_pd(c, half);
    const __m512d br = _mm512_mul_pd(ch, er), bi = _mm512_mul_pd(ch, ei);
    _mm512_storeu_pd(f.n2 + m,
                     _mm512_sub_pd(_mm512_mul_pd(neg_mid, nr),
                                   _mm512_sub_pd(_mm512_mul_pd(br, xr), _mm512_mul_pd(bi, xi))));
    _mm512_storeu_pd(f.n3 + m,
                     _mm512_sub_pd(_mm512_mul_pd(neg_mid, ni),
                                   _mm512_add_pd(_mm512_mul_pd(br, xi), _mm512_mul_pd(bi, xr))));
  }
  return m;
}
#undef TAIFUN_AVX512_EXACT

// The same with AVX2 (4 m at a time; target "avx2" without "fma", and fp-contract off).
#define TAIFUN_AVX2_EXACT __attribute__((target("avx2"), optimize("fp-contract=off")))
TAIFUN_AVX2_EXACT inline __m256d real4(const double* p) {  // Re of 4 complex from p
  const __m256d lo = _mm256_loadu_pd(p), hi = _mm256_loadu_pd(p + 4);
  return _mm256_permute4x64_pd(_mm256_unpacklo_pd(lo, hi), 0xd8);  // (0, 2, 1, 3)
}
TAIFUN_AVX2_EXACT inline __m256d imag4(const double* p) {
  const __m256d lo = _mm256_loadu_pd(p), hi = _mm256_loadu_pd(p + 4);
  return _mm256_permute4x64_pd(_mm256_unpackhi_pd(lo, hi), 0xd8);
}
TAIFUN_AVX2_EXACT int fill_avx2(const Fill& f, int D) {
  const double* j = f.j;
  const __m256d er = _mm256_set1_pd(f.er), ei = _mm256_set1_pd(f.ei);
  const __m256d half = _mm256_set1_pd(f.half), neg_mid = _mm256_set1_pd(f.neg_mid);
  const __m256d one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0);
  const __m256d lanes = _mm256_set_pd(3, 2, 1, 0);
  int m = 1;
  for (; m + 4 <= D; m += 4) {
    const __m256d dm = _mm256_add_pd(_mm256_set1_pd(m), lanes);  // exact
    const __m256d c = _mm256_loadu_pd(f.norm + m);
    const __m256d ar = _mm256_mul_pd(c, er), ai = _mm256_mul_pd(c, ei);
    const __m256d jr = real4(j + 2 * m), ji = imag4(j + 2 * m);
    const __m256d nr = _mm256_sub_pd(_mm256_mul_pd(ar, jr), _mm256_mul_pd(ai, ji));
    const __m256d ni = _mm256_add_pd(_mm256_mul_pd(ar, ji), _mm256_mul_pd(ai, jr));
    _mm256_storeu_pd(f.n0 + m, nr);
    _mm256_storeu_pd(f.n1 + m, ni);
    if (!f.n2) continue;
    const __m256d pr = _mm256_mul_pd(dm, real4(j + 2 * m - 2));
    const __m256d pi = _mm256_mul_pd(dm, imag4(j + 2 * m - 2));
    const __m256d q = _mm256_add_pd(_mm256_mul_pd(two, dm), one);
    const __m256d dm1 = _mm256_add_pd(dm, one);
    const __m256d xr =
        _mm256_div_pd(_mm256_add_pd(_mm256_mul_pd(dm1, real4(j + 2 * m + 2)), pr), q);
    const __m256d xi =
        _mm256_div_pd(_mm256_add_pd(_mm256_mul_pd(dm1, imag4(j + 2 * m + 2)), pi), q);
    const __m256d ch = _mm256_mul_pd(c, half);
    const __m256d br = _mm256_mul_pd(ch, er), bi = _mm256_mul_pd(ch, ei);
    _mm256_storeu_pd(f.n2 + m,
                     _mm256_sub_pd(_mm256_mul_pd(neg_mid, nr),
                                   _mm256_sub_pd(_mm256_mul_pd(br, xr), _mm256_mul_pd(bi, xi))));
    _mm256_storeu_pd(f.n3 + m,
                     _mm256_sub_pd(_mm256_mul_pd(neg_mid, ni),
                                   _mm256_add_pd(_mm256_mul_pd(br, xi), _mm256_mul_pd(bi, xr))));
  }
  return m;
}
#undef TAIFUN_AVX2_EXACT
#endif

// The implementations: CompressedTransform::Simd without Auto, the same values.
enum class Impl { Portable = 1, Avx2 = 2, Avx512 = 3 };

template <int C>
void product(Impl s, const Product& p) {
  switch (s) {
#ifdef TAIFUN_HAVE_X86_PRODUCTS
    case Impl::Avx512:
      return product_avx512<4, C>(p);  // 16 (C = 4) or 8 chains of 8 rows
    case Impl::Avx2: {
      constexpr int B = C == 4 ? 3 : 4;  // 12 or 8 chains of 4 rows (16 registers)
      return product_avx2<B, C>(p);
    }
#endif
    default:
      return product_portable<C>(p);
  }
}

#ifdef TAIFUN_HAVE_X86_PRODUCTS
bool cpu_has(Impl s) {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return s == Impl::Portable || (s == Impl::Avx2 && avx2) || (s == Impl::Avx512 && avx512);
}
#else
bool cpu_has(Impl s) { return s == Impl::Portable; }
#endif

// The implementation CompressedTransform::Simd::Auto stands for: TAIFUN_SIMD if set (to check or
// compare the paths in whole runs; the results are the same bits whichever it names), else the
// fastest the CPU has. Read once.
Impl auto_impl() {
  static const Impl s = [] {
    const char* v = std::getenv("TAIFUN_SIMD");
    if (v == nullptr || *v == '\0') {
      for (Impl t : {Impl::Avx512, Impl::Avx2})
        if (cpu_has(t)) return t;
      return Impl::Portable;
    }
    const std::string name(v);
    Impl t = Impl::Portable;
    if (name == "avx2")
      t = Impl::Avx2;
    else if (name == "avx512")
      t = Impl::Avx512;
    else if (name != "portable")
      throw Error(ErrorKind::Input, "TAIFUN_SIMD",
                  fmt::format("must be portable, avx2 or avx512 (got '{}')", name));
    if (!cpu_has(t))
      throw Error(
          ErrorKind::Input, "TAIFUN_SIMD",
          fmt::format("'{}': this CPU does not have it (or the build is not x86-64)", name));
    return t;
  }();
  return s;
}

}  // namespace

void CompressionOptions::validate() const {
  if (!(tolerance > 0 && std::isfinite(tolerance)))
    throw Error(ErrorKind::Input, "tolerance",
                fmt::format("must be finite and > 0 (got {})", tolerance));
  if (max_rank < 0)
    throw Error(ErrorKind::Input, "max_rank", fmt::format("must be >= 0 (got {})", max_rank));
}

CompressedTransform::CompressedTransform(const KernelTransform& k, const CompressionOptions& o)
    : n_(k.n_), tolerance_(o.tolerance), max_rank_(o.max_rank), S_(k.S_), D_(k.D_) {
  o.validate();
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
    pc.norm = legendre_norms(pc.degree, pc.half);
    total += pc.degree;
    pieces_.push_back(pc);
  }
  Eigen::MatrixXd C(rows, total);
  for (std::size_t b = 0; b < nb; ++b)
    C.middleCols(pieces_[b].offset, pieces_[b].degree) = A[b].leftCols(pieces_[b].degree);
  // Rank: the smallest r whose discarded singular values have a norm below tau.
  const linalg::ThinSvd svd = linalg::thin_svd(C);
  const Eigen::VectorXd& sv = svd.singular_values;
  Eigen::Index r = sv.size();
  double t2 = 0;
  while (r > 1 && t2 + sv(r - 1) * sv(r - 1) <= tau * tau) {
    t2 += sv(r - 1) * sv(r - 1);
    --r;
  }
  if (o.max_rank > 0) r = std::min<Eigen::Index>(r, o.max_rank);
  US_ = svd.U.leftCols(r) * sv.head(r).asDiagonal();
  W_ = svd.V.leftCols(r).transpose();
  const Eigen::MatrixXd E = C - US_ * W_;  // the discarded part, exactly
  eps_h_ = std::sqrt(dh2) + E.topRows(nn).norm();
  eps_i_ = std::sqrt(di2) + E.bottomRows(nn).norm();
  pack();
}

CompressedTransform::CompressedTransform(const CompressedForm& f)
    : n_(f.n_modes),
      tolerance_(f.tolerance),
      max_rank_(f.max_rank),
      s_max_(f.s_max),
      norm_(f.kernel_norm),
      eps_h_(f.eps_h),
      eps_i_(f.eps_i),
      S_(f.S),
      D_(f.D),
      US_(f.US),
      W_(f.W) {
  auto bad = [](const std::string& why) {
    throw Error(ErrorKind::Input, "compressed transform", why);
  };
  if (n_ < 1) bad(fmt::format("n_modes must be >= 1 (got {})", n_));
  CompressionOptions o;
  o.tolerance = tolerance_;
  o.max_rank = max_rank_;
  o.validate();
  for (double v : {s_max_, norm_, eps_h_, eps_i_})
    if (!(std::isfinite(v) && v >= 0))
      bad("s_max, kernel_norm, eps_h and eps_i must be finite and >= 0");
  if (!(s_max_ > 0)) bad("s_max must be > 0");
  if (S_.rows() != n_ || S_.cols() != n_ || D_.rows() != n_ || D_.cols() != n_)
    bad(fmt::format("S and D must be {0} x {0}", n_));
  const std::size_t nb = f.piece_mid.size();
  if (nb < 1 || f.piece_half.size() != nb || f.piece_degree.size() != nb)
    bad("piece_mid, piece_half and piece_degree must have the same length >= 1");
  int total = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    Piece pc;
    pc.mid = f.piece_mid[b];
    pc.half = f.piece_half[b];
    pc.degree = f.piece_degree[b];
    if (!(std::isfinite(pc.mid) && pc.half > 0 && std::isfinite(pc.half)))
      bad(fmt::format("piece {}: mid must be finite and half > 0", b));
    if (pc.degree < 1 || pc.degree > 100000)
      bad(fmt::format("piece {}: degree must lie in [1, 100000] (got {})", b, pc.degree));
    if (b > 0 && !(pc.mid > pieces_.back().mid)) bad("pieces must be in ascending order");
    pc.offset = total;
    pc.norm = legendre_norms(pc.degree, pc.half);
    total += pc.degree;
    pieces_.push_back(pc);
  }
  if (W_.cols() != total)
    bad(fmt::format("W must have sum of degrees = {} columns (got {})", total, W_.cols()));
  if (US_.rows() != 2 * n_ * n_ || US_.cols() != W_.rows() || W_.rows() < 1)
    bad(fmt::format("US must be {} x r and W r x {} with r >= 1 (got {} x {} and {} x {})",
                    2 * n_ * n_, total, US_.rows(), US_.cols(), W_.rows(), W_.cols()));
  if (!S_.allFinite() || !D_.allFinite() || !US_.allFinite() || !W_.allFinite())
    bad("S, D, US and W must be finite");
  pack();
}

CompressedForm CompressedTransform::form() const {
  CompressedForm f;
  f.n_modes = n_;
  f.tolerance = tolerance_;
  f.max_rank = max_rank_;
  f.s_max = s_max_;
  f.kernel_norm = norm_;
  f.eps_h = eps_h_;
  f.eps_i = eps_i_;
  f.S = S_;
  f.D = D_;
  for (const Piece& pc : pieces_) {
    f.piece_mid.push_back(pc.mid);
    f.piece_half.push_back(pc.half);
    f.piece_degree.push_back(pc.degree);
  }
  f.US = US_;
  f.W = W_;
  return f;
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

namespace {
// The implementation a CompressedTransform::Simd (as int: the type is private) names.
Impl implementation(int simd) { return simd == 0 ? auto_impl() : static_cast<Impl>(simd); }
}  // namespace

bool CompressedTransform::simd_available(Simd s) {
  return s == Simd::Auto || cpu_has(implementation(static_cast<int>(s)));
}

void CompressedTransform::pack() {
  auto pack = [](const RowMatrix& A, Eigen::Index& ld, std::vector<Pack>& out) {
    ld = (A.rows() + 7) / 8 * 8;
    out.assign(static_cast<std::size_t>(ld / 8 * A.cols()), Pack{});
    double* d = out.empty() ? nullptr : out.front().v;
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      for (Eigen::Index i = 0; i < A.rows(); ++i) d[j * ld + i] = A(i, j);
  };
  pack(W_, rows_w_, Wc_);
  pack(US_, rows_us_, USc_);
}

void CompressedTransform::evaluate(cd p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ) const {
  evaluate(p, Q, dQ, Simd::Auto);
}

void CompressedTransform::evaluate(cd p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ,
                                   Simd simd) const {
  const Impl impl = implementation(static_cast<int>(simd));
  if (!cpu_has(impl))
    throw Error(ErrorKind::Internal, "CompressedTransform::evaluate",
                "the requested SIMD implementation is not available on this CPU");
  const Eigen::Index M = W_.cols();
  const int cols = dQ ? 4 : 2;
  // nu_m = int phi_m e^{-ps} ds = c_m h e^{-p mid} J_m(p h), and for dQ^/dp
  // nu'_m = int phi_m (-s) e^{-ps} ds = -mid nu_m - c_m h^2 e^{-p mid} int x P_m e^{-zx} dx.
  thread_local std::vector<double> N;   // column-major, `cols` columns
  thread_local std::vector<Pack> T, Y;  // column-major, rows_w_ and rows_us_ rows, `cols` columns
  thread_local std::vector<cd> J;       // J_0 .. J_D of each piece, piece b from offset + b
  thread_local std::vector<Moments> moments;
  thread_local std::vector<Moments*> backward;
  N.resize(static_cast<std::size_t>(M) * cols);
  J.resize(static_cast<std::size_t>(M) + pieces_.size());
  moments.resize(pieces_.size());
  backward.clear();
  for (std::size_t b = 0; b < pieces_.size(); ++b) {
    const Piece& pc = pieces_[b];
    moments_begin(p * pc.half, pc.degree, J.data() + pc.offset + b, moments[b], true);
    if (moments[b].start > 0) backward.push_back(&moments[b]);
  }
  // Miller's recurrences three at a time (three chains fill the SSE2 registers).
  std::size_t g = 0;
  for (; g + 3 <= backward.size(); g += 3) miller<3>(backward.data() + g);
  if (backward.size() - g == 2) miller<2>(backward.data() + g);
  if (backward.size() - g == 1) miller<1>(backward.data() + g);
  for (Moments* m : backward) moments_finish(*m);
  // N column-major (N(k, c) = N[k + c M]); with AVX-512 or AVX2, 8 or 4 m at a time, the same
  // bits (fill_avx512, fill_avx2).
  for (std::size_t b = 0; b < pieces_.size(); ++b) {
    const Piece& pc = pieces_[b];
    const cd e = pc.half * std::exp(-p * (moments[b].scaled ? pc.mid - pc.half : pc.mid));
    double* n = N.data() + pc.offset;
    const Fill f{reinterpret_cast<const double*>(J.data() + pc.offset + b),
                 pc.norm.data(),
                 e.real(),
                 e.imag(),
                 pc.half,
                 -pc.mid,
                 n,
                 n + M,
                 dQ ? n + 2 * M : nullptr,
                 dQ ? n + 3 * M : nullptr};
    int m = 0;
#ifdef TAIFUN_HAVE_X86_PRODUCTS
    if (impl == Impl::Avx512 || impl == Impl::Avx2) {
      fill_scalar(f, 0, std::min(1, pc.degree));
      m = std::min(impl == Impl::Avx512 ? fill_avx512(f, pc.degree) : fill_avx2(f, pc.degree),
                   pc.degree);
    }
#endif
    fill_scalar(f, m, pc.degree);
  }
  T.resize(static_cast<std::size_t>(rows_w_ / 8 * cols));
  Y.resize(static_cast<std::size_t>(rows_us_ / 8 * cols));
  double* t = T.front().v;
  double* y = Y.front().v;
  // T = W N (N(j, c) = N[j + c M]), then Y = US T (T(k, c) = t[k + c rows_w_]).
  const Product first{Wc_.front().v, rows_w_, W_.rows(), M, N.data(), 1, M, t, rows_w_};
  const Product second{USc_.front().v, rows_us_, US_.rows(), US_.cols(), t, 1,
                       rows_w_,        y,        rows_us_};
  if (dQ) {
    product<4>(impl, first);
    product<4>(impl, second);
  } else {
    product<2>(impl, first);
    product<2>(impl, second);
  }
  // Q^ = S + p D + h + p i and dQ^/dp = D + dh + i + p di, as std::complex evaluates them
  // (left to right; a real term adds to the real part only), written out as in fill_scalar.
  const int nn = n_ * n_;
  const Eigen::Index ld = rows_us_;
  const double pr = p.real(), pi = p.imag();
  Q.resize(n_, n_);
  if (dQ) dQ->resize(n_, n_);
  cd* q = Q.data();
  cd* dq = dQ ? dQ->data() : nullptr;
  for (int b = 0; b < n_; ++b)
    for (int a = 0; a < n_; ++a) {  // column-major Q, row-major entries e = a n + b
      const int e = a * n_ + b;
      const Eigen::Index k = b * n_ + a;
      const double s = S_.data()[k], d = D_.data()[k];
      const double hr = y[e], hi = y[e + ld], ir = y[nn + e], ii = y[nn + e + ld];
      q[k] = cd(((pr * d + s) + hr) + (pr * ir - pi * ii), ((pi * d) + hi) + (pr * ii + pi * ir));
      if (dq) {
        const double dhr = y[e + 2 * ld], dhi = y[e + 3 * ld];
        const double dir = y[nn + e + 2 * ld], dii = y[nn + e + 3 * ld];
        dq[k] = cd(((dhr + d) + ir) + (pr * dir - pi * dii), (dhi + ii) + (pr * dii + pi * dir));
      }
    }
}

Eigen::MatrixXcd CompressedTransform::operator()(cd p) const {
  Eigen::MatrixXcd Q;
  evaluate(p, Q, nullptr);
  return Q;
}

}  // namespace taifun::aero
