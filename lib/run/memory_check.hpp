#pragma once
// The check of the potential-flow memory quadrature before a run (docs/integration.md, "The
// memory check"), and the step it asks for.
//
// The run convolves the memory on the grid s_k = k ds, ds = dtau sqrt(lambda/mu) (eq. 4.1):
// trapezoid plus the end correction at age 0 (aero/potential_flow.hpp). For a motion
// q = x e^{p s} this discrete memory is the transform
//   Q_ds(p) = S + p D + sum_k ds e^{-p s_k} (H(s_k) + p I(s_k)) + (ds^2/12) (H'(0) + p I'(0)),
// whose exact counterpart Q(p) has the integral instead (aero::KernelTransform). The check
// takes every natural mode k of the panel (K x = w^2 M x, M-orthonormal x_k, w_k > 0) at its
// own frequency, p_k = i w_k sqrt(mu/lambda) in s, and the first-order change of its root by
// the aerodynamic operator lambda Q:
//   A_k = lambda x_k^T Q(p_k) x_k,   E_k = lambda x_k^T (Q_ds(p_k) - Q(p_k)) x_k,
//   decay     sigma_k = (Im A_k + w_k x_k^T C x_k) / (2 w_k)   (aerodynamic + structural)
//   error     g_k = -Im E_k / (2 w_k)                           (growth added by the quadrature)
// A run is refused when the quadrature could mislead, i.e. for some mode
//   g_k > sigma_k / 2 with sigma_k > 0   (it removes half of a decaying mode's damping: a
//                                         spurious instability within the first-order
//                                         estimate's factor 2),
//   g_k > kMemoryRefuseGrowthError w_k    (it destabilises any mode, also a growing one, by more
//                                         than 1e-3 of its frequency: the growth rates and the
//                                         onset are off), or
//   |g_k| > kMemoryRefuseAnyError w_k     (the memory of the mode is not resolved at all).
// An error that adds damping to a high mode (g_k < 0) only filters it, which the validated runs
// show to be harmless (appendix D at Delta tau = 1e-3: -0.2 % of the frequency of mode 11).
// Delta tau = 'auto' takes the largest step whose every |g_k| <= kMemoryAutoError w_k.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "structure/plate.hpp"

namespace taifun::integrate {

// The bounds of the rule above, as fractions of the mode's frequency w_k.
inline constexpr double kMemoryRefuseGrowthError = 1e-3;
inline constexpr double kMemoryRefuseAnyError = 5e-2;
// |g_k| / w_k the step of Delta tau = 'auto' meets (and the refusal's suggested step).
inline constexpr double kMemoryAutoError = 3e-6;

struct MemoryModeError {
  int mode = 0;          // natural mode, 1-based, ascending frequency
  double omega = 0;      // w_k [rad per unit tau]
  double decay = 0;      // sigma_k [1/tau]
  double growth_error = 0;  // g_k [1/tau]
};

struct MemoryCheck {
  double dtau = 0, ds = 0, s_max = 0;
  int states = 0;  // past states in the memory, ceil(s_max/ds) - 1
  std::vector<MemoryModeError> modes;
  int worst = -1;            // index into modes of the largest |g_k| / w_k
  double worst_ratio = 0;    // its |g_k| / w_k
  double worst_growth = 0;   // the largest g_k / w_k (destabilising side)
  int worst_growing = -1;    // its index
  bool destabilising = false;  // some g_k > sigma_k / 2 with sigma_k > 0
  int destabilised = -1;       // index into modes of the first such mode
  // The rule above.
  bool acceptable() const {
    return !destabilising && !(worst_growth > kMemoryRefuseGrowthError) &&
           !(worst_ratio > kMemoryRefuseAnyError);
  }
  // Every |g_k| <= ratio w_k and no spurious instability (the accuracy of 'auto').
  bool accurate(double ratio) const { return !destabilising && worst_ratio <= ratio; }
  // One sentence: "ds = 0.148 (13 memory states of s_max = 2): mode 8 (783 rad/tau) ...".
  std::string describe() const;
};

// The memory kernels at the grid s_k = k ds, k = 1..K: those the run takes from its table
// (aero::table_kernels with the run's interpolation), or the exact kernels (for a step not yet
// tabulated, Delta tau = 'auto').
struct MemorySamples {
  std::vector<Eigen::MatrixXd> H, I;  // index k - 1
};
MemorySamples samples_from_table(const aero::AdmittanceTable& t, double ds,
                                 aero::KernelInterpolation kind, int nodes);
MemorySamples samples_from_kernels(const aero::AdmittanceSpec& spec, double ds);

// The check of a constant flow at step dtau with the given samples (ds = dtau sqrt(lambda/mu)).
// `spec` names the kernels (its ds is not used). Modes with w_k^2 <= 0 (a buckled flat state)
// are not checked.
MemoryCheck check_memory(const structure::PlateModel& plate, const aero::AdmittanceSpec& spec,
                         const aero::FlowState& flow, double dtau, const MemorySamples& samples);

// The largest dtau (to 2 %) whose check meets |g_k| <= ratio w_k for every mode, by bisection in
// log dtau on the exact kernels; at most `upper`.
double memory_step(const structure::PlateModel& plate, const aero::AdmittanceSpec& spec,
                   const aero::FlowState& flow, double ratio = kMemoryAutoError,
                   double upper = 1e-2);

}  // namespace taifun::integrate
