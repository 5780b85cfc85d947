#include "integrate/integrate.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "core/error.hpp"
#include "integrate/detail/exponential.hpp"
#include "structure/modal_system.hpp"

namespace taifun::integrate {

namespace {
// Adams–Bashforth weights b_i of f_{n-i}, i = 0..k-1.
constexpr std::array<std::array<double, 4>, 4> kWeights = {{
    {1.0, 0.0, 0.0, 0.0},
    {3.0 / 2.0, -1.0 / 2.0, 0.0, 0.0},
    {23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0, 0.0},
    {55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0},
}};
}  // namespace

std::string to_string(Status s) {
  switch (s) {
    case Status::Completed:
      return "completed";
    case Status::Diverged:
      return "diverged";
    case Status::Stopped:
      return "stopped";
  }
  return "?";
}

std::string to_string(Method m) {
  switch (m) {
    case Method::AdamsBashforth:
      return "adams-bashforth";
    case Method::Exponential:
      return "exponential";
  }
  return "?";
}

namespace detail {
bool accept_state(const structure::ModalSystem& system, const IntegratorOptions& o, std::size_t n,
                  double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  const StepObserver& observer, RunSummary& summary) {
  summary.steps = n;
  summary.tau_end = tau;
  const double bound = system.deflection_bound(q);
  if (!q.allFinite() || !v.allFinite() || bound > o.divergence_bound) {
    summary.status = Status::Diverged;
    summary.message = !q.allFinite() || !v.allFinite()
                          ? "non-finite state at tau = " + std::to_string(tau)
                          : "|w/h| bound " + std::to_string(bound) + " exceeds " +
                                std::to_string(o.divergence_bound) +
                                " at tau = " + std::to_string(tau);
    if (observer) observer(n, tau, q, v);
    return false;
  }
  if (observer && !observer(n, tau, q, v)) {
    summary.status = Status::Stopped;
    summary.message = "stopped by observer at tau = " + std::to_string(tau);
    return false;
  }
  return true;
}
}  // namespace detail

std::size_t step_count(const IntegratorOptions& o) {
  return static_cast<std::size_t>(std::llround((o.max_tau - o.tau0) / o.dtau));
}

double stability_limit(int order) {
  // Intersection of the boundary locus with the imaginary axis (standard values).
  switch (order) {
    case 3:
      return 0.7236;
    case 4:
      return 0.4294;
    default:
      return 0.0;
  }
}

void IntegratorOptions::validate() const {
  if (order < 1 || order > 4) throw Error(ErrorKind::Input, "Integration order", "must be 1..4");
  if (!(dtau > 0)) throw Error(ErrorKind::Input, "Delta tau", "must be > 0");
  if (std::isnan(tau0) || std::isinf(tau0))
    throw Error(ErrorKind::Input, "tau0", fmt::format("must be finite (got {})", tau0));
  if (!(max_tau >= tau0))
    throw Error(ErrorKind::Input, "max_tau",
                fmt::format("must be >= tau0 = {} (got {})", tau0, max_tau));
  if (!(flow_tolerance >= 0))
    throw Error(ErrorKind::Input, "flow_tolerance",
                fmt::format("must be >= 0 (got {})", flow_tolerance));
  if (!(divergence_bound > 0))
    throw Error(ErrorKind::Input, "divergence_bound",
                fmt::format("must be > 0 (got {})", divergence_bound));
}

RunSummary integrate(const structure::ModalSystem& system, aero::AeroModel& aero,
                     const aero::FlowState& flow, const IntegratorOptions& o,
                     const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
                     const StepObserver& observer, const FlowSchedule& schedule) {
  if (o.method == Method::Exponential)
    return integrate_exponential(system, aero, flow, o, q0, qdot0, observer, schedule);
  const int N = system.size();
  o.validate();
  if (q0.size() != N || qdot0.size() != N)
    throw Error(ErrorKind::Internal, "integrate", "initial state has the wrong size");

  // Pre-multiplied operators: the step loop does matrix-vector products only.
  const Eigen::MatrixXd Minv = system.mass().llt().solve(Eigen::MatrixXd::Identity(N, N));
  const Eigen::MatrixXd aK = Minv * system.stiffness();
  const Eigen::MatrixXd aC = Minv * system.damping();
  const Eigen::VectorXd aF = Minv * system.load();

  Eigen::VectorXd q = q0, v = qdot0, fnl(N), fa(N), rhs(N);
  std::array<Eigen::VectorXd, 4> dq, dv;  // ring of past derivatives
  for (auto& x : dq) x.setZero(N);
  for (auto& x : dv) x.setZero(N);
  Eigen::VectorXd sq(N), sv(N), kq(N), kv(N), accq(N), accv(N);  // Runge–Kutta start-up

  // v' at (t, x, y): no allocation (all buffers preallocated).
  auto acceleration = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                          Eigen::VectorXd& out) {
    system.nonlinear_force(x, fnl);
    aero.force(t, x, y, fa);
    rhs = fnl + fa;
    out.noalias() = aF - aK * x;
    out.noalias() -= aC * y;
    out.noalias() -= Minv * rhs;
  };

  RunSummary summary;
  const std::size_t nsteps = step_count(o);
  double tau = o.tau0;
  aero.init(schedule ? schedule(tau) : flow, tau, q, v);
  if (observer && !observer(0, tau, q, v)) {
    summary.status = Status::Stopped;
    summary.message = "stopped by observer at tau = 0";
    return summary;
  }
  const double h = o.dtau;
  for (std::size_t n = 0; n < nsteps; ++n) {
    if (schedule) aero.set_flow(schedule(tau));
    // Derivative at the accepted state (tau_n, q_n, v_n); then the state enters the memory.
    const int slot = static_cast<int>(n % 4);
    dq[slot] = v;
    acceleration(tau, q, v, dv[slot]);
    aero.commit(tau, q, v);
    if (static_cast<int>(n) + 1 < o.order) {
      // Start-up: classical Runge–Kutta (order 4) until k past derivatives exist, so the
      // global order of AB-k is not spoiled by a low-order first step. Its stages see the
      // memory as of tau_n.
      accq = dq[slot];
      accv = dv[slot];
      const double c[3] = {0.5, 0.5, 1.0}, wgt[3] = {2.0, 2.0, 1.0};
      kq = dq[slot];
      kv = dv[slot];
      for (int st = 0; st < 3; ++st) {
        sq = q + (c[st] * h) * kq;
        sv = v + (c[st] * h) * kv;
        kq = sv;
        acceleration(tau + c[st] * h, sq, sv, kv);
        accq += wgt[st] * kq;
        accv += wgt[st] * kv;
      }
      q.noalias() += (h / 6.0) * accq;
      v.noalias() += (h / 6.0) * accv;
    } else {
      const auto& b = kWeights[o.order - 1];
      for (int i = 0; i < o.order; ++i) {
        const int s = static_cast<int>((n + 4 - i) % 4);
        q.noalias() += (h * b[i]) * dq[s];
        v.noalias() += (h * b[i]) * dv[s];
      }
    }
    tau = o.tau0 + static_cast<double>(n + 1) * o.dtau;
    if (!detail::accept_state(system, o, n + 1, tau, q, v, observer, summary)) return summary;
  }
  summary.message = "reached Max tau = " + std::to_string(tau);
  return summary;
}

}  // namespace taifun::integrate
