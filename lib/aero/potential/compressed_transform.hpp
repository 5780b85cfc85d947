#pragma once
// A compressed form of the kernels' Laplace transform (aero::KernelTransform) for the p-method,
// which needs Q^(p) and dQ^/dp at thousands of p (docs/boundary.md, "The compressed
// transform"). The exact form reads the whole kernel table at the Gauss nodes per p (2 n^2
// entries x 960..2228 nodes, memory-bound, 0.3-0.7 ms); this one costs a few microseconds,
// whatever |Im p|:
//
//  1. Legendre form in s: on each piece b = [a_b, a_b + 2 h_b] between the kernels'
//     non-analytic points, every kernel entry g (the n^2 entries of H, then those of I) is
//     expanded in the L2-orthonormal Legendre functions phi_m(s) = sqrt((2m+1)/(2h_b)) P_m(x),
//     s = a_b + h_b (1 + x), the coefficients a_m = int g phi_m ds taken from the kernel values
//     at the Gauss nodes of KernelTransform's rules (a discrete Legendre transform, exact for
//     degree < nodes). The kernels are smooth on the pieces: the coefficients fall to 1e-12
//     of the largest within 40-100 terms (algebraically near s_max and the side-edge point,
//     about m^-7.5; 2-D panels at s_max about m^-3.3). A piece whose last eighth of
//     coefficients is above the tolerance is taken from the next, finer rule while that cuts it
//     100-fold (unresolved oscillation), not at an algebraic singularity; its degree D_b is the
//     smallest whose discarded tail is below the tolerance.
//  2. Low rank: the coefficient matrix C (2 n^2 x sum_b D_b) is truncated by its SVD,
//     C ~ U_r Sigma_r V_r^T. The 2 n^2 kernels span few functions of s: r = 18-26 keeps
//     1e-11 of ||C|| for 6-12 modes (2 n^2 = 72 .. 288; appendix D: 288 x 181, r = 26).
//  3. Exact moments in p: int phi_m e^{-ps} ds = c_m h e^{-p mid} J_m(p h), with
//     J_m(z) = int_{-1}^{1} P_m(x) e^{-zx} dx = 2 (-1)^m i_m(z) (modified spherical Bessel
//     functions), from the three-term recurrence J_{m+1} = J_{m-1} + (2m+1)/z J_m (forward where
//     m <= |z|/2, else Miller's backward recurrence normalized by J_0 = 2 sinh z / z or
//     J_1 = -2 (z cosh z - sinh z) / z^2). No quadrature in p, so no rule has to resolve
//     e^{-i Im(p) s}: the cost does not grow with |Im p| (Filon's idea).
//  Q^(p) = S + p D + U_r Sigma_r V_r^T nu(p) (the H rows) + p (the I rows); dQ^/dp with the
//  moments of -s phi_m (x P_m = ((m+1) P_{m+1} + m P_{m-1}) / (2m+1)).
//
// Error bound (Frobenius norm, every complex p): with eps_H, eps_I the discarded parts of the
// H and I rows (the singular values beyond r as the exact norm of C_H - (U Sigma V^T)_H, plus
// the discarded Legendre tails plus the last eighth of every piece's coefficients as the
// estimate of what the rule did not resolve),
//   ||Q^_c(p) - Q^(p)||_F <= (eps_H + |p| eps_I) ||e^{-ps}||,
//   ||dQ^_c(p) - dQ^(p)||_F <= (s_max (eps_H + |p| eps_I) + eps_I) ||e^{-ps}||,
//   ||e^{-ps}||^2 = int_0^{s_max} e^{-2 Re(p) s} ds,
// by Cauchy-Schwarz on each discarded function (Bessel's inequality for the moments): the
// discarded singular values bound the error of every transform with Re p >= p_min by their
// norm times ||e^{-ps}|| at p_min. Q^ here is the transform of the kernels as resolved by the
// Gauss rules, i.e. what KernelTransform computes where its rule resolves e^{-ps}
// (tests/aero_compressed_transform_test.cpp checks both, and the bound with r forced small).
// The bound grows like e^{|Re p| s_max} for Re p < 0: stability/potential.cpp uses this form
// only where the bound is below 1e-8 |Q^| and the exact node sum elsewhere.
#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace taifun::aero {

