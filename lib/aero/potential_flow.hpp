#pragma once
// Full linearized potential flow in the time domain (thesis eq. 3.36, Fig. 4.1):
//
//   f = lambda [ S q + D q_s + int_0^s ( H(s - sigma) q(sigma) + I(s - sigma) q_s(sigma) ) dsigma ]
//
// with s = tau sqrt(lambda/mu) (eq. 4.1), q_s = dq/ds = sqrt(mu/lambda) dq/dtau, and S, D, H, I
// from an admittance table (lib/aero/potential/admittance.hpp). The memory integral runs over
// the past states within s_max = M/(M-1) (eq. 2.1): a ring buffer of the last K states
// (K ds >= s_max), one contiguous matrix-vector product per step, no allocation in the step.
#include <memory>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"

namespace taifun::aero {

enum class KernelInterpolation { Linear, Lagrange };

struct PotentialFlowOptions {
  double dtau = 1e-3;  // time step of the run (fixes ds = dtau sqrt(lambda/mu))
  // How kernel values at the run's s_k = k ds are taken from a table of another spacing.
  KernelInterpolation interpolation = KernelInterpolation::Lagrange;
  int interpolation_nodes = 4;  // Lagrange: nodes used (thesis "Interpolation degree")
};

// The run's aerodynamic time step, eq. (4.1).
double aerodynamic_step(double dtau, const FlowState& flow);

// Kernel matrices at s from a table: exact on the table's grid, interpolated between.
// Zero for s >= s_max and beyond the table's last row.
void table_kernels(const AdmittanceTable& t, double s, KernelInterpolation kind, int nodes,
                   double* H, double* I);

std::unique_ptr<AeroModel> make_potential(std::shared_ptr<const AdmittanceTable> table,
                                          const PotentialFlowOptions& options);

}  // namespace taifun::aero
