#pragma once
// Discrete causal convolution of a vector history with a matrix kernel, the memory sum of
// potential flow (docs/integration.md, "Fast memory convolution"):
//
//   out = sum_{k=1..K} G_k x_{m-k}      (x_{m-1} the newest of the m pushed vectors)
//
// G_k are n_out x width matrices (the trapezoid weights ds H(k ds), ds I(k ds) side by side).
// Two evaluations with the same result to rounding:
// * direct: one contiguous (n_out x K width) product per evaluation, O(K) per step;
// * partitioned FFT (uniformly partitioned overlap-save, zero latency): the taps 1..B-1 are
//   summed directly every step; taps B..K are cut into partitions of B taps whose spectra
//   (FFT size 2B) multiply those of the past input blocks in a frequency-domain delay line,
//   once per B steps, O(K/B + B + log B) per step. Exact up to FFT rounding (~1e-15 of the
//   terms), not an approximation of the kernel.
// No allocation after construction (Eigen's kissfft plans are made in the constructor).
#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <vector>

namespace taifun::aero {

class MemoryConvolution {
 public:
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // weights: n_out x (K * width), block k-1 (columns (k-1)*width ..) is G_k.
  // block: 0 = direct; otherwise the partition length B (a power of two >= 4), used only when
  // K >= 2B (shorter kernels are summed directly).
  MemoryConvolution(RowMat weights, int width, int block);
  ~MemoryConvolution();
  MemoryConvolution(const MemoryConvolution&) = delete;
  MemoryConvolution& operator=(const MemoryConvolution&) = delete;

  int taps() const { return K_; }
  int block() const { return B_; }  // 0 when direct
  // Forget the history (all past states zero).
  void reset();
  // Append the newest state (width values).
  void push(const double* x);
  // out (n_out values) = sum_k G_k x_{m-k} for the states pushed so far.
  void evaluate(double* out) const;

  // The partition length the measured cost model prefers for this size (0 = direct).
  static int preferred_block(int n_out, int width, int K);

 private:
  void block_complete();

  int n_ = 0, W_ = 0, K_ = 0, B_ = 0;
  RowMat G_;  // direct: all taps; FFT: taps 1..B-1
  std::size_t L_ = 0, head_ = 0;
  std::vector<double> ring_;  // newest-first window of the taps summed directly, doubled
  // FFT part.
  struct Fft;
  std::unique_ptr<Fft> fft_;
};

}  // namespace taifun::aero
