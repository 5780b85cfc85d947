#include "run/auto_step.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "aero/flow_direction.hpp"
#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "integrate/integrate.hpp"
#include "run/memory_check.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"

namespace taifun::integrate {

namespace {

// max |s| of the linearized system at `flow`: structure plus the instantaneous aerodynamic
// operators (piston theory's exactly; potential flow's piston-like S and D).
double fastest(const input::Configuration& c, const structure::PlateModel& p,
               const aero::FlowState& f) {
  Eigen::MatrixXd Ks = Eigen::MatrixXd::Zero(p.size(), p.size()), Cs = Ks;
  if (c.aero.kind == aero::ModelKind::Piston) {
    double ks = 0, cs = 0;
    aero::piston_coefficients(c.aero.piston, f, ks, cs);
    Ks = ks * aero::flow_slope(*p.panel_basis(), c.aero.piston.flow_angle);
    Cs = cs * p.mass();
  } else if (c.aero.kind == aero::ModelKind::Potential) {
    input::Configuration cm = c;
    cm.aero.flow.mach = f.mach;
    cm.integrator.dtau = 1.0;  // the kernels' grid is not used here
    Eigen::MatrixXd S, D;
    aero::piston_matrices(input::admittance_spec(cm), S, D);
    Ks = f.lambda * S;
    Cs = std::sqrt(f.lambda * f.mu) * D;
  }
  return stability::eigenvalues(p, Ks, Cs).cwiseAbs().maxCoeff();
}

}  // namespace

std::string AutoStep::describe() const {
  const bool memory_decides = memory > 0 && memory < integrator;
  return fmt::format(
      "Delta tau = 'auto': {:.4g} ({}, at M = {:.4g}, lambda = {:.4g}, mu = {:.4g}; the {} "
      "allows {:.4g})",
      dtau,
      memory_decides ? "the memory quadrature, every mode's growth rate within 1e-5 of its "
                       "frequency"
                     : fmt::format("the integrator, omega_max dtau = {:g}", kAutoOmegaStep),
      flow.mach, flow.lambda, flow.mu, memory_decides ? "integrator" : "memory quadrature",
      memory_decides ? integrator : memory);
}

AutoStep auto_time_step(const input::Configuration& c,
                        const std::shared_ptr<const trajectory::Trajectory>& t) {
  const int order = c.integrator.order;
  const bool ab = c.integrator.method == Method::AdamsBashforth;
  if (ab && stability_limit(order) <= 0)
    throw Error(ErrorKind::Input, "Delta tau",
                fmt::format("'auto' with Adams-Bashforth order {} (no stability region on the "
                            "imaginary axis): use order 3 or 4, or the exponential method",
                            order));
  const structure::PlateModel p(c.plate);
  const double max_tau = c.integrator.max_tau;
  // The flow states: the case's, or samples of the trajectory (its rows inside the run and 64
  // points evenly in tau, with the case's interpolation).
  std::vector<aero::FlowState> states;
  if (t && c.trajectory.enabled) {
    const auto kind = c.trajectory.polynomial_interpolation ? trajectory::Interpolation::Lagrange
                                                            : trajectory::Interpolation::Linear;
    std::vector<double> taus;
    for (double tau : t->tau)
      if (tau <= max_tau) taus.push_back(tau);
    for (int i = 0; i <= 64; ++i) taus.push_back(max_tau * i / 64.0);
    for (double tau : taus) {
      const trajectory::Point pt = trajectory::at(*t, tau, kind);
      states.push_back({pt.mach, pt.lambda, t->mu.empty() ? c.aero.flow.mu : pt.mu});
    }
  } else {
    states.push_back(c.aero.flow);
  }
  AutoStep best;
  best.dtau = std::numeric_limits<double>::infinity();
  for (const aero::FlowState& f : states) {
    const double w = fastest(c, p, f);
    double integ = w > 0 ? kAutoOmegaStep / w : 1e-2;
    if (ab) integ = std::min(integ, kAutoStabilityShare * stability_limit(order) / w);
    double mem = 0;
    if (c.aero.kind == aero::ModelKind::Potential && f.mach > 1 && f.lambda > 0 && f.mu > 0) {
      input::Configuration cm = c;
      cm.aero.flow.mach = f.mach;
      cm.integrator.dtau = integ;  // memory_step varies the grid itself
      mem = memory_step(p, input::admittance_spec(cm), f, kMemoryAutoError, integ);
    }
    const double step = mem > 0 ? std::min(mem, integ) : integ;
    if (step < best.dtau) {
      best.dtau = step;
      best.memory = mem;
      best.integrator = integ;
      best.flow = f;
    }
  }
  return best;
}

std::string resolve_auto_step(input::Configuration& c,
                              const std::shared_ptr<const trajectory::Trajectory>& t) {
  if (!c.dtau_auto) return {};
  const AutoStep s = auto_time_step(c, t);
  c.integrator.dtau = s.dtau;
  c.aero.potential.dtau = s.dtau;
  return s.describe();
}

}  // namespace taifun::integrate
