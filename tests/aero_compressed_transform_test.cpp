// The compressed transform of the kernels (aero::CompressedTransform): the Legendre moments,
// agreement with the exact transform and with converged references within the stated error
// bound, and the bound honoured when the rank is forced small (so that it is the truncation
// that is measured, not the rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>
#include <thread>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "modes/beam_functions.hpp"

namespace {

using namespace taifun;
using cd = std::complex<double>;

aero::AdmittanceSpec spec(double mach, int n, modes::Edge e, double r = 0.0) {
  aero::AdmittanceSpec s;
  s.mach = mach;
  s.modes_x = n;
  s.edges = e;
  s.aspect_ratio = r;
  s.ds = 0.01;
  return s;
}

// The exact transform's own error (its Gauss rules at the kernels' algebraic endpoint
// singularities: measured 1e-12 relative for appendix D, up to 2e-9 for 2-D panels, whose
// kernels are rougher at s_max; docs/potential-flow.md: "about 1e-8") is allowed on top of the
// bound where it is the reference.
constexpr double kExactRelError = 1e-8;

// Converged references (Gauss-Legendre with n nodes per piece, the exact kernels at every
// node): 400 nodes for the 3-D case (converged to 1e-14 relative), 3000 for the 2-D ones
// (their s_max singularity; 1e-13).
Eigen::MatrixXcd reference(const aero::AdmittanceKernels& k, const aero::AdmittanceSpec& s, cd p) {
  return k.laplace(p, s.aspect_ratio > 0 ? 400 : 3000);
}

// The p where the p-method evaluates Q^ (p = p_tau sqrt(mu/lambda)): growth and decay up to
// |Re p| = 2, frequencies up to the high modes at small lambda.
const cd kPoints[] = {cd(0.0, 0.0),    cd(0.3, 2.0),    cd(-0.5, 10.0), cd(1.0, 30.0),
                      cd(-0.2, 5.0),   cd(-0.1, 200.0), cd(-2.0, 60.0), cd(0.5, -40.0),
                      cd(0.05, 120.0), cd(2.0, 1.0)};

}  // namespace

// J_m(z) = int_{-1}^{1} P_m(x) e^{-zx} dx against a 3000-point Gauss rule, for small and large
// |z|, growth and decay, where the forward and where the backward recurrence is used, and at a
// zero of J_0 (z = i pi, where the normalization must use J_1).
TEST(CompressedTransform, LegendreMomentsMatchQuadrature) {
  const modes::GaussRule g = modes::gauss_legendre(3000);
  const int D = 64;
  for (cd z : {cd(0.0, 0.0), cd(1e-3, 1e-3), cd(0.05, -0.3), cd(0.3, 0.2), cd(2, 5), cd(-3, 20),
               cd(8, 3), cd(-20, 40), cd(0.0, std::numbers::pi), cd(0.5, 60), cd(-1, 150),
               cd(-60, 100), cd(30, 300), cd(0.1, 600)}) {
    std::vector<cd> ref(D + 1, 0.0), J(D + 1);
    std::vector<double> P(D + 1);
    for (std::size_t q = 0; q < g.x.size(); ++q) {
      const double x = g.x[q];
      P[0] = 1;
      P[1] = x;
      for (int m = 1; m < D; ++m) P[m + 1] = ((2 * m + 1) * x * P[m] - m * P[m - 1]) / (m + 1);
      const cd e = g.w[q] * std::exp(-z * x);
      for (int m = 0; m <= D; ++m) ref[m] += e * P[m];
    }
    aero::legendre_exp_moments(z, D, J.data());
    double scale = 0;
    for (cd r : ref) scale = std::max(scale, std::abs(r));
    for (int m = 0; m <= D; ++m)
      EXPECT_LE(std::abs(J[m] - ref[m]), 1e-11 * scale) << "z " << z << " m " << m;
  }
}

namespace {

// legendre_exp_moments as it was written with std::complex arithmetic (the same algorithm):
// the real-arithmetic form and its cheaper |z| decisions must give the same bits.
void moments_std_complex(cd z, int D, cd* J) {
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
    const cd iz = 1.0 / z;
    for (int m = 1; m < D; ++m) J[m + 1] = J[m - 1] + ((2.0 * m + 1.0) * iz) * J[m];
    return;
  }
  const int start = D + 20 + static_cast<int>(std::ceil(az));
  const cd iz = 1.0 / z;
  cd f1 = 0.0, f0 = 1e-250;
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

}  // namespace

