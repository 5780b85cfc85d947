#include "structure/plate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "structure/modal_damping.hpp"
#include "structure/detail/membrane_tensor.hpp"
#include "structure/detail/modal_integrals.hpp"

namespace taifun::structure {

using detail::integral2;
using modes::Family;
using modes::Quadrature;
using modes::SampledFamily;

MembraneSpec membrane_spec(const PlateSpec& spec) {
  MembraneSpec m;
  m.family_x = modes::family_x(spec);
  m.family_y = modes::family_y(spec);
  m.modes_x = spec.modes_x;
  m.modes_y = spec.modes_y;
  m.aspect_ratio = spec.aspect_ratio;
  m.poisson = spec.poisson;
  if (spec.model == ModelKind::Laminate) {
    const PlateStiffness& l = spec.laminate;
    m.laminate = true;
    m.inplane = {l.a11, l.a12, l.a22, l.a66, l.a16, l.a26};
  }
  m.immovable_edges = spec.immovable_edges;
  if (spec.aspect_ratio > 0.0) {
    // Airy basis: twice the modes' and 6 more (the right-hand side W_xieta^2 - W_xixi W_etaeta
    // has twice W's wave numbers); StructurePlate.AiryStressConvergesWithBasisSize.
    m.stress_x = spec.stress_terms_x > 0 ? spec.stress_terms_x : 2 * spec.modes_x + 6;
    m.stress_y = spec.stress_terms_y > 0 ? spec.stress_terms_y : 2 * spec.modes_y + 6;
  }
  return m;
}

std::size_t membrane_bytes(const PlateSpec& spec) {
  if (!spec.nonlinear) return 0;
  const MembraneSpec m = membrane_spec(spec);
  return choose_evaluation(m, spec.membrane) == MembraneEvaluation::Tensor ? tensor_bytes(m)
                                                                           : grid_bytes(m);
}

PlateModel::PlateModel(const PlateSpec& spec) : spec_(spec) {
  switch (spec.model) {
    case ModelKind::Isotropic:
      break;
    case ModelKind::Laminate:
      spec.laminate.validate();
      if (spec.nonlinear && !spec.laminate.has_inplane())
        throw Error(ErrorKind::Input, "Nonlinear",
                    "the von Karman membrane force of a laminate needs its in-plane stiffness A "
                    "(from the ply stack, or Laminate A11 ... A66): give it, or set Nonlinear = "
                    ".false.");
      break;
  }
  if (spec.modes_x < 1) throw Error(ErrorKind::Input, "Number of modes", "must be >= 1");
  if (spec.aspect_ratio < 0) throw Error(ErrorKind::Input, "Aspect ratio", "must be >= 0");
  if (spec.aspect_ratio == 0.0 && spec.modes_y != 1)
    throw Error(ErrorKind::Input, "Spanwise modes",
                "must be 1 for the two-dimensional panel (Aspect ratio = 0)");
  if (spec.modes_y < 1) throw Error(ErrorKind::Input, "Spanwise modes", "must be >= 1");
  spec.basis().validate();
  fx_ = modes::family_x(spec);
  fy_ = modes::family_y(spec);
  for (int n = 1; n <= spec.modes_y; ++n)
    for (int m = 1; m <= spec.modes_x; ++m) index_.push_back({m, n});
  build_linear();
  mspec_ = structure::membrane_spec(spec);
  if (spec.nonlinear) membrane_ = MembraneHandle(make_membrane_force(mspec_, spec.membrane));
}

PanelOperators panel_operators(const modes::Basis& basis) {
  const Family fx = modes::family_x(basis);
  const Family fy = modes::family_y(basis);
  const Quadrature qx = modes::rule_for(modes::quadrature_index(fx, basis.modes_x), 2);
  const Quadrature qy = modes::rule_for(modes::quadrature_index(fy, basis.modes_y), 2);
  const SampledFamily X = modes::sample(fx, basis.modes_x, qx);
  const SampledFamily Y = modes::sample(fy, basis.modes_y, qy);
  const Eigen::MatrixXd x00 = integral2(X, 0, X, 0, qx), x01 = integral2(X, 0, X, 1, qx);
  const Eigen::MatrixXd y00 = integral2(Y, 0, Y, 0, qy), y01 = integral2(Y, 0, Y, 1, qy);
  const int N = basis.size();
  PanelOperators o;
  o.gram.resize(N, N);
  o.slope.resize(N, N);
  o.slope_eta.resize(N, N);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < N; ++k) {
      const int a = basis.m_of(j) - 1, b = basis.m_of(k) - 1, c = basis.n_of(j) - 1,
                d = basis.n_of(k) - 1;
      o.gram(j, k) = x00(a, b) * y00(c, d);
      o.slope(j, k) = x01(a, b) * y00(c, d);  // int psi_j d psi_k / dxi
      o.slope_eta(j, k) = x00(a, b) * y01(c, d);  // int psi_j d psi_k / deta
    }
  return o;
}

