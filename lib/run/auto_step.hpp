#pragma once
// Delta tau = 'auto' (docs/integration.md, "Delta tau = 'auto'"): the largest step that meets
// the stated accuracy of both parts of the time marching,
//   * the memory quadrature of potential flow: every natural mode's growth rate changed by the
//     quadrature by at most kMemoryAutoError (1e-5) of its frequency (run/memory_check.hpp);
//   * the integrator: omega_max dtau <= kAutoOmegaStep (0.5: 12.6 steps per period of the
//     fastest motion of the linearized system, structure plus instantaneous aerodynamics, which
//     the explicit parts, the membrane force and the memory, carry), and for Adams-Bashforth
//     also |s|_max dtau <= 0.8 of its stability bound (orders 3 and 4; orders 1 and 2 have
//     none on the imaginary axis: Error(Input)).
// Along a trajectory every sampled flow state must meet both (the smallest step is taken).
#include <memory>
#include <string>

#include "aero/aero_model.hpp"
#include "input/config.hpp"
#include "trajectory/trajectory.hpp"

namespace taifun::integrate {

inline constexpr double kAutoOmegaStep = 0.5;    // omega_max dtau of Delta tau = 'auto'
inline constexpr double kAutoStabilityShare = 0.8;  // of the Adams-Bashforth bound

struct AutoStep {
  double dtau = 0;
  double memory = 0;      // the memory quadrature's step (potential flow; 0 otherwise)
  double integrator = 0;  // the integrator's step
  aero::FlowState flow;   // the flow state that decided
  // "Delta tau = 'auto': 2.05e-4 (the memory quadrature at M = 2, ...; the integrator allows ...)"
  std::string describe() const;
};

// The step of `c` (its Delta tau is not used). `trajectory`: the converted table of a trajectory
// case (Compute trajectory), else null.
AutoStep auto_time_step(const input::Configuration& c,
                        const std::shared_ptr<const trajectory::Trajectory>& trajectory = nullptr);

// Delta tau = 'auto' (c.dtau_auto): sets c's step (integrator and potential flow) by
// auto_time_step and returns its description for the log; "" (and c unchanged) otherwise.
std::string resolve_auto_step(
    input::Configuration& c,
    const std::shared_ptr<const trajectory::Trajectory>& trajectory = nullptr);

}  // namespace taifun::integrate
