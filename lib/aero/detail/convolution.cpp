#include "aero/detail/convolution.hpp"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/FFT>

#include "core/error.hpp"

namespace taifun::aero {

// Uniformly partitioned overlap-save. Inputs are grouped in blocks of B (block b holds the
// states pushed b B .. b B + B - 1); outputs likewise (output t needs the states < t). For
// output block c, partition p >= 1 (taps p B .. p B + B - 1) needs the input blocks c-p-1 and
// c-p only, all complete when output block c starts: with X_b the spectrum (size 2B) of the
// window [block b-1, block b] and Gp that of the zero-padded partition, the last B samples of
// IFFT(sum_p Gp X_{c-p}) are the partitions' contributions to the B outputs of block c.
// Per frequency bin b the sum over partitions is one real matrix-vector product pair:
//   Re Y_b = C_b u_b,  Im Y_b = C_b v_b,  C_b = [Re G_1b | Im G_1b | .. | Re G_Pb | Im G_Pb],
//   u_b = [Re X_{c-1,b}; -Im X_{c-1,b}; ..],  v_b = [Im X_{c-1,b}; Re X_{c-1,b}; ..]
// (n x 2PW, newest block first), with u_b, v_b in doubled rings so that the window is always
// contiguous: the vectorized GEMV of Eigen, about twice as fast as a loop over split complex
// arrays (measured).
struct MemoryConvolution::Fft {
  int B = 0, F = 0, nb = 0, P = 0;  // block, FFT size 2B, bins B+1, partitions 1..P
  std::size_t Lr = 0, head = 0;     // ring length per bin (P slots of 2W), newest slot
  Eigen::FFT<double> fft;
  std::vector<RowMat> C;                   // [bin]: n x 2PW, scaled by 1/F
  std::vector<double> uv;                  // [bin][u ring (2 Lr) | v ring (2 Lr)]
  std::vector<double> window;              // [i][2B]: the last two input blocks, time order
  std::vector<double> yr, yi;              // [bin][j]
  std::vector<std::complex<double>> cbuf;  // one spectrum (nb)
  std::vector<double> tbuf;                // one time signal (F)
  std::vector<double> out;                 // [r][j]: FFT part of the current output block
  int r = 0;
};

MemoryConvolution::MemoryConvolution(RowMat weights, int width, int block)
    : n_(static_cast<int>(weights.rows())), W_(width) {
  if (width <= 0 || weights.cols() % width != 0)
    throw Error(ErrorKind::Internal, "MemoryConvolution", "weights are not K blocks of width");
  K_ = static_cast<int>(weights.cols() / width);
  if (block != 0 && (block < 4 || (block & (block - 1)) != 0))
    throw Error(ErrorKind::Internal, "MemoryConvolution", "block must be a power of two >= 4");
  B_ = block != 0 && K_ >= 2 * block ? block : 0;
  if (B_ == 0) {
    G_ = std::move(weights);
    L_ = static_cast<std::size_t>(K_) * W_;
    ring_.assign(2 * L_ + W_, 0.0);
    return;
  }
  const int B = B_;
  G_ = weights.leftCols(static_cast<Eigen::Index>(B - 1) * W_);
  L_ = static_cast<std::size_t>(B - 1) * W_;
  ring_.assign(2 * L_ + W_, 0.0);
  fft_ = std::make_unique<Fft>();
  Fft& f = *fft_;
  f.B = B;
  f.F = 2 * B;
  f.nb = B + 1;
  f.P = K_ / B;
  f.fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  f.fft.SetFlag(Eigen::FFT<double>::Unscaled);
  const std::size_t nb = static_cast<std::size_t>(f.nb), n = n_, w = W_;
  f.Lr = static_cast<std::size_t>(f.P) * 2 * w;
  f.C.assign(nb, RowMat::Zero(n_, static_cast<Eigen::Index>(f.Lr)));
  f.uv.assign(nb * 4 * f.Lr, 0.0);
  f.window.assign(w * f.F, 0.0);
  f.yr.assign(n * nb, 0.0);
  f.yi.assign(n * nb, 0.0);
  f.cbuf.assign(nb, {});
  f.tbuf.assign(static_cast<std::size_t>(f.F), 0.0);
  f.out.assign(static_cast<std::size_t>(B) * n, 0.0);
  const double scale = 1.0 / f.F;  // the unscaled inverse transform gains F
  for (int p = 1; p <= f.P; ++p)
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < W_; ++i) {
        std::fill(f.tbuf.begin(), f.tbuf.end(), 0.0);
        for (int kk = 0; kk < B; ++kk) {
          const int k = p * B + kk;  // tap k is G_k, block k-1 of the weights
          if (k > K_) break;
          f.tbuf[static_cast<std::size_t>(kk)] =
              scale * weights(j, static_cast<Eigen::Index>(k - 1) * W_ + i);
        }
        f.fft.fwd(f.cbuf.data(), f.tbuf.data(), f.F);
        const Eigen::Index c = static_cast<Eigen::Index>(p - 1) * 2 * W_ + i;
        for (std::size_t b = 0; b < nb; ++b) {
          f.C[b](j, c) = f.cbuf[b].real();
          f.C[b](j, c + W_) = f.cbuf[b].imag();
        }
      }
  f.fft.inv(f.tbuf.data(), f.cbuf.data(), f.F);  // the inverse plan and buffers exist now
  reset();
}