// Bit for bit the std::complex form, on both sides of every decision (|z| = 0.1, |z| = 2 D, the
// integers that ceil(|z|) picks, z = 0), small and large |z|, growth and decay.
TEST(CompressedTransform, LegendreMomentsBitIdenticalToTheComplexForm) {
  std::vector<cd> zs;
  for (double r :
       {0.0, 1e-310, 1e-5, 0.05, 0.1, 0.3, 1.0, 2.5, 7.0, 20.0, 43.0, 64.0, 86.0, 150.0, 600.0})
    for (double t = 0.0; t < 6.28; t += 0.41)
      for (double rel : {1.0, 1.0 - 1e-15, 1.0 + 1e-15, 1.0 + 1e-9})
        zs.push_back(std::polar(r * rel, t));
  zs.push_back(cd(3.0, 4.0));    // |z| = 5 exactly
  zs.push_back(cd(0.06, 0.08));  // |z| = 0.1
  zs.push_back(cd(0.0, std::numbers::pi));
  for (int D : {0, 1, 2, 10, 32, 43, 73})
    for (cd z : zs) {
      std::vector<cd> a(D + 1), b(D + 1);
      aero::legendre_exp_moments(z, D, a.data());
      moments_std_complex(z, D, b.data());
      EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(cd) * a.size()), 0)
          << "z " << z << " D " << D;
    }
}

// With the default tolerance: within the bound of converged references (two p), and of the
// exact transform (KernelTransform, whose rules resolve e^{-ps} at every p here) plus its own
// error at every p; where 0 <= Re p <= 0.3 the bound is a useful statement (<= 1e-6 |Q^|), not a
// formality. Appendix D's panel (12 clamped modes, a/b = 1, M = 1.35) and 2-D panels at low
// and high supersonic Mach numbers (M = 1.05: the longest memory, s_max = 21).
TEST(CompressedTransform, MatchesExactTransformWithinTheBound) {
  for (const aero::AdmittanceSpec& s :
       {spec(1.35, 12, modes::Edge::Clamped, 1.0), spec(1.05, 8, modes::Edge::Pinned),
        spec(1.2, 8, modes::Edge::Clamped), spec(1.6, 6, modes::Edge::Pinned),
        spec(3.0, 8, modes::Edge::Pinned)}) {
    const aero::AdmittanceKernels k(s);
    const aero::KernelTransform exact(k);
    const aero::CompressedTransform& c = exact.compressed();
    EXPECT_LE(c.rank(), 40) << "M " << s.mach;
    for (cd p : {cd(0.0, 0.0), cd(0.3, 2.0)}) {
      const Eigen::MatrixXcd ref = reference(k, s, p);
      EXPECT_LE((c(p) - ref).norm(), c.error_bound(p)) << "M " << s.mach << " p " << p;
    }
    for (cd p : kPoints) {
      Eigen::MatrixXcd q, dq, qe, dqe;
      c.evaluate(p, q, &dq);
      exact.evaluate(p, qe, &dqe);
      EXPECT_LE((q - qe).norm(), c.error_bound(p) + kExactRelError * qe.norm())
          << "M " << s.mach << " p " << p;
      EXPECT_LE((dq - dqe).norm(), c.derivative_error_bound(p) + kExactRelError * dqe.norm())
          << "M " << s.mach << " p " << p;
      EXPECT_TRUE((c(p) - q).norm() == 0.0) << "Q^ alone is the same";
      if (p.real() >= 0.0 && p.real() <= 0.3) {
        EXPECT_LE(c.error_bound(p), 1e-6 * qe.norm()) << "M " << s.mach << " p " << p;
      }
    }
    EXPECT_EQ(exact.unresolved(), 0) << "M " << s.mach;
  }
}

