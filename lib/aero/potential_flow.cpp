#include "aero/potential_flow.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "aero/detail/convolution.hpp"
#include "core/error.hpp"

namespace taifun::aero {

std::string_view to_string(KernelInterpolation kind) {
  switch (kind) {
    case KernelInterpolation::Linear:
      return "linear";
    case KernelInterpolation::Lagrange:
      return "polynomic";
  }
  return "?";
}

double aerodynamic_step(double dtau, const FlowState& flow) {
  if (!(flow.mu > 0) || !(flow.lambda > 0))
    throw Error(
        ErrorKind::Input, "Density ratio",
        "potential flow needs Lambda > 0 and Density ratio > 0 (ds = dtau sqrt(lambda/mu))");
  return dtau * std::sqrt(flow.lambda / flow.mu);
}

void table_kernels(const AdmittanceTable& t, double s, KernelInterpolation kind, int nodes,
                   double* H, double* I) {
  const int n = t.n_modes(), nn = n * n;
  std::fill(H, H + nn, 0.0);
  std::fill(I, I + nn, 0.0);
  const double ds = t.spec.ds;
  const int last = t.n_steps();
  if (s <= 0 || s >= t.s_max || s > last * ds) return;
  const double x = s / ds;
  const int i0 = static_cast<int>(std::floor(x + 1e-9));
  if (std::abs(x - std::round(x)) < 1e-9) {  // on the grid
    const int i = static_cast<int>(std::round(x));
    std::copy_n(t.H.data() + static_cast<std::size_t>(i) * nn, nn, H);
    std::copy_n(t.I.data() + static_cast<std::size_t>(i) * nn, nn, I);
    return;
  }
  // Nodes around s: linear uses i0, i0+1; Lagrange `nodes` points centred on s.
  int m = kind == KernelInterpolation::Linear ? 2 : std::max(2, nodes);
  m = std::min(m, last + 1);
  int first = i0 - (m - 1) / 2;
  first = std::clamp(first, 0, last + 1 - m);
  for (int a = 0; a < m; ++a) {
    double w = 1.0;  // Lagrange basis at x, eq. (4.3)
    for (int b = 0; b < m; ++b)
      if (b != a) w *= (x - (first + b)) / static_cast<double>(a - b);
    const double* h = t.H.data() + static_cast<std::size_t>(first + a) * nn;
    const double* iv = t.I.data() + static_cast<std::size_t>(first + a) * nn;
    for (int k = 0; k < nn; ++k) {
      H[k] += w * h[k];
      I[k] += w * iv[k];
    }
  }
}

void kernel_slopes_at_zero(const AdmittanceSpec& spec, Eigen::MatrixXd& dH, Eigen::MatrixXd& dI) {
  const AdmittanceKernels k(spec);
  double first = k.s_max();
  for (double b : k.breakpoints())
    if (b > 0) first = std::min(first, b);
  // The step resolves the first breakpoint and the highest mode's wavelength (the kernels vary
  // on 1/(m pi)): truncation (e (nx + r ny) pi)^5 ~ 1e-14, rounding ~1e-10 relative.
  const double e = 2e-3 * std::min(first, 1.0 / (spec.modes_x + spec.aspect_ratio * spec.modes_y));
  // f'(0) = (-137 f0 + 300 f1 - 300 f2 + 200 f3 - 75 f4 + 12 f5) / (60 e) + O(e^5), f0 = 0.
  static constexpr double c[6] = {-137, 300, -300, 200, -75, 12};
  const int n = k.n_modes();
  dH.setZero(n, n);
  dI.setZero(n, n);
  Eigen::MatrixXd H, I;
  for (int j = 1; j <= 5; ++j) {
    k.evaluate(j * e, H, I);
    dH += (c[j] / (60 * e)) * H;
    dI += (c[j] / (60 * e)) * I;
  }
}

namespace {

class PotentialFlow final : public AeroModel {
 public:
  PotentialFlow(std::shared_ptr<const AdmittanceTable> t, const PotentialFlowOptions& o)
      : table_(std::move(t)), opt_(o), n_(table_->n_modes()) {
    if (opt_.end_correction) kernel_slopes_at_zero(table_->spec, dH0_, dI0_);
  }

