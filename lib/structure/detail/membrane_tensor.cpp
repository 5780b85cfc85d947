#include "structure/detail/membrane_tensor.hpp"

#include "core/error.hpp"

#include <algorithm>

#include "structure/detail/modal_integrals.hpp"

namespace taifun::structure {

using detail::integral2;
using detail::integral3;
using detail::Triple;
using modes::Family;
using modes::Quadrature;
using modes::SampledFamily;

std::vector<std::pair<int, int>> mode_pairs(int n) {
  std::vector<std::pair<int, int>> p;
  p.reserve(static_cast<std::size_t>(n) * (n + 1) / 2);
  for (int k = 0; k < n; ++k)
    for (int l = k; l < n; ++l) p.emplace_back(k, l);
  return p;
}

MembraneTensor::MembraneTensor(const MembraneSpec& s) : N_(s.size()), pairs_(mode_pairs(s.size())) {
  if (s.laminate)
    throw Error(ErrorKind::Input, "Plot B",
                "the cubic membrane tensor is the isotropic plate's; a laminate's membrane force "
                "is evaluated on the grid only (set Plot B = .false.)");
  const int N = N_, mx = s.modes_x;
  const double r = s.aspect_ratio, nu = s.poisson;
  const double r2 = r * r;
  const int P = static_cast<int>(pairs_.size());
  T_ = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(N) * N, P);
  // Mode k = (n-1) modes_x + (m-1): its streamwise and spanwise function indices (0-based).
  auto mi = [mx](int k) { return k % mx; };
  auto ni = [mx](int k) { return k / mx; };

  // Mean stretching with immovable edges (in-plane edge displacement zero in the mean):
  //   2-D (eq. 3.3): n_x = 6 (1 - nu^2) int W_xi^2 dxi
  //   3-D: n_x = 6 [<W_xi^2> + nu r^2 <W_eta^2>], n_y = 6 [r^2 <W_eta^2> + nu <W_xi^2>]
  // (the Airy part below carries no mean stress because F = F_n = 0 on the edges).
  if (s.immovable_edges) {
    // G_x = int psi_j,xi psi_k,xi, G_y = int psi_j,eta psi_k,eta (the plate's stretch_x/y).
    const Quadrature qx = modes::rule_for(modes::quadrature_index(s.family_x, s.modes_x), 2);
    const Quadrature qy = modes::rule_for(modes::quadrature_index(s.family_y, s.modes_y), 2);
    const SampledFamily X = modes::sample(s.family_x, s.modes_x, qx);
    const SampledFamily Y = modes::sample(s.family_y, s.modes_y, qy);
    const Eigen::MatrixXd x00 = integral2(X, 0, X, 0, qx), x11 = integral2(X, 1, X, 1, qx);
    const Eigen::MatrixXd y00 = integral2(Y, 0, Y, 0, qy), y11 = integral2(Y, 1, Y, 1, qy);
    Eigen::MatrixXd Gx(N, N), Gy(N, N);
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        Gx(j, k) = x11(mi(j), mi(k)) * y00(ni(j), ni(k));
        Gy(j, k) = x00(mi(j), mi(k)) * y11(ni(j), ni(k));
      }
    for (int p = 0; p < P; ++p) {
      const auto [k, l] = pairs_[p];
      const double wkl = (k == l) ? 1.0 : 2.0;
      for (int j = 0; j < N; ++j)
        for (int m = 0; m < N; ++m) {
          double v;
          if (r == 0.0) {
            v = 6.0 * (1.0 - nu * nu) * Gx(k, l) * Gx(j, m);
          } else {
            v = 6.0 * ((Gx(k, l) + nu * r2 * Gy(k, l)) * Gx(j, m) +
                       r2 * (r2 * Gy(k, l) + nu * Gx(k, l)) * Gy(j, m));
          }
          T_(static_cast<Eigen::Index>(j) * N + m, p) += wkl * v;
        }
    }
  }
  if (r == 0.0) return;  // the 2-D panel has no Gaussian curvature: no Airy stress (eq. 3.5)

  // Airy stress function (eq. 3.5, 3.9, 3.20, 3.24) with stress-free edges (eq. 3.16):
  //   del^4 Phi = 12 (1 - nu^2) r^2 [W_xieta^2 - W_xixi W_etaeta],  F = D Phi,
  // Galerkin in phi_r = C_i(xi) C_j(eta), C = clamped functions (Phi = dPhi/dn = 0 on edges).
  const int sx = s.stress_x, sy = s.stress_y;
  const Quadrature qx =
      modes::rule_for(std::max(modes::quadrature_index(s.family_x, s.modes_x), sx), 3);
  const Quadrature qy =
      modes::rule_for(std::max(modes::quadrature_index(s.family_y, s.modes_y), sy), 3);
  const SampledFamily X = modes::sample(s.family_x, s.modes_x, qx);
  const SampledFamily Y = modes::sample(s.family_y, s.modes_y, qy);
  const SampledFamily Cx = modes::sample(Family::Clamped, sx, qx);
  const SampledFamily Cy = modes::sample(Family::Clamped, sy, qy);
  const int R = sx * sy;
  auto rid = [&](int i, int j) { return j * sx + i; };

  // A_sr = int phi_s del^4 phi_r (weak form), eq. (3.24) scaled by E h / D.
  const Eigen::MatrixXd c00 = integral2(Cx, 0, Cx, 0, qx), c11 = integral2(Cx, 1, Cx, 1, qx),
                        c22 = integral2(Cx, 2, Cx, 2, qx);
  const Eigen::MatrixXd d00 = integral2(Cy, 0, Cy, 0, qy), d11 = integral2(Cy, 1, Cy, 1, qy),
                        d22 = integral2(Cy, 2, Cy, 2, qy);
  Eigen::MatrixXd Amat(R, R);
  const double r4 = r2 * r2;
  for (int js = 0; js < sy; ++js)
    for (int is = 0; is < sx; ++is)
      for (int jr = 0; jr < sy; ++jr)
        for (int ir = 0; ir < sx; ++ir)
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
    const int mk = mi(k), nk = ni(k), ml = mi(l), nl = ni(l);
    for (int j = 0; j < sy; ++j)
      for (int i = 0; i < sx; ++i) {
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
      const int mm = mi(m), nm = ni(m), mj = mi(j), nj = ni(j);
      for (int jr = 0; jr < sy; ++jr)
        for (int ir = 0; ir < sx; ++ir) {
          L(static_cast<Eigen::Index>(j) * N + m, rid(ir, jr)) =
              lx200(mm, mj, ir) * ly002(nm, nj, jr) + lx002(mm, mj, ir) * ly200(nm, nj, jr) -
              2.0 * lx101(mm, mj, ir) * ly101(nm, nj, jr);
        }
    }
  // Force on the left-hand side: -r^2 [Phi_etaeta W_xixi + Phi_xixi W_etaeta - 2 Phi_xieta
  // W_xieta].
  T_.noalias() += -r2 * (L * a);
}

