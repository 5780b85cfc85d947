#include "structure/plate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace taifun::structure {

namespace {

using modes::Family;
using modes::Quadrature;
using modes::SampledFamily;

// I(a, b) = int A_a^(da) B_b^(db) over [0, 1].
Eigen::MatrixXd integral2(const SampledFamily& A, int da, const SampledFamily& B, int db,
                          const Quadrature& q) {
  const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), q.w.size());
  return A.values[da].transpose() * w.asDiagonal() * B.values[db];
}

// T(a, b, c) = int A_a^(da) B_b^(db) C_c^(dc) over [0, 1].
struct Triple {
  int na = 0, nb = 0, nc = 0;
  std::vector<double> v;
  double operator()(int a, int b, int c) const {
    return v[(static_cast<std::size_t>(a) * nb + b) * nc + c];
  }
};
Triple integral3(const SampledFamily& A, int da, const SampledFamily& B, int db,
                 const SampledFamily& C, int dc, const Quadrature& q) {
  Triple t;
  t.na = A.count;
  t.nb = B.count;
  t.nc = C.count;
  t.v.assign(static_cast<std::size_t>(t.na) * t.nb * t.nc, 0.0);
  const auto& va = A.values[da];
  const auto& vb = B.values[db];
  const auto& vc = C.values[dc];
  const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), q.w.size());
  for (int a = 0; a < t.na; ++a)
    for (int b = 0; b < t.nb; ++b) {
      const Eigen::VectorXd ab = (va.col(a).array() * vb.col(b).array() * w.array()).matrix();
      const Eigen::VectorXd proj = vc.transpose() * ab;
      for (int c = 0; c < t.nc; ++c)
        t.v[(static_cast<std::size_t>(a) * t.nb + b) * t.nc + c] = proj(c);
    }
  return t;
}

}  // namespace

PlateModel::PlateModel(const PlateSpec& spec) : spec_(spec) {
  if (spec.model != ModelKind::Isotropic)
    throw Error(ErrorKind::Internal, "PlateModel",
                fmt::format("is the isotropic plate, not '{}' (structure::descriptor(kind).make)",
                            to_string(spec.model)));
  if (spec.modes_x < 1) throw Error(ErrorKind::Input, "Number of modes", "must be >= 1");
  if (spec.aspect_ratio < 0) throw Error(ErrorKind::Input, "Aspect ratio", "must be >= 0");
  if (spec.aspect_ratio == 0.0 && spec.modes_y != 1)
    throw Error(ErrorKind::Input, "Spanwise modes",
                "must be 1 for the two-dimensional panel (Aspect ratio = 0)");
  if (spec.modes_y < 1) throw Error(ErrorKind::Input, "Spanwise modes", "must be >= 1");
  fx_ = modes::family(spec.edges);
  fy_ = spec.aspect_ratio == 0.0 ? Family::Unit : fx_;
  for (int n = 1; n <= spec.modes_y; ++n)
    for (int m = 1; m <= spec.modes_x; ++m) index_.push_back({m, n});
  build_linear();
  if (spec.nonlinear) build_nonlinear();
  pq_.resize(static_cast<Eigen::Index>(pairs_.size()));
  tq_.resize(static_cast<Eigen::Index>(size()) * size());
}

void PlateModel::build_linear() {
  const int N = size();
  const double r = spec_.aspect_ratio;
  const Quadrature qx = modes::rule_for(spec_.modes_x, 2);
  const Quadrature qy = modes::rule_for(spec_.modes_y, 2);
  const SampledFamily X = modes::sample(fx_, spec_.modes_x, qx);
  const SampledFamily Y = modes::sample(fy_, spec_.modes_y, qy);
  const Eigen::MatrixXd x00 = integral2(X, 0, X, 0, qx), x11 = integral2(X, 1, X, 1, qx),
                        x22 = integral2(X, 2, X, 2, qx), x01 = integral2(X, 0, X, 1, qx);
  const Eigen::MatrixXd y00 = integral2(Y, 0, Y, 0, qy), y11 = integral2(Y, 1, Y, 1, qy),
                        y22 = integral2(Y, 2, Y, 2, qy);
  const Eigen::Map<const Eigen::VectorXd> wx(qx.w.data(), qx.w.size()),
      wy(qy.w.data(), qy.w.size());
  const Eigen::VectorXd x0 = X.values[0].transpose() * wx, y0 = Y.values[0].transpose() * wy;

  M_.resize(N, N);
  Kb_.resize(N, N);
  A_.resize(N, N);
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
      M_(j, k) = x00(a, b) * y00(c, d);
      // Weak form of int psi_j del^4 psi_k (boundary terms vanish for pinned and clamped).
      Kb_(j, k) =
          x22(a, b) * y00(c, d) + 2.0 * r2 * x11(a, b) * y11(c, d) + r4 * x00(a, b) * y22(c, d);
      A_(j, k) = x01(a, b) * y00(c, d);  // int psi_j d psi_k / dxi
      Gx_(j, k) = x11(a, b) * y00(c, d);
      Gy_(j, k) = x00(a, b) * y11(c, d);
    }
  }
  // Uniform pre-stress: -[R_x W_xixi + r^2 R_y W_etaeta] projected = R_x Gx + r^2 R_y Gy.
  K_ = Kb_ + spec_.prestress_x * Gx_ + r2 * spec_.prestress_y * Gy_;
  C_ = spec_.damping * M_;
}

