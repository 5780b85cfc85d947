// Cost of potential-flow time marching: 2-D pinned panel, 12 modes, M = 1.2,
// lambda = 30, mu = 0.1, tau = 10, membrane forces on (the nonlinear runs a user makes; the
// linear panel with --benchmark_filter=Linear).
//  (a) BM_OldScheme: Adams-Bashforth 4 with the direct convolution at its largest stable step;
//  (b) BM_NewScheme/40: ETD-AB4 with the fast convolution at the largest step that meets the
//      accuracy goal for this case (growth rate within 0.5 % of the p-method,
//      docs/integration.md), and at 2e-3, 1e-3 (argument: step in 1e-4);
//  (c) BM_Piston: piston theory, ETD-AB4, at the same steps (the cost ratio (b)/(c)).
// BM_Convolution(n, K, B): one push + evaluate of the memory sum alone (B = 0 direct), the
// measurements behind MemoryConvolution::preferred_block.
// Run: build/marching_bench --benchmark_repetitions=5 (tables are built outside the timing).
// Measured (CPU time, median of 5, shared 2-core machine; docs/integration.md): (a) 1486 ms,
// (b) 14.4 ms at 4e-3 (103x), 52.5 ms at 1e-3 (28x); potential/piston 2.25 at 4e-3, 2.24 at 1e-3.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "aero/detail/convolution.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

using namespace taifun;

namespace {

constexpr double kMach = 1.2, kLambda = 30, kMu = 0.1, kTau = 10;
constexpr int kModes = 12;
// AB4 needs |s| dtau < 0.43 for the largest eigenvalue s ~ (12 pi)^2 = 1421 (2-D pinned):
// 3.0e-4 is the largest stable step (3.1e-4 diverges, measured).
constexpr double kOldStep = 3.0e-4;
// ETD-AB4 with the corrected memory quadrature: the growth rate of this case (linear panel,
// p-method 0.456151) is +0.009 % off at 4e-3 and +3.2 % at 8e-3 (docs/integration.md): 4e-3
// is the largest step measured that meets 0.5 %.
constexpr double kNewStep = 4.0e-3;

structure::PlateModel panel(bool nonlinear) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.modes_x = kModes;
  s.nonlinear = nonlinear;
  return structure::PlateModel(s);
}

std::shared_ptr<const aero::AdmittanceTable> table(double dtau) {
  aero::AdmittanceSpec a;
  a.mach = kMach;
  a.modes_x = kModes;
  a.ds = aero::aerodynamic_step(dtau, {kMach, kLambda, kMu});
  return std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(a));
}

void run(benchmark::State& state, aero::AeroModel& model, const structure::PlateModel& p,
         integrate::Method method, double dtau) {
  integrate::IntegratorOptions o;
  o.method = method;
  o.order = 4;
  o.dtau = dtau;
  o.max_tau = kTau;
  o.divergence_bound = 1e6;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  v0(0) = 0.01;
  std::size_t steps = 0;
  for (auto _ : state) {
    const auto s = integrate::integrate(p, model, {kMach, kLambda, kMu}, o, q0, v0, {}, {});
    if (s.status != integrate::Status::Completed) state.SkipWithError(s.message.c_str());
    steps += s.steps;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));  // items/s = steps per second
}

void potential(benchmark::State& state, bool nonlinear, integrate::Method method, double dtau,
               int block) {
  const structure::PlateModel p = panel(nonlinear);
  aero::PotentialFlowOptions po;
  po.dtau = dtau;
  po.convolution_block = block;
  auto model = aero::make_potential(table(dtau), po);
  run(state, *model, p, method, dtau);
}

// Steps in units of 1e-4 (benchmark arguments are integers).
double arg_step(const benchmark::State& state) {
  return 1e-4 * static_cast<double>(state.range(0));
}

void BM_OldScheme(benchmark::State& state) {
  potential(state, true, integrate::Method::AdamsBashforth, kOldStep, 0);
}
void BM_NewScheme(benchmark::State& state) {
  potential(state, true, integrate::Method::Exponential, arg_step(state), -1);
}
void BM_NewSchemeDirect(benchmark::State& state) {
  potential(state, true, integrate::Method::Exponential, arg_step(state), 0);
}
void BM_Piston(benchmark::State& state) {
  const structure::PlateModel p = panel(true);
  auto model = aero::make_piston(p);
  run(state, *model, p, integrate::Method::Exponential, arg_step(state));
}
void BM_LinearNewScheme(benchmark::State& state) {
  potential(state, false, integrate::Method::Exponential, arg_step(state), -1);
}
void BM_LinearPiston(benchmark::State& state) {
  const structure::PlateModel p = panel(false);
  auto model = aero::make_piston(p);
  run(state, *model, p, integrate::Method::Exponential, arg_step(state));
}

// kNewStep, and 1e-3 (the step where the table 5.4 cases meet 0.5 %) and 2e-3.
void new_steps(benchmark::internal::Benchmark* b) {
  for (int a : {static_cast<int>(kNewStep * 1e4 + 0.5), 20, 10}) b->Arg(a);
}

BENCHMARK(BM_OldScheme)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewScheme)->Apply(new_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Piston)->Apply(new_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NewSchemeDirect)->Apply(new_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LinearNewScheme)->Apply(new_steps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LinearPiston)->Apply(new_steps)->Unit(benchmark::kMillisecond);

// One step of the memory sum: push a state, evaluate.
void BM_Convolution(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), K = static_cast<int>(state.range(1));
  const int block = static_cast<int>(state.range(2)), w = 2 * n;
  aero::MemoryConvolution::RowMat G(n, static_cast<Eigen::Index>(K) * w);
  for (Eigen::Index j = 0; j < G.rows(); ++j)
    for (Eigen::Index c = 0; c < G.cols(); ++c)
      G(j, c) = std::sin(0.1 * static_cast<double>(c) + static_cast<double>(j));
  aero::MemoryConvolution conv(G, w, block);
  std::vector<double> x(static_cast<std::size_t>(w)), out(static_cast<std::size_t>(n));
  double t = 0;
  for (auto _ : state) {
    for (int i = 0; i < w; ++i) x[static_cast<std::size_t>(i)] = std::sin(t + i);
    t += 0.01;
    conv.push(x.data());
    conv.evaluate(out.data());
    benchmark::DoNotOptimize(out.data());
  }
}
void conv_args(benchmark::internal::Benchmark* b) {
  for (int n : {4, 12})
    for (int K : {16, 32, 64, 128, 346, 1155, 3000})
      for (int B : {0, 8, 16, 32, 64, 128})
        if (B == 0 || 2 * B <= K) b->Args({n, K, B});
}
BENCHMARK(BM_Convolution)->Apply(conv_args);

}  // namespace

BENCHMARK_MAIN();