// Panels whose kernels have two non-analytic points at the same s: a/b = M puts the side-edge
// point M/r and a corner root at s = 1, a/b = M + 1 puts M/r on M/(M+1). The breakpoints are
// merged (strictly increasing), and the compressed form is finite and within its bound of the
// converged reference. Before, the zero-length piece between the coincident points made every
// entry NaN (0/0 in the Legendre analysis), though the kernels themselves are finite there.
TEST(CompressedTransform, CoincidentBreakpointsAreOnePiece) {
  for (const aero::AdmittanceSpec& s :
       {spec(2.0, 4, modes::Edge::Pinned, 2.0), spec(2.0, 4, modes::Edge::Clamped, 3.0),
        spec(1.5, 4, modes::Edge::Pinned, 1.5)}) {
    const aero::AdmittanceKernels k(s);
    const std::vector<double> b = k.breakpoints();
    for (std::size_t i = 1; i < b.size(); ++i)
      EXPECT_GT(b[i] - b[i - 1], 1e-9 * k.s_max()) << "M " << s.mach << " r " << s.aspect_ratio;
    const aero::KernelTransform exact(k);
    const aero::CompressedTransform& c = exact.compressed();
    ASSERT_TRUE(std::isfinite(c.kernel_norm()) && std::isfinite(c.eps_h()) &&
                std::isfinite(c.eps_i()))
        << "M " << s.mach << " r " << s.aspect_ratio;
    for (cd p : {cd(0.0, 0.0), cd(0.3, 2.0), cd(-0.2, 5.0)}) {
      const Eigen::MatrixXcd ref = k.laplace(p, 400);
      ASSERT_TRUE(c(p).allFinite());
      EXPECT_LE((c(p) - ref).norm(), c.error_bound(p) + kExactRelError * ref.norm())
          << "M " << s.mach << " r " << s.aspect_ratio << " p " << p;
    }
  }
}

// The rank forced small: the truncation error is large, and it stays within the bound at every
// p; the bound is not vacuous (the error reaches at least 1e-4 of it somewhere) and both fall
// as the rank grows.
TEST(CompressedTransform, BoundHonouredWhenTheRankIsForcedSmall) {
  const aero::AdmittanceKernels k(spec(1.35, 12, modes::Edge::Clamped, 1.0));
  const aero::KernelTransform exact(k);
  std::vector<Eigen::MatrixXcd> refs;
  for (cd p : kPoints) refs.push_back(exact(p));
  double last_error = 1e300, last_bound = 1e300;
  for (int r : {2, 5, 10, 16}) {
    aero::CompressionOptions o;
    o.max_rank = r;
    const aero::CompressedTransform c(exact, o);
    ASSERT_EQ(c.rank(), r);
    double worst = 0, max_error = 0, max_bound = 0;
    for (std::size_t i = 0; i < std::size(kPoints); ++i) {
      const cd p = kPoints[i];
      Eigen::MatrixXcd q, dq;
      c.evaluate(p, q, &dq);
      const double err = (q - refs[i]).norm(), bound = c.error_bound(p);
      EXPECT_LE(err, bound + kExactRelError * refs[i].norm()) << "rank " << r << " p " << p;
      Eigen::MatrixXcd qe, dqe;
      exact.evaluate(p, qe, &dqe);
      EXPECT_LE((dq - dqe).norm(), c.derivative_error_bound(p) + kExactRelError * dqe.norm())
          << "rank " << r << " p " << p;
      worst = std::max(worst, err / bound);
      max_error = std::max(max_error, err);
      max_bound = std::max(max_bound, bound);
    }
    EXPECT_GE(worst, 1e-4) << "rank " << r << ": the bound is far above every error";
    EXPECT_LT(max_error, last_error) << "rank " << r;
    EXPECT_LT(max_bound, last_bound) << "rank " << r;
    last_error = max_error;
    last_bound = max_bound;
  }
}

// One compressed form per transform, whichever thread asks first.
TEST(CompressedTransform, BuiltOnceAndShared) {
  const aero::AdmittanceKernels k(spec(2.0, 4, modes::Edge::Pinned));
  const aero::KernelTransform exact(k);
  const aero::CompressedTransform* a = nullptr;
  const aero::CompressedTransform* b = nullptr;
  std::thread t1([&] { a = &exact.compressed(); });
  std::thread t2([&] { b = &exact.compressed(); });
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, &exact.compressed());
  aero::CompressionOptions bad;
  bad.tolerance = 0;
  EXPECT_THROW(aero::CompressedTransform(exact, bad), Error);
}

