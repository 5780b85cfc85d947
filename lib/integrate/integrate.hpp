#pragma once
// Explicit Adams–Bashforth time marching of the modal equations (thesis 4.1):
//   q' = v,   v' = M^-1 [F - K q - C v - f_nl(q) - f_aero(tau, q, v)]
// Order k in 1..4 (default 4): one force evaluation per step. Start-up: the first k-1 steps
// are classical Runge–Kutta steps (order 4), which supply the past derivatives that AB-k
// needs without lowering its global order (tested: observed order k on free vibration).
// Linear stability: AB3 and AB4 are stable on the imaginary axis for |omega dtau| below
// about 0.72 and 0.43; `stability_limit` reports the bound so a tool can warn before a run.
// Method::Exponential (integrate/detail/exponential.hpp) integrates the linear part exactly instead
// and has no such bound.
#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <functional>
#include <string>

#include "aero/aero_model.hpp"

namespace taifun::structure {
class ModalSystem;
}

namespace taifun::integrate {

enum class Method {
  AdamsBashforth,  // explicit AB-k on the whole right-hand side (thesis 4.1)
  Exponential,     // ETD-AB-k: linear part exact, the rest explicit (docs/integration.md)
};
// Every value, in the order of the input's `Integration method` words.
inline constexpr std::array<Method, 2> kMethods = {Method::AdamsBashforth, Method::Exponential};
std::string to_string(Method m);  // "adams-bashforth", "exponential" (a switch without default)

struct IntegratorOptions {
  double dtau = 1e-3;    // Delta tau [-]
  double max_tau = 1.0;  // end of the run [-]
  double tau0 = 0.0;     // start time [-]
  int order = 4;         // Adams–Bashforth order 1..4
  Method method = Method::AdamsBashforth;
  // Exponential along a trajectory: the linear part is rebuilt when the instantaneous
  // aerodynamic operators moved by more than this (relative, Frobenius norm) from the ones it
  // was built with; in between the difference is explicit (part of N).
  double flow_tolerance = 1e-2;
  double divergence_bound = 100.;  // |w/h| bound (upper estimate sum |q_k| max|psi_k|)

  // Throws Error(Input, "<field>", "<rule>") naming the first bad field (order, dtau as the
  // input's "Integration order" and "Delta tau"); both integrators call it before any work.
  void validate() const;
};

enum class Status { Completed, Diverged, Stopped };
std::string to_string(Status s);

struct RunSummary {
  Status status = Status::Completed;
  std::size_t steps = 0;           // steps taken
  double tau_end = 0.0;            // time of the last accepted state
  std::string message;             // why it ended
  std::size_t linear_updates = 0;  // Exponential: builds of exp(hA) and the phi-functions
};

// Receives every accepted state (step 0 is the initial state). Returning false stops the run
// (status Stopped), e.g. when the oscillation analysis has identified the motion.
using StepObserver = std::function<bool(std::size_t step, double tau, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& qdot)>;
// Optional flow schedule (trajectory): flow conditions at tau, applied before each step.
using FlowSchedule = std::function<aero::FlowState(double tau)>;

// Number of steps to reach max_tau (rounded to the nearest whole step).
std::size_t step_count(const IntegratorOptions& o);

// Largest |omega dtau| on the imaginary axis inside the AB stability region of `order`
// (0 for orders 1 and 2, whose regions do not contain the imaginary axis).
double stability_limit(int order);

namespace detail {
// End of a step: divergence check (status Diverged), then the observer (status Stopped).
// Returns false when the run ends here; fills `summary`.
bool accept_state(const structure::ModalSystem& system, const IntegratorOptions& o, std::size_t n,
                  double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  const StepObserver& observer, RunSummary& summary);
}  // namespace detail

// Marches the modal system (structure/modal_system.hpp: a PlateModel, or any other structural
// model) with the aerodynamic model, by options.method.
RunSummary integrate(const structure::ModalSystem& system, aero::AeroModel& aero,
                     const aero::FlowState& flow, const IntegratorOptions& options,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                     const StepObserver& observer, const FlowSchedule& schedule = {});

}  // namespace taifun::integrate