void PlateModel::build_nonlinear() {
  const int N = size();
  const double r = spec_.aspect_ratio, nu = spec_.poisson;
  const double r2 = r * r;
  for (int k = 0; k < N; ++k)
    for (int l = k; l < N; ++l) pairs_.emplace_back(k, l);
  const int P = static_cast<int>(pairs_.size());
  T_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(N) * N, P);

  // Mean stretching with immovable edges (in-plane edge displacement zero in the mean):
  //   2-D (eq. 3.3): n_x = 6 (1 - nu^2) int W_xi^2 dxi
  //   3-D: n_x = 6 [<W_xi^2> + nu r^2 <W_eta^2>], n_y = 6 [r^2 <W_eta^2> + nu <W_xi^2>]
  // (the Airy part below carries no mean stress because F = F_n = 0 on the edges).
  if (spec_.immovable_edges) {
    for (int p = 0; p < P; ++p) {
      const auto [k, l] = pairs_[p];
      const double wkl = (k == l) ? 1.0 : 2.0;
      for (int j = 0; j < N; ++j)
        for (int m = 0; m < N; ++m) {
          double v;
          if (r == 0.0) {
            v = 6.0 * (1.0 - nu * nu) * Gx_(k, l) * Gx_(j, m);
          } else {
            v = 6.0 * ((Gx_(k, l) + nu * r2 * Gy_(k, l)) * Gx_(j, m) +
                       r2 * (r2 * Gy_(k, l) + nu * Gx_(k, l)) * Gy_(j, m));
          }
          T_(static_cast<Eigen::Index>(j) * N + m, p) += wkl * v;
        }
    }
  }
  if (r == 0.0) return;  // the 2-D panel has no Gaussian curvature: no Airy stress (eq. 3.5)

  // Airy stress function (eq. 3.5, 3.9, 3.20, 3.24) with stress-free edges (eq. 3.16):
  //   del^4 Phi = 12 (1 - nu^2) r^2 [W_xieta^2 - W_xixi W_etaeta],  F = D Phi,
  // Galerkin in phi_r = C_i(xi) C_j(eta), C = clamped functions (Phi = dPhi/dn = 0 on edges).
  sx_ = spec_.stress_terms_x > 0 ? spec_.stress_terms_x : 2 * spec_.modes_x + 6;
  sy_ = spec_.stress_terms_y > 0 ? spec_.stress_terms_y : 2 * spec_.modes_y + 6;
  const Quadrature qx = modes::rule_for(std::max(spec_.modes_x, sx_), 3);
  const Quadrature qy = modes::rule_for(std::max(spec_.modes_y, sy_), 3);
  const SampledFamily X = modes::sample(fx_, spec_.modes_x, qx);
  const SampledFamily Y = modes::sample(fy_, spec_.modes_y, qy);
  const SampledFamily Cx = modes::sample(Family::Clamped, sx_, qx);
  const SampledFamily Cy = modes::sample(Family::Clamped, sy_, qy);
  const int R = sx_ * sy_;
  auto rid = [&](int i, int j) { return j * sx_ + i; };

  // A_sr = int phi_s del^4 phi_r (weak form), eq. (3.24) scaled by E h / D.
  const Eigen::MatrixXd c00 = integral2(Cx, 0, Cx, 0, qx), c11 = integral2(Cx, 1, Cx, 1, qx),
                        c22 = integral2(Cx, 2, Cx, 2, qx);
  const Eigen::MatrixXd d00 = integral2(Cy, 0, Cy, 0, qy), d11 = integral2(Cy, 1, Cy, 1, qy),
                        d22 = integral2(Cy, 2, Cy, 2, qy);
  Eigen::MatrixXd Amat(R, R);
  const double r4 = r2 * r2;
  for (int js = 0; js < sy_; ++js)
    for (int is = 0; is < sx_; ++is)
      for (int jr = 0; jr < sy_; ++jr)
        for (int ir = 0; ir < sx_; ++ir)
          Amat(rid(is, js), rid(ir, jr)) = c22(is, ir) * d00(js, jr) +
                                           2.0 * r2 * c11(is, ir) * d11(js, jr) +
                                           r4 * c00(is, ir) * d22(js, jr);

  // Right-hand sides b_s^{kl} = 12 (1-nu^2) r^2 int phi_s R_kl (eq. 3.21), pair-weighted.
  const Triple x110 = integral3(X, 1, X, 1, Cx, 0, qx), y110 = integral3(Y, 1, Y, 1, Cy, 0, qy);
  const Triple x200 = integral3(X, 2, X, 0, Cx, 0, qx), y200 = integral3(Y, 2, Y, 0, Cy, 0, qy);
  const Triple x020 = integral3(X, 0, X, 2, Cx, 0, qx), y020 = integral3(Y, 0, Y, 2, Cy, 0, qy);
  Eigen::MatrixXd B(R, P);
  const double cb = 12.0 * (1.0 - nu * nu) * r2;
  for (int p = 0; p < P; ++p) {
    const auto [k, l] = pairs_[p];
    const double wkl = (k == l) ? 1.0 : 2.0;
    const int mk = index_[k].m - 1, nk = index_[k].n - 1, ml = index_[l].m - 1,
              nl = index_[l].n - 1;
    for (int j = 0; j < sy_; ++j)
      for (int i = 0; i < sx_; ++i) {
        const double rhs =
            x110(mk, ml, i) * y110(nk, nl, j) -
            0.5 * (x200(mk, ml, i) * y020(nk, nl, j) + x020(mk, ml, i) * y200(nk, nl, j));
        B(rid(i, j), p) = cb * wkl * rhs;
      }
  }
  const Eigen::MatrixXd a = Amat.ldlt().solve(B);  // Airy coefficients per pair (R x P)

  // L_{r,(j,m)} = int psi_j [phi_r,etaeta psi_m,xixi + phi_r,xixi psi_m,etaeta
  //                          - 2 phi_r,xieta psi_m,xieta]                  (eq. 3.21, L_rnm)
  const Triple lx200 = integral3(X, 2, X, 0, Cx, 0, qx), ly002 = integral3(Y, 0, Y, 0, Cy, 2, qy);
  const Triple lx002 = integral3(X, 0, X, 0, Cx, 2, qx), ly200 = integral3(Y, 2, Y, 0, Cy, 0, qy);
  const Triple lx101 = integral3(X, 1, X, 0, Cx, 1, qx), ly101 = integral3(Y, 1, Y, 0, Cy, 1, qy);
  Eigen::MatrixXd L(static_cast<Eigen::Index>(N) * N, R);
  for (int j = 0; j < N; ++j)
    for (int m = 0; m < N; ++m) {
      const int mm = index_[m].m - 1, nm = index_[m].n - 1, mj = index_[j].m - 1,
                nj = index_[j].n - 1;
      for (int jr = 0; jr < sy_; ++jr)
        for (int ir = 0; ir < sx_; ++ir) {
          L(static_cast<Eigen::Index>(j) * N + m, rid(ir, jr)) =
              lx200(mm, mj, ir) * ly002(nm, nj, jr) + lx002(mm, mj, ir) * ly200(nm, nj, jr) -
              2.0 * lx101(mm, mj, ir) * ly101(nm, nj, jr);
        }
    }
  // Force on the left-hand side: -r^2 [Phi_etaeta W_xixi + Phi_xixi W_etaeta - 2 Phi_xieta
  // W_xieta].
  T_.noalias() += -r2 * (L * a);
}

void PlateModel::nonlinear_force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const {
  const int N = size();
  f.setZero(N);
  if (!has_nonlinear()) return;
  for (std::size_t p = 0; p < pairs_.size(); ++p) pq_(p) = q(pairs_[p].first) * q(pairs_[p].second);
  tq_.noalias() = T_ * pq_;
  // tq_ holds Y(j, m) at j*N + m: f = Y q.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Y(
      tq_.data(), N, N);
  f.noalias() = Y * q;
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
