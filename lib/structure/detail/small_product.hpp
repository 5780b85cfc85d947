#pragma once
// C = beta C + alpha A B for the small column-major matrices of the grid evaluation
// (membrane_grid.cpp), a few to a few tens of rows: Eigen's blocked product spends more on
// packing and edge tiles than on arithmetic there (measured with callgrind at 6 x 3 modes: ~5
// instructions per multiply-add against ~2 here). The rows of A and C run in the innermost,
// vectorized loop, over up to four columns of A at a time, so that C is read and written once
// per four multiply-adds (and, for beta = 0, the first pass writes C without reading it).
namespace taifun::structure::detail {

// A: m x k (leading dimension lda), B: k x n (ldb), C: m x n (ldc); beta is 0 or 1.
inline void small_product(int m, int n, int k, double alpha, const double* __restrict A, int lda,
                          const double* __restrict B, int ldb, double beta, double* __restrict C,
                          int ldc) {
  for (int j = 0; j < n; ++j) {
    double* __restrict c = C + static_cast<long>(j) * ldc;
    const double* b = B + static_cast<long>(j) * ldb;
    bool first = beta == 0.0;
    if (k == 0 && first)
      for (int i = 0; i < m; ++i) c[i] = 0.0;
    for (int l = 0; l < k; l += 4) {
      const int w = k - l < 4 ? k - l : 4;
      const double* __restrict a0 = A + static_cast<long>(l) * lda;
      // (columns past the w-th are not read: alias the first so no pointer leaves A)
      const double* __restrict a1 = w > 1 ? a0 + lda : a0;
      const double* __restrict a2 = w > 2 ? a1 + lda : a0;
      const double* __restrict a3 = w > 3 ? a2 + lda : a0;
      const double b0 = alpha * b[l], b1 = w > 1 ? alpha * b[l + 1] : 0.0,
                   b2 = w > 2 ? alpha * b[l + 2] : 0.0, b3 = w > 3 ? alpha * b[l + 3] : 0.0;
      switch (w + (first ? 4 : 0)) {
        case 1:
          for (int i = 0; i < m; ++i) c[i] += a0[i] * b0;
          break;
        case 2:
          for (int i = 0; i < m; ++i) c[i] += a0[i] * b0 + a1[i] * b1;
          break;
        case 3:
          for (int i = 0; i < m; ++i) c[i] += (a0[i] * b0 + a1[i] * b1) + a2[i] * b2;
          break;
        case 4:
          for (int i = 0; i < m; ++i) c[i] += (a0[i] * b0 + a1[i] * b1) + (a2[i] * b2 + a3[i] * b3);
          break;
        case 5:
          for (int i = 0; i < m; ++i) c[i] = a0[i] * b0;
          break;
        case 6:
          for (int i = 0; i < m; ++i) c[i] = a0[i] * b0 + a1[i] * b1;
          break;
        case 7:
          for (int i = 0; i < m; ++i) c[i] = (a0[i] * b0 + a1[i] * b1) + a2[i] * b2;
          break;
        default:
          for (int i = 0; i < m; ++i) c[i] = (a0[i] * b0 + a1[i] * b1) + (a2[i] * b2 + a3[i] * b3);
          break;
      }
      first = false;
    }
  }
}

}  // namespace taifun::structure::detail