void MembraneTensor::contract(const Eigen::VectorXd& pq, const Eigen::VectorXd& q,
                              Eigen::VectorXd& out) const {
  const int N = N_;
  tq_.noalias() = T_ * pq;
  // tq_ holds Y(j, m) at j*N + m: out = Y q.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Y(
      tq_.data(), N, N);
  out.noalias() = Y * q;
}

void MembraneTensor::force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const {
  f.resize(N_);
  pq_.resize(static_cast<Eigen::Index>(pairs_.size()));
  tq_.resize(static_cast<Eigen::Index>(N_) * N_);
  for (std::size_t p = 0; p < pairs_.size(); ++p)
    pq_(static_cast<Eigen::Index>(p)) = q(pairs_[p].first) * q(pairs_[p].second);
  contract(pq_, q, f);
}

void MembraneTensor::jacobian_product(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                      Eigen::VectorXd& df) const {
  // f = Y(q) q with Y linear in the pair products: J dq = Y(q) dq + Y'(q; dq) q, where Y' is Y
  // of the products' derivative dq_k q_l + q_k dq_l.
  df.resize(N_);
  pq_.resize(static_cast<Eigen::Index>(pairs_.size()));
  tq_.resize(static_cast<Eigen::Index>(N_) * N_);
  Eigen::VectorXd part(N_);
  for (std::size_t p = 0; p < pairs_.size(); ++p)
    pq_(static_cast<Eigen::Index>(p)) = q(pairs_[p].first) * q(pairs_[p].second);
  contract(pq_, dq, df);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const auto [k, l] = pairs_[p];
    pq_(static_cast<Eigen::Index>(p)) = dq(k) * q(l) + q(k) * dq(l);
  }
  contract(pq_, q, part);
  df += part;
}

std::size_t MembraneTensor::bytes() const {
  return sizeof(double) * static_cast<std::size_t>(T_.size() + pq_.size() + tq_.size()) +
         sizeof(std::pair<int, int>) * pairs_.size();
}

}  // namespace taifun::structure
