#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "aero/aero_model.hpp"
#include "aero/flow_direction.hpp"
#include "core/error.hpp"
#include "modes/beam_functions.hpp"
#include "structure/modal_system.hpp"

namespace taifun::aero {

std::string_view to_string(PistonTheory theory) {
  switch (theory) {
    case PistonTheory::Classical:
      return "classical";
    case PistonTheory::Supersonic:
      return "supersonic";
    case PistonTheory::ThirdOrder:
      return "third-order";
  }
  return "?";
}

namespace {

class NoAero final : public AeroModel {
 public:
  explicit NoAero(int n) : n_(n) {}
  std::string name() const override { return "none"; }
  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    flow_ = flow;
  }
  void set_flow(const FlowState& flow) override { flow_ = flow; }
  const FlowState& flow() const override { return flow_; }
  void force(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& f) override {
    f.setZero(n_);
  }
  void commit(double, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}
  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Eigen::MatrixXd::Zero(n_, n_);
    Cs = Eigen::MatrixXd::Zero(n_, n_);
  }

 private:
  int n_;
  FlowState flow_;
};

class Piston final : public AeroModel {
 public:
  // The operators of the panel's modal basis: S = int psi_j (cos L dpsi_k/dxi + r sin L
  // dpsi_k/deta) along the flow (eq. Y2 of docs/piston.md; dpsi_k/dxi at L = 0),
  // D = int psi_j psi_k.
  Piston(const modes::Basis& basis, const PistonOptions& o) : opt_(o) {
    structure::PanelOperators ops = structure::panel_operators(basis);
    S_ = flow_slope(ops.slope, ops.slope_eta, basis.aspect_ratio, o.flow_angle);
    D_ = std::move(ops.gram);
    if (opt_.theory == PistonTheory::ThirdOrder) build_quadrature(basis);
  }
  std::string name() const override { return "piston"; }
  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    set_flow(flow);
  }
  void set_flow(const FlowState& flow) override {
    flow_ = flow;
    piston_coefficients(opt_, flow, ks_, cs_);
    Ks_ = ks_ * S_;
    Cs_ = cs_ * D_;
    if (opt_.theory == PistonTheory::ThirdOrder) {
      // V = W_L + c W_tau (W_L = cos L W_xi + r sin L W_eta, eq. Y3) with c = cs/ks = sqrt(mu/lambda) (0 at lambda = 0: no load then).
      c_ = flow.lambda > 0 ? std::sqrt(flow.mu / flow.lambda) : 0.0;
      const double eps = opt_.thickness_ratio, m = flow.mach, g1 = opt_.gamma + 1.0;
      a2_ = ks_ * g1 / 4.0 * m * eps;
      a3_ = ks_ * g1 / 12.0 * m * m * eps * eps;
    }
  }
  const FlowState& flow() const override { return flow_; }
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             Eigen::VectorXd& f) override {
    f.noalias() = Ks_ * q;
    f.noalias() += Cs_ * qdot;
    if (opt_.theory != PistonTheory::ThirdOrder || ks_ == 0.0) return;
    // The nonlinear rest, lambda/M int psi_j (a2 V^2 + a3 V^3), by the quadrature rule.
    V_.noalias() = Phix_ * q;
    V_.noalias() += c_ * (Phi_ * qdot);
    for (Eigen::Index i = 0; i < V_.size(); ++i) {
      const double v = V_(i);
      V_(i) = w_(i) * v * v * (a2_ + a3_ * v);
    }
    f.noalias() += Phi_.transpose() * V_;
  }
  void commit(double, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}
  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Ks_;
    Cs = Cs_;
  }

 private:
  // psi_k and its derivative along the flow, cos L psi_k,xi + r sin L psi_k,eta (eq. Y3), at a
  // tensor Gauss rule exact for the cubic's products of four functions (modes::rule_for),
  // weights w.
  void build_quadrature(const modes::Basis& basis) {
    const FlowDirection dir = flow_direction(opt_.flow_angle);
    const double along_eta = basis.aspect_ratio * dir.s;
    const int mx = basis.modes_x, my = basis.modes_y;
    const modes::Family fx = modes::family_x(basis);
    const modes::Family fy = modes::family_y(basis);
    // A product of four functions of index <= m has wave numbers up to 4 (m + 1) pi (clamped
    // X_m reaches m + 1): 12 Gauss points per two half waves integrate it to round-off.
    auto rule = [](int m) {
      return modes::Quadrature::gauss_legendre(12, std::max(4, 2 * (m + 1)));
    };
    const bool two_d = fy == modes::Family::Unit;
    const modes::Quadrature qx = rule(modes::quadrature_index(fx, mx));
    const modes::Quadrature qy =
        two_d ? modes::Quadrature{{0.5}, {1.0}} : rule(modes::quadrature_index(fy, my));
    const Eigen::Index nq = static_cast<Eigen::Index>(qx.x.size() * qy.x.size());
    const int n = basis.size();
    Phi_.resize(nq, n);
    Phix_.resize(nq, n);
    w_.resize(nq);
    Eigen::Index r = 0;
    for (std::size_t a = 0; a < qx.x.size(); ++a)
      for (std::size_t b = 0; b < qy.x.size(); ++b, ++r) {
        w_(r) = qx.w[a] * qy.w[b];
        for (int k = 0; k < n; ++k) {
          const double y = modes::eval(fy, basis.n_of(k), qy.x[b]);
          const double x = modes::eval(fx, basis.m_of(k), qx.x[a]);
          Phi_(r, k) = x * y;
          Phix_(r, k) = modes::eval(fx, basis.m_of(k), qx.x[a], 1) * y;
          if (!dir.streamwise())
            Phix_(r, k) = dir.c * Phix_(r, k) +
                          along_eta * x * modes::eval(fy, basis.n_of(k), qy.x[b], 1);
        }
      }
    V_.resize(nq);
  }

  Eigen::MatrixXd S_, D_, Ks_, Cs_;
  PistonOptions opt_;
  double ks_ = 0, cs_ = 0, c_ = 0, a2_ = 0, a3_ = 0;
  Eigen::MatrixXd Phi_, Phix_;
  Eigen::VectorXd w_, V_;
  FlowState flow_;
};

}  // namespace

