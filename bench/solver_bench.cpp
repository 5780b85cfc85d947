// Steps per second of the time marching (issue: 12-mode nonlinear piston run) and the cost of
// building the plate model. Run: build/solver_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

using namespace taifun;

namespace {
structure::PlateSpec panel(double r, int nx, int ny) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = modes::Edge::Pinned;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = ny;
  s.nonlinear = true;
  s.immovable_edges = true;
  return s;
}

void march(benchmark::State& state, double r, int nx, int ny) {
  const structure::PlateModel p(panel(r, nx, ny));
  auto aero = aero::make_piston(p);
  integrate::IntegratorOptions o;
  o.dtau = 1e-4;
  o.max_tau = 1.0;  // 10^4 steps per iteration
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 0.1;
  for (auto _ : state) {
    auto s = integrate::integrate(p, *aero, {2.0, 1000.0, 0.02}, o, q0, v0, {});
    benchmark::DoNotOptimize(s.tau_end);
  }
  state.counters["steps/s"] = benchmark::Counter(
      static_cast<double>(integrate::step_count(o)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
}  // namespace

static void BM_Piston2D_12modes(benchmark::State& s) { march(s, 0.0, 12, 1); }
static void BM_PistonSquare_12x1(benchmark::State& s) { march(s, 1.0, 12, 1); }
static void BM_PistonSquare_6x3(benchmark::State& s) { march(s, 1.0, 6, 3); }
BENCHMARK(BM_Piston2D_12modes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PistonSquare_12x1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PistonSquare_6x3)->Unit(benchmark::kMillisecond);

// Potential flow: the memory convolution over s_max = M/(M-1) dominates the step. Same panel,
// thesis-like conditions (2-D pinned, mu = 0.1), dtau = 1e-4 (ds = dtau sqrt(lambda/mu)).
static void potential(benchmark::State& state, double mach, double lambda) {
  const structure::PlateModel p(panel(0.0, 12, 1));
  const aero::FlowState f{mach, lambda, 0.1};
  aero::AdmittanceSpec as;
  as.mach = mach;
  as.modes_x = 12;
  as.ds = aero::aerodynamic_step(1e-4, f);
  auto table = std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(as));
  aero::PotentialFlowOptions po;
  po.dtau = 1e-4;
  auto aero = aero::make_potential(table, po);
  integrate::IntegratorOptions o;
  o.dtau = 1e-4;
  o.max_tau = 0.2;  // 2000 steps per iteration
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 0.1;
  for (auto _ : state) {
    auto s = integrate::integrate(p, *aero, f, o, q0, v0, {});
    benchmark::DoNotOptimize(s.tau_end);
  }
  state.counters["steps/s"] = benchmark::Counter(
      static_cast<double>(integrate::step_count(o)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["memory_states"] = std::ceil(table->s_max / as.ds);
}
static void BM_Potential2D_12modes_M1_2(benchmark::State& s) { potential(s, 1.2, 30.0); }
static void BM_Potential2D_12modes_M1_8(benchmark::State& s) { potential(s, 1.8, 500.0); }
BENCHMARK(BM_Potential2D_12modes_M1_2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Potential2D_12modes_M1_8)->Unit(benchmark::kMillisecond);

static void BM_BuildSquare_12x1(benchmark::State& state) {
  for (auto _ : state) {
    structure::PlateModel p(panel(1.0, 12, 1));
    benchmark::DoNotOptimize(p.membrane());
  }
}
BENCHMARK(BM_BuildSquare_12x1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
