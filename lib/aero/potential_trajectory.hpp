#pragma once
// Full linearized potential flow with time-variable M(tau), lambda(tau) (thesis 4.2, Fig. 4.2):
//
//   f(s) = lambda(s) [ S(M) q + D(M) q_s + int_0^s ( H(s - sigma; M(sigma)) q(sigma)
//                                                   + I(s - sigma; M(sigma)) q_s(sigma) ) dsigma ]
//
// s = int sqrt(lambda/mu) dtau is the distance the flow has travelled in panel lengths, so
// ds = dtau sqrt(lambda/mu) changes along the path (eq. 4.1). Every past state keeps the flow of
// its own time (the thesis' "memory array": tau, M, lambda, s_max, ds): its kernel is that of
// its own Mach number, evaluated at its age s - sigma, and it is forgotten once the age reaches
// its own s_max = M/(M-1). S(M) = S(1)/M and D(M) = D(1)/M follow M(tau) exactly.
//
// Kernel values come from tables at a set of Mach nodes (the trajectory's Mach numbers, refined
// where M is near 1, all on one s-grid of spacing h), by the double Lagrange interpolation of
// Fig. 4.2: cubic in s within each node table, then cubic across the nodes in M (eq. 4.3).
//
// How it stays cheap (docs/trajectories.md): the past is kept as samples u_i = (q, q_s) on the
// uniform grid sigma_i = i h (cubic Hermite from the marched states), so all samples share one
// fractional age offset theta. The memory at s = (J + theta) h is then
//   sum_l L_l(theta) P_l,   P_l = h sum_i K[J - i + l] u_i   (l = -1..3),
// and P_l(J+1) = P_{l+1}(J) + h K[l] u_{J+1}: one full convolution per grid point, as for
// constant flow. The Mach dependence of a sample's kernel is expanded about a reference Mach
// number in powers of (M_i - M_ref) (exact for the cubic with all 4 terms); the moments
// (M_i - M_ref)^p u_i are kept in rings of their own, one contiguous product each, and the
// number of terms used is chosen from the truncation estimate at every new M_ref.
#include <memory>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"

namespace taifun::aero {

// Tables at the Mach nodes of a trajectory, all with the same edges, modes and spacing ds.
struct MachNodeTables {
  std::vector<double> mach;  // strictly increasing
  std::vector<std::shared_ptr<const AdmittanceTable>> tables;
};

struct TrajectoryFlowOptions {
  // Terms (M_i - M_ref)^p of the Mach expansion. -1 (default): chosen at every refresh of M_ref
  // as the smallest order whose dropped terms stay below moment_tolerance relative to the
  // kernels for every remembered sample (up to 3, the exact cubic across the 4 nodes, the
  // thesis' interpolation reorganised). 0..3: fixed (3 = always exact).
  int moment_order = -1;
  double moment_tolerance = 1e-4;
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// Mach nodes for a run whose Mach number stays within [m_lo, m_hi]: the trajectory's own Mach
// numbers `rows` inside the range plus both ends, with gaps refined so that neighbouring nodes
// differ by at most `relative_spacing` (M - 1) (the kernels vary on the scale M - 1). At least
// four nodes unless the range is a single Mach number. Error(Input) for m_lo <= 1.
std::vector<double> mach_nodes(double m_lo, double m_hi, const std::vector<double>& rows,
                               double relative_spacing = 0.1);

// The s-grid spacing for a run with time step dtau and lambda/mu up to lambda_max/mu: the
// run's largest ds (eq. 4.1), so that at most one grid point falls into a step.
double trajectory_grid_spacing(double dtau, double lambda_max, double mu);

std::unique_ptr<AeroModel> make_potential_trajectory(MachNodeTables nodes,
                                                     const TrajectoryFlowOptions& options);

}  // namespace taifun::aero