namespace taifun::aero {
// The evaluation with a given implementation of its products (CompressedTransform::Simd).
struct CompressedTransformTesting {
  using Simd = CompressedTransform::Simd;
  static bool available(Simd s) { return CompressedTransform::simd_available(s); }
  static void evaluate(const CompressedTransform& c, cd p, Eigen::MatrixXcd& Q,
                       Eigen::MatrixXcd* dQ, Simd s) {
    c.evaluate(p, Q, dQ, s);
  }
};
}  // namespace taifun::aero

// Q^ and dQ^/dp do not depend on the CPU: every implementation of the products this CPU has
// (portable std::fma, AVX2 + FMA, AVX-512F) gives the same bits, with and without dQ^/dp, at
// many p, for ranks and sizes that leave every kind of remainder (rows not a multiple of 8,
// register blocks not filled), and a transform built back from its stored form gives them too.
// On a CPU without AVX2 or AVX-512 only what it has is compared (the portable path is always).
TEST(CompressedTransform, EveryImplementationGivesTheSameBits) {
  using T = aero::CompressedTransformTesting;
  using Simd = T::Simd;
  ASSERT_TRUE(T::available(Simd::Portable));
  ASSERT_TRUE(T::available(Simd::Auto));
  std::vector<Simd> paths{Simd::Auto, Simd::Portable};
  for (Simd s : {Simd::Avx2, Simd::Avx512})
    if (T::available(s)) paths.push_back(s);
  std::vector<cd> points(std::begin(kPoints), std::end(kPoints));
  for (int i = 0; i < 40; ++i)  // -2 <= Re p <= 2, |Im p| up to 285
    points.push_back(cd(-2.0 + 0.1 * i, (i % 2 ? 1.0 : -1.0) * 7.3 * i));
  struct Case {
    aero::AdmittanceSpec s;
    int max_rank;
  };
  for (const Case& k :
       {Case{spec(1.35, 12, modes::Edge::Clamped, 1.0), 0},
        Case{spec(1.05, 8, modes::Edge::Pinned), 0}, Case{spec(2.0, 3, modes::Edge::Pinned), 0},
        Case{spec(1.35, 12, modes::Edge::Clamped, 1.0), 5},
        Case{spec(1.6, 6, modes::Edge::Pinned), 17}}) {
    const aero::AdmittanceKernels kernels(k.s);
    const aero::KernelTransform exact(kernels);
    aero::CompressionOptions o;
    o.max_rank = k.max_rank;
    const aero::CompressedTransform c(exact, o);
    const aero::CompressedTransform back(c.form());
    for (cd p : points) {
      Eigen::MatrixXcd q0, dq0;
      T::evaluate(c, p, q0, &dq0, Simd::Portable);
      ASSERT_TRUE(q0.allFinite() && dq0.allFinite()) << "p " << p;
      for (Simd s : paths) {
        for (const aero::CompressedTransform* t : {&c, &back}) {
          Eigen::MatrixXcd q, dq, qa;
          T::evaluate(*t, p, q, &dq, s);
          T::evaluate(*t, p, qa, nullptr, s);
          const auto same = [](const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
            return a.rows() == b.rows() && a.cols() == b.cols() &&
                   std::memcmp(a.data(), b.data(), sizeof(cd) * a.size()) == 0;
          };
          EXPECT_TRUE(same(q, q0))
              << "M " << k.s.mach << " rank " << c.rank() << " path " << static_cast<int>(s)
              << " p " << p << ": Q^ differs by " << (q - q0).norm();
          EXPECT_TRUE(same(dq, dq0))
              << "M " << k.s.mach << " rank " << c.rank() << " path " << static_cast<int>(s)
              << " p " << p << ": dQ^ differs by " << (dq - dq0).norm();
          EXPECT_TRUE(same(qa, q0))
              << "M " << k.s.mach << " rank " << c.rank() << " path " << static_cast<int>(s)
              << " p " << p << ": Q^ alone differs by " << (qa - q0).norm();
        }
      }
    }
  }
}