std::unique_ptr<AeroModel> make_no_aero(const structure::ModalSystem& system) {
  return std::make_unique<NoAero>(system.size());
}

void piston_coefficients(const PistonOptions& o, const FlowState& flow, double& ks, double& cs) {
  const double m = flow.mach;
  if (o.theory != PistonTheory::Classical && !(m > 1.0))
    throw Error(
        ErrorKind::Input, "Piston theory",
        fmt::format("'{}' needs Mach number > 1 (got {})",
                    to_string(o.theory), m));
  // lambda/M and (lambda/M) sqrt(mu/lambda) = sqrt(lambda mu)/M (finite at lambda = 0).
  const double root = std::sqrt(flow.lambda * flow.mu);
  if (o.theory == PistonTheory::Supersonic) {
    const double b2 = m * m - 1.0, beta = std::sqrt(b2);
    ks = flow.lambda / beta;
    cs = root / beta * ((m * m - 2.0) / b2);
  } else {
    ks = flow.lambda / m;
    cs = root / m;
  }
}

double third_order_pressure(double v, double mach, double gamma) {
  const double g1 = gamma + 1.0;
  return (v + g1 / 4.0 * mach * v * v + g1 / 12.0 * mach * mach * v * v * v) / mach;
}

// The thickness ratio is a length ratio (>= 0); third-order theory scales its nonlinear terms
// with h/a and (gamma + 1), so it needs h/a > 0 and a ratio of specific heats > 1.
void PistonOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  flow_direction(flow_angle);  // Error(Input, "Flow angle") outside [-90, 90]
  if (!(std::isfinite(thickness_ratio) && thickness_ratio >= 0))
    bad("Thickness ratio", fmt::format("must be finite and >= 0 (got {})", thickness_ratio));
  if (theory != PistonTheory::ThirdOrder) return;
  if (!(thickness_ratio > 0))
    bad("Thickness ratio",
        fmt::format("third-order piston theory needs h/a > 0 (got {})", thickness_ratio));
  if (!(std::isfinite(gamma) && gamma > 1))
    bad("gamma", fmt::format("third-order piston theory needs a ratio of specific heats > 1 "
                             "(got {})",
                             gamma));
}

std::unique_ptr<AeroModel> make_piston(const structure::ModalSystem& system,
                                       const PistonOptions& options) {
  options.validate();
  const modes::Basis* basis = system.panel_basis();
  if (!basis)
    throw Error(ErrorKind::Input, "Aerodynamic model",
                "piston theory needs the mode shapes of a panel: this modal system has none "
                "(structure::ModalSystem::panel_basis)");
  if (basis->size() != system.size())
    throw Error(ErrorKind::Internal, "make_piston",
                fmt::format("the panel basis has {} modes, the modal system {}", basis->size(),
                            system.size()));
  return std::make_unique<Piston>(*basis, options);
}

}  // namespace taifun::aero
