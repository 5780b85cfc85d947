#include "integrate/detail/exponential.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "structure/modal_system.hpp"

namespace taifun::integrate {

std::vector<Eigen::MatrixXd> phi_functions(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& B,
                                           int p) {
  const Eigen::Index m = Z.rows(), r = B.cols();
  if (Z.cols() != m || (p > 0 && B.rows() != m) || p < 0)
    throw Error(ErrorKind::Internal, "phi_functions", "inconsistent sizes");
  const Eigen::Index size = m + p * r;
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(size, size);
  X.topLeftCorner(m, m) = Z;
  if (p > 0) X.block(0, m, m, r) = B;
  for (int j = 1; j < p; ++j)
    X.block(m + (j - 1) * r, m + j * r, r, r) = Eigen::MatrixXd::Identity(r, r);
  // Top block row of exp(X): exp(Z), then int_0^1 e^{(1-t)Z} B t^{j-1}/(j-1)! dt = phi_j(Z) B.
  const Eigen::MatrixXd E = X.exp();
  std::vector<Eigen::MatrixXd> out;
  out.push_back(E.topLeftCorner(m, m));
  for (int j = 1; j <= p; ++j) out.push_back(E.block(0, m + (j - 1) * r, m, r));
  return out;
}

Eigen::MatrixXd first_order_matrix(const structure::ModalSystem& system, const Eigen::MatrixXd& Ks,
                                   const Eigen::MatrixXd& Cs) {
  const Eigen::Index n = system.size();
  const Eigen::MatrixXd Minv = system.mass().llt().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -Minv * (system.stiffness() + Ks);
  A.bottomRightCorner(n, n) = -Minv * (system.damping() + Cs);
  return A;
}

namespace {

// ||X - R|| relative to the larger of ||X||, ||R|| and a floor (Frobenius norms).
double drift(const Eigen::MatrixXd& X, const Eigen::MatrixXd& R, double floor) {
  const double scale = std::max({X.norm(), R.norm(), floor});
  return scale > 0 ? (X - R).norm() / scale : 0.0;
}

// phi_functions of a first-order matrix Z = h [[0, I], [-M^-1 K.., -M^-1 C..]] (2N x 2N) with
// B = [0; I]. In (q, v) coordinates ||Z|| ~ h omega_max^2 while its spectral radius is only
// h omega_max (24 clamped modes, h = 2e-3: 9.4e5 against 12): scaling and squaring would
// square a badly non-normal matrix ~20 times. In the balanced coordinates (d_i q_i, v_i),
// d_i = sqrt(|Z_vq,ii| / h) ~ omega_i, the matrix is nearly normal with norm ~ h omega_max, so
// a few squarings suffice; the result is transformed back exactly (diagonal scaling).
std::vector<Eigen::MatrixXd> balanced_phi_functions(const Eigen::MatrixXd& Z,
                                                    const Eigen::MatrixXd& B, int p) {
  const Eigen::Index n = Z.rows() / 2;
  const double h = Z(0, n);  // the q' = v block is h I
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::sqrt(std::max(std::abs(Z(n + i, i)) / h, 1.0));
  Eigen::MatrixXd Zb = Z;
  Zb.topRows(n) = d.asDiagonal() * Zb.topRows(n);
  Zb.leftCols(n) = Zb.leftCols(n) * d.cwiseInverse().asDiagonal();
  std::vector<Eigen::MatrixXd> ph = phi_functions(Zb, B, p);  // T B = B: B acts on v only
  Eigen::MatrixXd& E = ph[0];
  E.topRows(n) = d.cwiseInverse().asDiagonal() * E.topRows(n);
  E.leftCols(n) = E.leftCols(n) * d.asDiagonal();
  for (int j = 1; j <= p; ++j) {
    Eigen::MatrixXd& P = ph[static_cast<std::size_t>(j)];
    P.topRows(n) = d.cwiseInverse().asDiagonal() * P.topRows(n);
  }
  return ph;
}

}  // namespace

RunSummary integrate_exponential(const structure::ModalSystem& system, aero::AeroModel& aero,
                                 const aero::FlowState& flow, const IntegratorOptions& o,
                                 const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                                 const StepObserver& observer, const FlowSchedule& schedule) {
  const int N = system.size();
  o.validate();
  const int k = o.order;
  if (q0.size() != N || qdot0.size() != N)
    throw Error(ErrorKind::Internal, "integrate", "initial state has the wrong size");
  const Eigen::Index n2 = 2 * N;
  const double h = o.dtau;

  const Eigen::MatrixXd Minv = system.mass().llt().solve(Eigen::MatrixXd::Identity(N, N));
  const Eigen::VectorXd aF = Minv * system.load();
  // Floors of the flow-drift measure: aerodynamic operators small against the lowest
  // structural stiffness and frequency do not ask for a new linear part.
  const double w1 = std::sqrt(std::max(
      0.0,
      linalg::generalized_symmetric_eigen(system.reference_stiffness(), system.mass()).values(0)));
  const double floor_k = w1 * w1 * system.mass().norm(), floor_c = w1 * system.mass().norm();

  // The linear part and its operators (rebuilt when the flow moves, trajectories only).
  Eigen::MatrixXd Ks_ref, Cs_ref, Ks_now, Cs_now, E, E2, P2, R1, R2, R4;
  std::array<Eigen::MatrixXd, 4> W;  // ETD-AB-k weights of N_{n-i} (2N x N)
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n2, N);
  B.bottomRows(N).setIdentity();  // N acts on v' only
  RunSummary summary;
  auto build = [&](bool startup) {
    const Eigen::MatrixXd hA = h * first_order_matrix(system, Ks_ref, Cs_ref);
    std::vector<Eigen::MatrixXd> ph = balanced_phi_functions(hA, B, std::max(k, 3));
    E = ph[0];
    // gamma_j(hA): int_0^1 e^{(1-t)hA} binom(t+j-1, j) dt, expanded in phi_1..phi_4.
    std::array<Eigen::MatrixXd, 4> g;
    g[0] = ph[1];
    if (k > 1) g[1] = ph[2];
    if (k > 2) g[2] = 0.5 * ph[2] + ph[3];
    if (k > 3) g[3] = ph[2] / 3.0 + ph[3] + ph[4];
    // nabla^j N_n = sum_i (-1)^i binom(j, i) N_{n-i}.
    static constexpr int binom[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    for (int i = 0; i < k; ++i) {
      W[static_cast<std::size_t>(i)] = Eigen::MatrixXd::Zero(n2, N);
      for (int j = i; j < k; ++j)
        W[static_cast<std::size_t>(i)] +=
            ((i % 2 ? -1.0 : 1.0) * binom[j][i] * h) * g[static_cast<std::size_t>(j)];
    }
    if (startup) {
      // ETDRK4 (Cox & Matthews 2002) in the phi-form of Hochbruck & Ostermann (2011).
      const std::vector<Eigen::MatrixXd> half = balanced_phi_functions(0.5 * hA, B, 1);
      E2 = half[0];
      P2 = (0.5 * h) * half[1];
      R1 = h * (ph[1] - 3.0 * ph[2] + 4.0 * ph[3]);
      R2 = h * (2.0 * ph[2] - 4.0 * ph[3]);
      R4 = h * (4.0 * ph[3] - ph[2]);
    }
    ++summary.linear_updates;
  };

  Eigen::VectorXd q = q0, v = qdot0, fnl(N), fa(N), rhs(N), y(n2), ynew(n2), ys(n2), yc(n2);
  Eigen::VectorXd Na(N), Nb(N), Nc(N), tmp(N);
  std::array<Eigen::VectorXd, 4> Nh, qh, vh;  // rings of N and of the states it was taken at
  for (auto* ring : {&Nh, &qh, &vh})
    for (auto& x : *ring) x.setZero(N);

  // N(t, q, v) = M^-1 [F - f_nl(q) - (f_aero(t, q, v) - Ks_ref q - Cs_ref v)]: the stiff
  // structural terms never enter (no cancellation), only the aerodynamic remainder.
  auto nonlinear = [&](double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& xd, Eigen::VectorXd& out) {
    tmp = x;  // force() takes VectorXd
    system.nonlinear_force(tmp, fnl);
    rhs = xd;
    aero.force(t, tmp, rhs, fa);
    fnl += fa;
    fnl.noalias() -= Ks_ref * x;
    fnl.noalias() -= Cs_ref * xd;
    out = aF;
    out.noalias() -= Minv * fnl;
  };

  const std::size_t nsteps = step_count(o);
  double tau = o.tau0;
  aero.init(schedule ? schedule(tau) : flow, tau, q, v);
  aero.linearization(Ks_ref, Cs_ref);
  build(k > 1);
  if (observer && !observer(0, tau, q, v)) {
    summary.status = Status::Stopped;
    summary.message = "stopped by observer at tau = 0";
    return summary;
  }
  for (std::size_t n = 0; n < nsteps; ++n) {
    const bool startup = static_cast<int>(n) + 1 < k;
    if (schedule) {
      aero.set_flow(schedule(tau));
      aero.linearization(Ks_now, Cs_now);
      if (drift(Ks_now, Ks_ref, floor_k) > o.flow_tolerance ||
          drift(Cs_now, Cs_ref, floor_c) > o.flow_tolerance) {
        // New reference flow: the stored N move to it exactly, N_i += M^-1 (dKs q_i + dCs v_i),
        // so the multistep history stays consistent with the new linear part.
        const Eigen::MatrixXd dK = Ks_now - Ks_ref, dC = Cs_now - Cs_ref;
        for (std::size_t i = 0; i < 4; ++i) Nh[i] += Minv * (dK * qh[i] + dC * vh[i]);
        Ks_ref = Ks_now;
        Cs_ref = Cs_now;
        build(startup);
      }
    }
    const std::size_t slot = n % 4;
    nonlinear(tau, q, v, Nh[slot]);
    qh[slot] = q;
    vh[slot] = v;
    aero.commit(tau, q, v);
    y << q, v;
    const Eigen::VectorXd& Nn = Nh[slot];
    if (startup) {
      // Exponential Runge–Kutta start-up (classical order 4) until k past N exist; its stages
      // see the memory as of tau_n, as the Runge–Kutta start-up of the AB scheme.
      ys.noalias() = E2 * y;
      ys.noalias() += P2 * Nn;  // a
      yc = ys;
      nonlinear(tau + 0.5 * h, yc.head(N), yc.tail(N), Na);
      ys.noalias() = E2 * y;
      ys.noalias() += P2 * Na;  // b
      nonlinear(tau + 0.5 * h, ys.head(N), ys.tail(N), Nb);
      tmp = 2.0 * Nb - Nn;
      ys.noalias() = E2 * yc;
      ys.noalias() += P2 * tmp;  // c
      nonlinear(tau + h, ys.head(N), ys.tail(N), Nc);
      ynew.noalias() = E * y;
      ynew.noalias() += R1 * Nn;
      tmp = Na + Nb;
      ynew.noalias() += R2 * tmp;
      ynew.noalias() += R4 * Nc;
    } else {
      ynew.noalias() = E * y;
      for (int i = 0; i < k; ++i)
        ynew.noalias() +=
            W[static_cast<std::size_t>(i)] * Nh[(n + 4 - static_cast<std::size_t>(i)) % 4];
    }
    q = ynew.head(N);
    v = ynew.tail(N);
    tau = o.tau0 + static_cast<double>(n + 1) * o.dtau;
    if (!detail::accept_state(system, o, n + 1, tau, q, v, observer, summary)) return summary;
  }
  summary.message = "reached Max tau = " + std::to_string(tau);
  return summary;
}

}  // namespace taifun::integrate