void PlateModel::build_linear() {
  const int N = size();
  const double r = spec_.aspect_ratio;
  const Quadrature qx = modes::rule_for(modes::quadrature_index(fx_, spec_.modes_x), 2);
  const Quadrature qy = modes::rule_for(modes::quadrature_index(fy_, spec_.modes_y), 2);
  const SampledFamily X = modes::sample(fx_, spec_.modes_x, qx);
  const SampledFamily Y = modes::sample(fy_, spec_.modes_y, qy);
  const Eigen::MatrixXd x00 = integral2(X, 0, X, 0, qx), x11 = integral2(X, 1, X, 1, qx),
                        x22 = integral2(X, 2, X, 2, qx);
  const Eigen::MatrixXd y00 = integral2(Y, 0, Y, 0, qy), y11 = integral2(Y, 1, Y, 1, qy),
                        y22 = integral2(Y, 2, Y, 2, qy);
  const Eigen::Map<const Eigen::VectorXd> wx(qx.w.data(), qx.w.size()),
      wy(qy.w.data(), qy.w.size());
  const Eigen::VectorXd x0 = X.values[0].transpose() * wx, y0 = Y.values[0].transpose() * wy;

  // The mass (eq. 3.22) and slope operators are the basis's surface integrals.
  PanelOperators surface = panel_operators(spec_);
  M_ = std::move(surface.gram);
  A_ = std::move(surface.slope);
  Kb_.resize(N, N);
  Gx_.resize(N, N);
  Gy_.resize(N, N);
  F_.resize(N);
  maxabs_.resize(N);
  const double r2 = r * r, r4 = r2 * r2;
  for (int j = 0; j < N; ++j) {
    const auto [mj, nj] = index_[j];
    F_(j) = spec_.pressure * x0(mj - 1) * y0(nj - 1);
    maxabs_(j) = modes::max_abs(fx_, mj) * modes::max_abs(fy_, nj);
    for (int k = 0; k < N; ++k) {
      const auto [mk, nk] = index_[k];
      const int a = mj - 1, b = mk - 1, c = nj - 1, d = nk - 1;
      // Weak form of int psi_j del^4 psi_k (boundary terms vanish for pinned and clamped).
      Kb_(j, k) =
          x22(a, b) * y00(c, d) + 2.0 * r2 * x11(a, b) * y11(c, d) + r4 * x00(a, b) * y22(c, d);
      Gx_(j, k) = x11(a, b) * y00(c, d);
      Gy_(j, k) = x00(a, b) * y11(c, d);
    }
  }
  if (spec_.model == ModelKind::Laminate) {
    // The laminate's bending energy (1/2) k.D k with k = (W_xixi, r^2 W_etaeta, 2 r W_xieta),
    // over D11 (Jones eq. 5.24 in the scaled coordinates): d11 = 1, and D12, D66 and the
    // anisotropic D16, D26 as separable 1-D integrals x_de(a, b) = int X_a^(d) X_b^(e).
    const PlateStiffness& l = spec_.laminate;
    const Eigen::MatrixXd x20 = integral2(X, 2, X, 0, qx), x21 = integral2(X, 2, X, 1, qx),
                          x10 = integral2(X, 1, X, 0, qx);
    const Eigen::MatrixXd y20 = integral2(Y, 2, Y, 0, qy), y21 = integral2(Y, 2, Y, 1, qy),
                          y10 = integral2(Y, 1, Y, 0, qy);
    const double r3 = r2 * r;
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        const int a = index_[j].m - 1, b = index_[k].m - 1, c = index_[j].n - 1,
                  d = index_[k].n - 1;
        Kb_(j, k) =
            x22(a, b) * y00(c, d) + l.d22 * r4 * x00(a, b) * y22(c, d) +
            l.d12 * r2 * (x20(a, b) * y20(d, c) + x20(b, a) * y20(c, d)) +
            4.0 * l.d66 * r2 * x11(a, b) * y11(c, d) +
            2.0 * l.d16 * r * (x21(a, b) * y10(d, c) + x21(b, a) * y10(c, d)) +
            2.0 * l.d26 * r3 * (x10(b, a) * y21(c, d) + x10(a, b) * y21(d, c));
      }
  }
  // Rotational edge springs (elastic edges), the strain energy's edge terms over D a^3 / b
  // (docs/structure.md): k_x int [W_xi(0, eta)^2 + W_xi(1, eta)^2] deta
  //                  + r^4 k_y int [W_eta(xi, 0)^2 + W_eta(xi, 1)^2] dxi.
  // The weak form above stays valid: w = 0 on every edge, so int (W_xixi W_etaeta - W_xieta^2)
  // vanishes as for pinned and clamped edges.
  auto end_slopes = [](const Family& f, int count) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(count, count);  // X_a'(0) X_b'(0) + X_a'(1) X_b'(1)
    for (int a = 1; a <= count; ++a)
      for (int b = 1; b <= count; ++b)
        e(a - 1, b - 1) = modes::eval(f, a, 0.0, 1) * modes::eval(f, b, 0.0, 1) +
                          modes::eval(f, a, 1.0, 1) * modes::eval(f, b, 1.0, 1);
    return e;
  };
  if (fx_.kind == Family::Kind::Elastic || fy_.kind == Family::Kind::Elastic) {
    const Eigen::MatrixXd ex = end_slopes(fx_, spec_.modes_x);
    const Eigen::MatrixXd ey = r > 0.0 ? end_slopes(fy_, spec_.modes_y) : Eigen::MatrixXd();
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        const int a = index_[j].m - 1, b = index_[k].m - 1, c = index_[j].n - 1,
                  d = index_[k].n - 1;
        Kb_(j, k) += spec_.stiffness_x * ex(a, b) * y00(c, d);
        if (r > 0.0) Kb_(j, k) += r4 * spec_.stiffness_y * x00(a, b) * ey(c, d);
      }
  }
  // Uniform pre-stress: -[R_x W_xixi + r^2 R_y W_etaeta] projected = R_x Gx + r^2 R_y Gy.
  K_ = Kb_ + spec_.prestress_x * Gx_ + r2 * spec_.prestress_y * Gy_;
  C_ = spec_.damping * M_ + modal_damping_matrix(K_, M_, spec_.modal_damping);
}

