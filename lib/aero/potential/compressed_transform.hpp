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

struct CompressionOptions {
  // Discarded part relative to the kernels' norm ||(H, I)||_L2 (all entries), for each of the
  // two truncations (Legendre degree, rank).
  double tolerance = 1e-11;
  int max_rank = 0;  // > 0: at most this rank whatever the tolerance (tests of the bound)
};

class CompressedTransform {
 public:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  explicit CompressedTransform(const KernelTransform& exact, const CompressionOptions& o = {});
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
  int n_ = 0;
  double s_max_ = 0, norm_ = 0, eps_h_ = 0, eps_i_ = 0;
  Eigen::MatrixXd S_, D_;
  std::vector<Piece> pieces_;
  RowMatrix US_;  // 2 n^2 x r: U_r Sigma_r, rows = H entries (row-major), then I entries
  RowMatrix W_;   // r x sum_b D_b: V_r^T
};

// J_m(z) = int_{-1}^{1} P_m(x) e^{-zx} dx for m = 0..D (D + 1 values into J).
void legendre_exp_moments(std::complex<double> z, int D, std::complex<double>* J);

}  // namespace taifun::aero
