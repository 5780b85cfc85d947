#pragma once
// Full linearized potential flow in the time domain (thesis eq. 3.36, Fig. 4.1):
//
//   f = lambda [ S q + D q_s + int_0^s ( H(s - sigma) q(sigma) + I(s - sigma) q_s(sigma) ) dsigma ]
//
// with s = tau sqrt(lambda/mu) (eq. 4.1), q_s = dq/ds = sqrt(mu/lambda) dq/dtau, and S, D, H, I
// from an admittance table (lib/aero/potential/admittance.hpp). The memory integral runs over
// the past states within s_max = M/(M-1) (eq. 2.1), K = s_max/ds of them, by the trapezoid
// rule on the run's grid s_k = k ds plus its Euler-Maclaurin end correction at age 0,
//   + (ds^2/12) (H'(0) q + I'(0) q_s)        (current state; the kernels vanish at age 0 and
// with zero slope at s_max), which is instantaneous and linear, so it is part of Ks, Cs
// (linearization) and integrated exactly by the exponential scheme. Error O(ds^2.5) (the
// kernels' breakpoints), docs/integration.md. The sum over the past states is direct or by
// partitioned FFT (aero/detail/convolution.hpp), no allocation in the step.
#include <array>
#include <memory>
#include <string_view>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"

namespace taifun::aero {

enum class KernelInterpolation { Linear, Lagrange };
// Every value, in the order of the input's `Interpolation type` words.
inline constexpr std::array<KernelInterpolation, 2> kKernelInterpolations = {
    KernelInterpolation::Linear, KernelInterpolation::Lagrange};
// "linear", "polynomic" (the input's words: Lagrange is the thesis's polynomial interpolation).
std::string_view to_string(KernelInterpolation kind);

struct PotentialFlowOptions {
  double dtau = 1e-3;  // time step of the run (fixes ds = dtau sqrt(lambda/mu))
  // How kernel values at the run's s_k = k ds are taken from a table of another spacing.
  KernelInterpolation interpolation = KernelInterpolation::Lagrange;
  int interpolation_nodes = 3;  // Lagrange: nodes used (thesis "Interpolation degree", app. D)
  // The Euler-Maclaurin end correction of the memory trapezoid (off: the plain trapezoid of
  // the earlier versions, error O(ds^2); kept for comparisons).
  bool end_correction = true;
  // Memory sum: -1 = by the measured cost model (MemoryConvolution::preferred_block),
  // 0 = direct product, B > 0 = partitioned FFT with partitions of B taps (power of two).
  int convolution_block = -1;
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// H'(0), I'(0) (n x n, row = test, column = mode) of the exact kernels: a one-sided
// difference of order 5 from AdmittanceKernels::evaluate at s = j e, j = 1..5 (H(0) = I(0) = 0),
// e = 2e-3 of the distance to the first breakpoint (the kernels are analytic on [0, that)) and
// of the shortest mode length 1/(nx + r ny).
void kernel_slopes_at_zero(const AdmittanceSpec& spec, Eigen::MatrixXd& dH, Eigen::MatrixXd& dI);

// The run's aerodynamic time step, eq. (4.1).
double aerodynamic_step(double dtau, const FlowState& flow);

// Kernel matrices at s from a table: exact on the table's grid, interpolated between.
// Zero for s >= s_max and beyond the table's last row.
void table_kernels(const AdmittanceTable& t, double s, KernelInterpolation kind, int nodes,
                   double* H, double* I);

std::unique_ptr<AeroModel> make_potential(std::shared_ptr<const AdmittanceTable> table,
                                          const PotentialFlowOptions& options);

}  // namespace taifun::aero
