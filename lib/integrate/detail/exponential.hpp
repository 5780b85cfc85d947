#pragma once
// Exponential Adams–Bashforth time marching (ETD-AB, docs/integration.md). The modal equations
// are written as y' = A y + N(tau, y), y = (q, q'), with A the constant linear part (structure,
// pre-stress, structural damping and the instantaneous aerodynamic operators Ks, Cs of
// AeroModel::linearization) and N the rest (membrane forces, load, memory convolution, and
// along a trajectory the difference between the current flow and the flow A was built for).
// The linear part is integrated exactly through exp(h A) and the phi-functions of h A, so the
// step is not limited by the stiffest structural mode; N is extrapolated by backward
// differences of order k (Cox & Matthews 2002, Hochbruck & Ostermann 2011):
//   y_{n+1} = e^{hA} y_n + h sum_{j<k} gamma_j(hA) nabla^j N_n,
//   gamma_0 = phi_1, gamma_1 = phi_2, gamma_2 = phi_2/2 + phi_3, gamma_3 = phi_2/3 + phi_3 + phi_4.
// Start-up: the first k-1 steps are exponential Runge–Kutta steps (Cox–Matthews ETDRK4).
#include <Eigen/Dense>
#include <vector>

#include "integrate/integrate.hpp"

namespace taifun::integrate {

// phi_0(Z) B0 .. phi_p(Z) B, i.e. [exp(Z), phi_1(Z) B, ..., phi_p(Z) B], with
//   phi_0(z) = e^z, phi_j(z) = int_0^1 e^{(1-t) z} t^{j-1}/(j-1)! dt  (phi_j(0) = 1/j!),
// from one exponential of the block matrix [[Z, B, 0..],[0, 0, I, ..],..,[0 .. 0]] (the
// top block row of its exponential is exactly this list, Al-Mohy & Higham 2011), computed by
// scaling and squaring with a Padé approximant: no cancellation for small ||Z||.
// Z is m x m, B is m x r; the result has p + 1 entries, entry 0 is m x m, the others m x r.
std::vector<Eigen::MatrixXd> phi_functions(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& B,
                                           int p);

// The first-order matrix A (2n x 2n) of the system with the instantaneous aerodynamic operators
// Ks, Cs: q' = v, v' = -M^-1 (K + Ks) q - M^-1 (C + Cs) v.
Eigen::MatrixXd first_order_matrix(const structure::ModalSystem& system, const Eigen::MatrixXd& Ks,
                                   const Eigen::MatrixXd& Cs);

// ETD-AB-k run; the same contract as integrate() (which calls it for Method::Exponential).
RunSummary integrate_exponential(const structure::ModalSystem& system, aero::AeroModel& aero,
                                 const aero::FlowState& flow, const IntegratorOptions& options,
                                 const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                                 const StepObserver& observer, const FlowSchedule& schedule);

}  // namespace taifun::integrate
