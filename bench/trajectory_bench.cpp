// Per-step cost of potential flow along a trajectory against the constant-flow model of the
// same case (issue: at most ~3x). 2-D pinned panel, mu = 0.1, lambda = 20, dtau = 0.3/omega_max
// (4 modes: ds = 0.0067), linear structure; the trajectory runs M from 1.20 to 1.22 over tau = 4
// (the rate of appendix C near M = 1.2, 0.005 per unit tau), the constant case stays at M = 1.2.
// Arguments: modes, moment order (-1: adaptive, the default), s-grid / ds (trajectory). Run:
// build/trajectory_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <memory>

#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "aero/potential_trajectory.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

using namespace taifun;

namespace {

constexpr double kLambda = 20, kMu = 0.1, kTau = 4.0;
// AB4-stable step: |omega_max| dtau = 0.3 (omega_max = pi^2 n^2).
double step(int n) { return 0.3 / (9.8696044 * n * n); }

structure::PlateModel panel(int n) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.modes_x = n;
  s.nonlinear = false;
  return structure::PlateModel(s);
}

aero::AdmittanceSpec spec(double mach, int n, double ds) {
  aero::AdmittanceSpec a;
  a.mach = mach;
  a.modes_x = n;
  a.ds = ds;
  return a;
}

void march(benchmark::State& state, aero::AeroModel& model, const structure::PlateModel& p,
           const integrate::FlowSchedule& schedule) {
  integrate::IntegratorOptions o;
  o.dtau = step(p.size());
  o.max_tau = kTau;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  v0(0) = 0.01;
  std::size_t steps = 0;
  for (auto _ : state) {
    const auto s = integrate::integrate(p, model, {1.2, kLambda, kMu}, o, q0, v0, {}, schedule);
    steps += s.steps;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));  // items/s = steps per second
}

// M(tau) of the trajectory runs.
aero::FlowState along_path(double tau) { return {1.2 + 0.02 * tau / kTau, kLambda, kMu}; }

// The constant-flow model at M = 1.2 with the table at the run's ds.
std::unique_ptr<aero::AeroModel> constant_model(int n) {
  const double ds = aero::aerodynamic_step(step(n), {1.2, kLambda, kMu});
  auto t =
      std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(spec(1.2, n, ds)));
  aero::PotentialFlowOptions po;
  po.dtau = step(n);
  return aero::make_potential(t, po);
}

// The trajectory model: moment order (-1 adaptive) and the s-grid as a multiple of the run's
// ds (2: what 'Set delta s' with twice the step gives -- half the samples).
std::unique_ptr<aero::AeroModel> trajectory_model(int n, int order, int grid) {
  const double h = grid * aero::trajectory_grid_spacing(step(n), kLambda, kMu);
  aero::MachNodeTables nodes;
  for (double m : aero::mach_nodes(1.2, 1.22, {}, 0.1)) {
    nodes.mach.push_back(m);
    nodes.tables.push_back(
        std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(spec(m, n, h))));
  }
  aero::TrajectoryFlowOptions to;
  to.moment_order = order;
  return aero::make_potential_trajectory(nodes, to);
}

void constant_flow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const structure::PlateModel p = panel(n);
  auto model = constant_model(n);
  march(state, *model, p, {});
}

void trajectory_flow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const structure::PlateModel p = panel(n);
  auto model =
      trajectory_model(n, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  march(state, *model, p, along_path);
}

// Both models in alternation, so that the ratio is immune to the machine's drift (shared
// virtual machines change speed by tens of percent between runs). Arguments as above.
void ratio(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const structure::PlateModel p = panel(n);
  auto constant = constant_model(n);
  auto along =
      trajectory_model(n, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  integrate::IntegratorOptions o;
  o.dtau = step(n);
  o.max_tau = kTau;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  v0(0) = 0.01;
  const integrate::FlowSchedule schedule = along_path;
  double tc = 0, tt = 0;
  std::size_t steps = 0;
  for (auto _ : state) {
    auto a = std::chrono::steady_clock::now();
    steps += integrate::integrate(p, *constant, {1.2, kLambda, kMu}, o, q0, v0, {}).steps;
    auto b = std::chrono::steady_clock::now();
    integrate::integrate(p, *along, {1.2, kLambda, kMu}, o, q0, v0, {}, schedule);
    auto c = std::chrono::steady_clock::now();
    tc += std::chrono::duration<double>(b - a).count();
    tt += std::chrono::duration<double>(c - b).count();
  }
  state.counters["us_step_const"] = 1e6 * tc / static_cast<double>(steps);
  state.counters["us_step_traj"] = 1e6 * tt / static_cast<double>(steps);
  state.counters["ratio"] = tt / tc;
}

}  // namespace

BENCHMARK(ratio)
    ->Args({4, -1, 1})
    ->Args({4, 3, 1})
    ->Args({4, -1, 2})
    ->Args({12, -1, 1})
    ->Args({12, 3, 1})
    ->Args({12, -1, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(constant_flow)->Arg(4)->Arg(12)->Unit(benchmark::kMillisecond);
BENCHMARK(trajectory_flow)
    ->Args({4, -1, 1})
    ->Args({4, 3, 1})
    ->Args({4, 2, 1})
    ->Args({4, 3, 2})
    ->Args({12, -1, 1})
    ->Args({12, 3, 1})
    ->Args({12, 2, 1})
    ->Args({12, 3, 2})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