class KernelTransform;

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Version of the compression algorithm (this file's .cpp): part of the key of a stored
// compressed form (io/transform_file.hpp); bump it whenever a change can alter a stored form,
// so that forms of the old algorithm are never served again.
inline constexpr int kCompressionAlgorithmVersion = 1;

// The two tolerances of KernelTransform's compressed forms: the coarse form serves every p
// where its bound allows; where it does not (strongly damped roots, Re p < 0, where the bound
// grows like e^{|Re p| s_max}), the fine form, 100 x tighter, before the exact node sum.
inline constexpr double kCoarseTolerance = 1e-11;
inline constexpr double kFineTolerance = 1e-13;

// Everything a CompressedTransform holds, for storing it (io/transform_file.hpp) and building
// it back bit for bit.
struct CompressedForm {
  int n_modes = 0;
  double tolerance = 0;  // the CompressionOptions it was built with
  int max_rank = 0;
  double s_max = 0;        // memory length
  double kernel_norm = 0;  // ||(H, I)||_L2
  double eps_h = 0, eps_i = 0;
  Eigen::MatrixXd S, D;  // n x n piston-theory matrices
  // The pieces [mid - half, mid + half] between the kernels' non-analytic points, in order,
  // and the Legendre degree D_b kept on each (coefficients m = 0 .. D_b - 1).
  std::vector<double> piece_mid, piece_half;
  std::vector<int> piece_degree;
  RowMatrixXd US;  // 2 n^2 x r: U_r Sigma_r
  RowMatrixXd W;   // r x sum_b D_b: V_r^T
};

struct CompressionOptions {
  // Discarded part relative to the kernels' norm ||(H, I)||_L2 (all entries), for each of the
  // two truncations (Legendre degree, rank).
  double tolerance = kCoarseTolerance;
  int max_rank = 0;       // > 0: at most this rank whatever the tolerance (tests of the bound)
  void validate() const;  // Error(Input) naming the field: tolerance > 0, max_rank >= 0
};

class CompressedTransform {
 public:
  using RowMatrix = RowMatrixXd;
  explicit CompressedTransform(const KernelTransform& exact, const CompressionOptions& o = {});
  // From a stored form, checked for consistency (sizes, degrees, finite values; Error(Input,
  // "compressed transform", what is wrong)): evaluates bit-identically to the transform whose
  // form() it was.
  explicit CompressedTransform(const CompressedForm& form);
  CompressedForm form() const;
  double tolerance() const { return tolerance_; }
  int n_modes() const { return n_; }
  int rank() const { return static_cast<int>(US_.cols()); }
  int coefficients() const { return static_cast<int>(W_.cols()); }  // sum_b D_b
  // Q^(p), and dQ^/dp when dQ is not null. Thread-safe (no shared mutable state).
  void evaluate(std::complex<double> p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ) const;
  Eigen::MatrixXcd operator()(std::complex<double> p) const;
  // The bounds above at p (Frobenius norm of the error of Q^ and of dQ^/dp).
  double error_bound(std::complex<double> p) const;
  double derivative_error_bound(std::complex<double> p) const;
  double kernel_norm() const { return norm_; }  // ||(H, I)||_L2
  double eps_h() const { return eps_h_; }
  double eps_i() const { return eps_i_; }

 private:
  struct Piece {
    double mid = 0, half = 0;
    int degree = 0;            // D_b: coefficients m = 0 .. D_b - 1
    int offset = 0;            // first column of the piece in W_
    std::vector<double> norm;  // c_m = sqrt((2m+1)/(2h))
  };
  double exp_norm(std::complex<double> p) const;  // ||e^{-ps}||_L2(0, s_max)
  // The evaluation's two products (T = W N, Y = US T: compressed_transform.cpp, `Product`)
  // have one arithmetic, every output entry one chain of fused multiply-adds in a fixed order,
  // and several implementations giving the same bits: Portable (std::fma), Avx2 (AVX2 + FMA),
  // Avx512 (AVX-512F; also the fill of N, 8 moments at a time, the same bits). Auto: the fastest
  // the CPU has, or the one the environment variable TAIFUN_SIMD = portable | avx2 | avx512 names
  // (read once; Error(Input) for another value or one the CPU lacks).
  enum class Simd { Auto = 0, Portable = 1, Avx2 = 2, Avx512 = 3 };
  static bool simd_available(Simd s);
  void evaluate(std::complex<double> p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ, Simd s) const;
  // Tests force each implementation (tests/aero_compressed_transform_test.cpp).
  friend struct CompressedTransformTesting;
  void pack();  // W_, US_ -> Wc_, USc_ (both constructors)
  int n_ = 0;
  double tolerance_ = 0;
  int max_rank_ = 0;
  double s_max_ = 0, norm_ = 0, eps_h_ = 0, eps_i_ = 0;
  Eigen::MatrixXd S_, D_;
  std::vector<Piece> pieces_;
  RowMatrix US_;  // 2 n^2 x r: U_r Sigma_r, rows = H entries (row-major), then I entries
  RowMatrix W_;   // r x sum_b D_b: V_r^T
  // Column-major copies of W_ and US_ for the products, every column padded with zeros to a
  // multiple of 8 rows (rows_w_, rows_us_) and 64-byte aligned: one column is whole SIMD
  // registers.
  struct alignas(64) Pack {
    double v[8];
  };
  std::vector<Pack> Wc_, USc_;
  Eigen::Index rows_w_ = 0, rows_us_ = 0;
};

// J_m(z) = int_{-1}^{1} P_m(x) e^{-zx} dx for m = 0..D (D + 1 values into J).
void legendre_exp_moments(std::complex<double> z, int D, std::complex<double>* J);

}  // namespace taifun::aero