  std::string name() const override { return "potential"; }

  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    if (std::abs(flow.mach - table_->spec.mach) > 1e-12 * flow.mach)
      throw Error(ErrorKind::Input, "Mach number",
                  "the admittance table was computed for another Mach number");
    flow_ = flow;
    ds_ = aerodynamic_step(opt_.dtau, flow);
    cs_ = std::sqrt(flow.mu / flow.lambda);  // q_s = cs_ * q_tau
    // Past states k = 1..K with s_k = k ds < s_max carry memory (H(0) = I(0) = 0).
    K_ = std::max(0, static_cast<int>(std::ceil(table_->s_max / ds_ - 1e-12)) - 1);
    const int blk = 2 * n_;
    MemoryConvolution::RowMat G(n_, static_cast<Eigen::Index>(K_) * blk);
    std::vector<double> H(n_ * n_), I(n_ * n_);
    const KernelInterpolation kind = opt_.interpolation;
    for (int k = 1; k <= K_; ++k) {
      table_kernels(*table_, k * ds_, kind, opt_.interpolation_nodes, H.data(), I.data());
      // Trapezoid in sigma: the end points carry zero kernel values, so every weight is ds.
      for (int j = 0; j < n_; ++j)
        for (int i = 0; i < n_; ++i) {
          G(j, static_cast<Eigen::Index>(k - 1) * blk + i) = ds_ * H[j * n_ + i];
          G(j, static_cast<Eigen::Index>(k - 1) * blk + n_ + i) = ds_ * I[j * n_ + i];
        }
    }
    const int block = opt_.convolution_block >= 0 ? opt_.convolution_block
                                                  : MemoryConvolution::preferred_block(n_, blk, K_);
    conv_ = std::make_unique<MemoryConvolution>(std::move(G), blk, block);
    x_.setZero(blk);
    Ks_ = flow.lambda * table_->S;
    Cs_ = std::sqrt(flow.lambda * flow.mu) * table_->D;
    if (opt_.end_correction) {
      // Euler-Maclaurin: int_0^S f = T - (ds^2/12) (f'(S) - f'(0)) + O(ds^4) for the sum T over
      // sigma = k ds of f(sigma) = H(sigma) q(s - sigma) + I(sigma) q_s(s - sigma); f'(S) = 0
      // (zero slope at s_max), f'(0) = H'(0) q + I'(0) q_s (H(0) = I(0) = 0): the missing
      // (ds^2/12) f'(0) acts on the current state, with q_s = cs_ q_tau.
      const double c = flow.lambda * ds_ * ds_ / 12.0;
      Ks_ += c * dH0_;
      Cs_ += (c * cs_) * dI0_;
    }
    mem_.setZero(n_);
  }

  void set_flow(const FlowState& flow) override {
    if (flow.mach != flow_.mach || flow.lambda != flow_.lambda || flow.mu != flow_.mu)
      throw Error(ErrorKind::Input, "Compute trajectory",
                  "time-variable flow with 'potential' aerodynamics is not available yet");
  }
  const FlowState& flow() const override { return flow_; }

  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             Eigen::VectorXd& f) override {
    f.noalias() = Ks_ * q;
    f.noalias() += Cs_ * qdot;
    if (K_ > 0) {
      conv_->evaluate(mem_.data());
      f.noalias() += flow_.lambda * mem_;
    }
  }

  void commit(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) override {
    if (K_ == 0) return;
    x_.head(n_) = q;
    x_.tail(n_) = cs_ * qdot;
    conv_->push(x_.data());
  }

  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Ks_;  // the instantaneous (piston-like) part; the memory is not a matrix
    Cs = Cs_;
  }

 private:
  std::shared_ptr<const AdmittanceTable> table_;
  PotentialFlowOptions opt_;
  int n_;
  FlowState flow_;
  double ds_ = 0, cs_ = 0;
  int K_ = 0;
  std::unique_ptr<MemoryConvolution> conv_;
  Eigen::MatrixXd Ks_, Cs_, dH0_, dI0_;
  Eigen::VectorXd mem_, x_;
};

}  // namespace

// dtau fixes the aerodynamic step (eq. 4.1); the Lagrange interpolation needs a node (one
// node is taken as the linear two, as the input's "Interpolation degree" >= 1 allows); the
// memory sum's partitions are those MemoryConvolution can split (powers of two >= 4).
void PotentialFlowOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (!(std::isfinite(dtau) && dtau > 0))
    bad("Delta tau", fmt::format("must be finite and > 0 (got {})", dtau));
  if (interpolation == KernelInterpolation::Lagrange && interpolation_nodes < 1)
    bad("Interpolation degree", fmt::format("must be >= 1 (got {})", interpolation_nodes));
  const int b = convolution_block;
  if (!(b == -1 || b == 0 || (b >= 4 && (b & (b - 1)) == 0)))
    bad("convolution_block",
        fmt::format("must be -1 (cost model), 0 (direct) or a power of two >= 4 (got {})", b));
}

std::unique_ptr<AeroModel> make_potential(std::shared_ptr<const AdmittanceTable> table,
                                          const PotentialFlowOptions& options) {
  options.validate();
  if (!table) throw Error(ErrorKind::Internal, "make_potential", "no admittance table");
  return std::make_unique<PotentialFlow>(std::move(table), options);
}

}  // namespace taifun::aero