MemoryConvolution::~MemoryConvolution() = default;

void MemoryConvolution::reset() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  head_ = 0;
  if (fft_) {
    Fft& f = *fft_;
    std::fill(f.uv.begin(), f.uv.end(), 0.0);
    std::fill(f.window.begin(), f.window.end(), 0.0);
    std::fill(f.out.begin(), f.out.end(), 0.0);
    f.head = 0;
    f.r = 0;
  }
}

void MemoryConvolution::push(const double* x) {
  if (L_ > 0) {
    head_ = (head_ + L_ - W_) % L_;  // newest state goes in front of the window
    std::copy_n(x, W_, ring_.data() + head_);
    std::copy_n(x, W_, ring_.data() + head_ + L_);
  }
  if (!fft_) return;
  Fft& f = *fft_;
  for (int i = 0; i < W_; ++i) f.window[static_cast<std::size_t>(i) * f.F + f.B + f.r] = x[i];
  if (++f.r == f.B) block_complete();
}

void MemoryConvolution::block_complete() {
  Fft& f = *fft_;
  const std::size_t nb = static_cast<std::size_t>(f.nb), w = W_, Lr = f.Lr;
  // Spectrum of the window [previous block, completed block] into the newest slot of every
  // bin's rings (both copies).
  f.head = (f.head + Lr - 2 * w) % Lr;
  for (std::size_t i = 0; i < w; ++i) {
    double* win = f.window.data() + i * f.F;
    f.fft.fwd(f.cbuf.data(), win, f.F);
    for (std::size_t b = 0; b < nb; ++b) {
      const double re = f.cbuf[b].real(), im = f.cbuf[b].imag();
      double* u = f.uv.data() + b * 4 * Lr + f.head;
      double* v = u + 2 * Lr;
      u[i] = u[i + Lr] = re;
      u[w + i] = u[w + i + Lr] = -im;
      v[i] = v[i + Lr] = im;
      v[w + i] = v[w + i + Lr] = re;
    }
    std::copy_n(win + f.B, f.B, win);  // the completed block becomes the previous one
  }
  // Y_b = sum_p G_pb X_{c-p,b}: partition p meets the slot p - 1 behind the newest.
  const Eigen::Index len = static_cast<Eigen::Index>(Lr);
  for (std::size_t b = 0; b < nb; ++b) {
    const double* u = f.uv.data() + b * 4 * Lr + f.head;
    Eigen::Map<Eigen::VectorXd>(f.yr.data() + b * n_, n_).noalias() =
        f.C[b] * Eigen::Map<const Eigen::VectorXd>(u, len);
    Eigen::Map<Eigen::VectorXd>(f.yi.data() + b * n_, n_).noalias() =
        f.C[b] * Eigen::Map<const Eigen::VectorXd>(u + 2 * Lr, len);
  }
  for (int j = 0; j < n_; ++j) {
    for (std::size_t b = 0; b < nb; ++b) f.cbuf[b] = {f.yr[b * n_ + j], f.yi[b * n_ + j]};
    f.fft.inv(f.tbuf.data(), f.cbuf.data(), f.F);
    for (int r = 0; r < f.B; ++r)
      f.out[static_cast<std::size_t>(r) * n_ + j] = f.tbuf[static_cast<std::size_t>(f.B + r)];
  }
  f.r = 0;
}

void MemoryConvolution::evaluate(double* out) const {
  Eigen::Map<Eigen::VectorXd> o(out, n_);
  if (L_ > 0) {
    const Eigen::Map<const Eigen::VectorXd> window(ring_.data() + head_,
                                                   static_cast<Eigen::Index>(L_));
    o.noalias() = G_ * window;
  } else {
    o.setZero();
  }
  if (fft_)
    o += Eigen::Map<const Eigen::VectorXd>(
        fft_->out.data() + static_cast<std::size_t>(fft_->r) * n_, n_);
}

int MemoryConvolution::preferred_block(int n_out, int width, int K) {
  // Cost per step in units of one direct multiply-add (0.11-0.13 ns on the shared 2-core
  // machine), fitted to BM_Convolution of bench/marching_bench.cpp (n = 4, 12; K = 16 .. 3000;
  // B = 8 .. 128; the choice is the measured fastest or within ~15 % of it):
  //   direct  n W K
  //   FFT     n W (B - 1)                          taps 1..B-1 summed directly
  //         + c_mac n W (K/B) (B + 1) / B          the per-bin products (complex, 2 GEMVs)
  //         + c_fft (W + n) F log2 F / B           transforms of the window and the outputs
  //         + c_0                                  per-step overhead of the block machinery
  constexpr double c_mac = 7.0, c_fft = 2.0, c_0 = 1000.0;
  const double nw = static_cast<double>(n_out) * width;
  double best = nw * K;
  int choice = 0;
  for (int B = 8; 2 * B <= K; B *= 2) {
    const double F = 2.0 * B;
    const double cost = nw * (B - 1) + c_mac * nw * (K / B) * (B + 1.0) / B +
                        c_fft * (width + n_out) * F * std::log2(F) / B + c_0;
    if (cost < best) best = cost, choice = B;
  }
  return choice;
}

}  // namespace taifun::aero
