#include "structure/detail/banded_cholesky.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace taifun::structure {

BandedCholesky::BandedCholesky(int n, int p, const std::function<double(int, int)>& entry)
    : n_(n), p_(std::clamp(p, 0, std::max(0, n - 1))) {
  const std::size_t w = static_cast<std::size_t>(p_) + 1;
  lower_.assign(static_cast<std::size_t>(n_) * w, 0.0);
  upper_.assign(static_cast<std::size_t>(n_) * w, 0.0);
  inv_diag_.assign(static_cast<std::size_t>(n_), 0.0);
  // L(i, j) for i - p <= j <= i at lower_[i w + (j - i + p)].
  auto L = [&](int i, int j) -> double& { return lower_[i * w + (j - i + p_)]; };
  std::vector<double> diag(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    const int lo = std::max(0, i - p_);
    for (int j = lo; j <= i; ++j) {
      // L(i, j) = (A(i, j) - sum_k L(i, k) L(j, k)) / L(j, j), k over both rows' bands.
      double s = entry(i, j);
      for (int k = std::max(lo, j - p_); k < j; ++k) s -= L(i, k) * L(j, k);
      if (j < i) {
        L(i, j) = s * inv_diag_[static_cast<std::size_t>(j)];
      } else {
        if (!(s > 0.0))
          throw Error(ErrorKind::Numeric, "BandedCholesky",
                      fmt::format("pivot {} of {} is {} (the matrix is not positive definite)", i,
                                  n_, s));
        diag[static_cast<std::size_t>(i)] = std::sqrt(s);
        L(i, i) = diag[static_cast<std::size_t>(i)];
        inv_diag_[static_cast<std::size_t>(i)] = 1.0 / diag[static_cast<std::size_t>(i)];
      }
    }
  }
  // Row i of L^T: L(i + t, i) at upper_[i w + t], t = 1..p.
  for (int i = 0; i < n_; ++i)
    for (int t = 1; t <= p_ && i + t < n_; ++t) upper_[i * w + t] = L(i + t, i);
}

void BandedCholesky::solve(double* x) const {
  const std::size_t w = static_cast<std::size_t>(p_) + 1;
  // L y = x: column sweeps, x(i+1 .. i+p) -= L(i+1 .. i+p, i) y_i (contiguous in upper_).
  for (int i = 0; i < n_; ++i) {
    const double yi = x[i] * inv_diag_[static_cast<std::size_t>(i)];
    x[i] = yi;
    const double* __restrict col = &upper_[i * w];
    const int m = std::min(p_, n_ - 1 - i);
    double* __restrict xs = x + i;
    for (int t = 1; t <= m; ++t) xs[t] -= col[t] * yi;
  }
  // L^T x = y: x(i-p .. i-1) -= L(i, i-p .. i-1) x_i (contiguous in lower_).
  for (int i = n_ - 1; i >= 0; --i) {
    const double xi = x[i] * inv_diag_[static_cast<std::size_t>(i)];
    x[i] = xi;
    const int lo = std::max(0, i - p_);
    const double* __restrict row = &lower_[i * w + (lo - i + p_)];
    double* __restrict xs = x + lo;
    for (int k = 0; k < i - lo; ++k) xs[k] -= row[k] * xi;
  }
}

}  // namespace taifun::structure
