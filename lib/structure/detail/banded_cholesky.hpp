#pragma once
// Cholesky factorization A = L L^T of a symmetric positive definite band matrix (half
// bandwidth p: A(i, j) = 0 for |i - j| > p) and solves with it: O(n p^2) to factor, 2 n p
// multiply-adds per solve, 2 (p + 1) n values stored (the rows of L and of L^T, so that both
// substitutions run along contiguous memory). p = n - 1 is the dense case.
#include <cstddef>
#include <functional>
#include <vector>

namespace taifun::structure {

class BandedCholesky {
 public:
  BandedCholesky() = default;
  // Factors the matrix whose lower band entries are entry(i, j), 0 <= i - j <= p. Throws
  // Error(Numeric) when a pivot is not positive (the matrix is not positive definite).
  BandedCholesky(int n, int p, const std::function<double(int, int)>& entry);

  int size() const { return n_; }
  int bandwidth() const { return p_; }
  // x = A^-1 x in place (x: n values).
  void solve(double* x) const;
  std::size_t bytes() const {
    return sizeof(double) * (lower_.size() + upper_.size() + inv_diag_.size());
  }

 private:
  int n_ = 0, p_ = 0;
  std::vector<double> lower_;     // row i of L: L(i, i-p .. i-1) at i (p + 1) .. (entries before
                                  // column 0 unused)
  std::vector<double> upper_;     // row i of L^T: L(i+1 .. i+p, i) at i (p + 1) ..
  std::vector<double> inv_diag_;  // 1 / L(i, i)
};

}  // namespace taifun::structure