void PlateModel::nonlinear_force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const {
  if (!membrane_) {
    f.setZero(size());
    return;
  }
  membrane_->force(q, f);
}

void PlateModel::nonlinear_jacobian_product(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                            Eigen::VectorXd& df) const {
  if (!membrane_) {
    df.setZero(size());
    return;
  }
  membrane_->jacobian_product(q, dq, df);
}

void PlateModel::nonlinear_jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& J) const {
  if (!membrane_) {
    J.setZero(size(), size());
    return;
  }
  membrane_->jacobian(q, J);
}

Eigen::MatrixXd PlateModel::nonlinear_tensor() const {
  if (!membrane_) return {};
  if (const auto* t = dynamic_cast<const MembraneTensor*>(membrane_.get())) return t->tensor();
  return MembraneTensor(mspec_).tensor();
}

std::vector<std::pair<int, int>> PlateModel::pairs() const {
  return membrane_ ? mode_pairs(size()) : std::vector<std::pair<int, int>>{};
}

Eigen::RowVectorXd PlateModel::shape_row(double xi, double eta) const {
  Eigen::RowVectorXd row(size());
  for (int k = 0; k < size(); ++k)
    row(k) = modes::eval(fx_, index_[k].m, xi) * modes::eval(fy_, index_[k].n, eta);
  return row;
}

double PlateModel::deflection(const Eigen::VectorXd& q, double xi, double eta) const {
  return shape_row(xi, eta).dot(q);
}

double PlateModel::deflection_bound(const Eigen::VectorXd& q) const {
  return q.cwiseAbs().dot(maxabs_);
}

}  // namespace taifun::structure
