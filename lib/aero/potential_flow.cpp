#include "aero/potential_flow.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace taifun::aero {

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

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class PotentialFlow final : public AeroModel {
 public:
  PotentialFlow(std::shared_ptr<const AdmittanceTable> t, const PotentialFlowOptions& o)
      : table_(std::move(t)), opt_(o), n_(table_->n_modes()) {}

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
    L_ = static_cast<std::size_t>(K_) * blk;
    G_.setZero(n_, static_cast<Eigen::Index>(L_));
    std::vector<double> H(n_ * n_), I(n_ * n_);
    const KernelInterpolation kind = opt_.interpolation;
    for (int k = 1; k <= K_; ++k) {
      table_kernels(*table_, k * ds_, kind, opt_.interpolation_nodes, H.data(), I.data());
      // Trapezoid in sigma: the end points carry zero kernel values, so every weight is ds.
      for (int j = 0; j < n_; ++j)
        for (int i = 0; i < n_; ++i) {
          G_(j, static_cast<Eigen::Index>(k - 1) * blk + i) = ds_ * H[j * n_ + i];
          G_(j, static_cast<Eigen::Index>(k - 1) * blk + n_ + i) = ds_ * I[j * n_ + i];
        }
    }
    // Ring buffer, written twice so that the newest-first window is always contiguous.
    buf_.assign(2 * L_ + blk, 0.0);
    head_ = 0;
    Ks_ = flow.lambda * table_->S;
    Cs_ = std::sqrt(flow.lambda * flow.mu) * table_->D;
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
    if (L_ > 0) {
      const Eigen::Map<const Eigen::VectorXd> window(buf_.data() + head_,
                                                     static_cast<Eigen::Index>(L_));
      mem_.noalias() = G_ * window;
      f.noalias() += flow_.lambda * mem_;
    }
  }

  void commit(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) override {
    if (L_ == 0) return;
    const std::size_t blk = 2 * static_cast<std::size_t>(n_);
    head_ = (head_ + L_ - blk) % L_;  // newest state goes in front of the window
    for (int i = 0; i < n_; ++i) {
      buf_[head_ + i] = buf_[head_ + L_ + i] = q(i);
      buf_[head_ + n_ + i] = buf_[head_ + L_ + n_ + i] = cs_ * qdot(i);
    }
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
  std::size_t L_ = 0, head_ = 0;
  RowMat G_;
  std::vector<double> buf_;
  Eigen::MatrixXd Ks_, Cs_;
  Eigen::VectorXd mem_;
};

}  // namespace

std::unique_ptr<AeroModel> make_potential(std::shared_ptr<const AdmittanceTable> table,
                                          const PotentialFlowOptions& options) {
  if (!table) throw Error(ErrorKind::Internal, "make_potential", "no admittance table");
  return std::make_unique<PotentialFlow>(std::move(table), options);
}

}  // namespace taifun::aero
