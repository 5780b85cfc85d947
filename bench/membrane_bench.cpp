// Cost of the von Kármán membrane force (docs/structure.md, "Cost of the membrane force"), old
// (tensor) and new (grid) side by side in one run, against the linear step of the same march.
// Square pinned plate, piston theory (M = 2, lambda = 800, mu = 0.1), immovable edges,
// ETD-AB4 (taifun-run's default), dtau = 5e-4; q1(0) = 0.1.
//  BM_Step/<evaluation>/<mx>/<my>: the per-step cost of the march (the thread's CPU time from
//     step 1 to the last step, taken in the observer: the set-up, phi-functions and the tensor
//     build excluded), evaluation 0 = linear plate, 1 = tensor, 2 = grid. Counters:
//     us_per_step, membrane_bytes.
//  BM_Force/<evaluation>/<mx>/<my>: one force evaluation alone (the cost model's data).
// Run: build/membrane_bench (the 16 x 6 tensor takes ~30 s and 0.5 GB to build, once).
#include <benchmark/benchmark.h>

#include <time.h>

#include <map>
#include <memory>
#include <tuple>

#include "aero/aero_model.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

using namespace taifun;

namespace {

constexpr double kDtau = 5e-4;

structure::PlateSpec square(int mx, int my, int evaluation) {
  structure::PlateSpec s;
  s.edges = modes::Edge::Pinned;
  s.aspect_ratio = 1.0;
  s.modes_x = mx;
  s.modes_y = my;
  s.poisson = 0.3;
  s.immovable_edges = true;
  s.nonlinear = evaluation > 0;
  s.membrane =
      evaluation == 1 ? structure::MembraneEvaluation::Tensor : structure::MembraneEvaluation::Grid;
  return s;
}

// Plate models are built once per configuration (the tensor's build is the slow part).
const structure::PlateModel& plate(int mx, int my, int evaluation) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<structure::PlateModel>> cache;
  auto& p = cache[{mx, my, evaluation}];
  if (!p) p = std::make_unique<structure::PlateModel>(square(mx, my, evaluation));
  return *p;
}

void BM_Step(benchmark::State& state) {
  const int evaluation = static_cast<int>(state.range(0));
  const int mx = static_cast<int>(state.range(1)), my = static_cast<int>(state.range(2));
  const structure::PlateModel& p = plate(mx, my, evaluation);
  auto aero = aero::make_piston(p);
  // 2000 steps; the tensor's 16 x 6 step takes ~20 ms: 200 there.
  const int steps = evaluation == 1 && p.size() > 40 ? 200 : 2000;
  integrate::IntegratorOptions o;
  o.method = integrate::Method::Exponential;
  o.dtau = kDtau;
  o.max_tau = steps * kDtau;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 0.1;
  // The thread's CPU time (the machine is shared: wall time counts the other processes).
  auto cpu = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  double first = 0, per_step = 0;
  for (auto _ : state) {
    auto observer = [&](std::size_t n, double, const Eigen::VectorXd&, const Eigen::VectorXd&) {
      if (n == 1) first = cpu();
      if (n == static_cast<std::size_t>(steps)) per_step = (cpu() - first) / (steps - 1);
      return true;
    };
    auto s = integrate::integrate(p, *aero, {2.0, 800.0, 0.1}, o, q0, v0, observer);
    benchmark::DoNotOptimize(s.tau_end);
    state.SetIterationTime(per_step);
  }
  state.counters["us_per_step"] = per_step * 1e6;
  state.counters["membrane_bytes"] =
      p.membrane() ? static_cast<double>(p.membrane()->bytes()) : 0.0;
}

void BM_Force(benchmark::State& state) {
  const int evaluation = static_cast<int>(state.range(0));
  const int mx = static_cast<int>(state.range(1)), my = static_cast<int>(state.range(2));
  const structure::PlateModel& p = plate(mx, my, evaluation);
  Eigen::VectorXd q(p.size()), f;
  for (int k = 0; k < p.size(); ++k) q(k) = 0.5 / (1 + k);
  for (auto _ : state) {
    p.nonlinear_force(q, f);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["model_cost"] = evaluation == 1 ? structure::tensor_cost(p.membrane_spec())
                                                 : structure::grid_cost(p.membrane_spec());
}

void sizes(benchmark::internal::Benchmark* b, bool with_linear) {
  for (auto [mx, my] : {std::pair{6, 3}, {12, 3}, {12, 5}, {16, 6}})
    for (int e = with_linear ? 0 : 1; e <= 2; ++e) b->Args({e, mx, my});
}

}  // namespace

BENCHMARK(BM_Step)
    ->Apply([](benchmark::internal::Benchmark* b) { sizes(b, true); })
    ->ArgNames({"eval", "mx", "my"})
    ->UseManualTime()
    ->Iterations(2)
    ->Unit(benchmark::kMicrosecond);

// The cost model's data: small and mid sizes, square-ish and elongated mode sets.
BENCHMARK(BM_Force)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (auto [mx, my] : {std::pair{1, 1}, {2, 1}, {2, 2}, {3, 2}, {3, 3}, {4, 2}, {4, 3}, {5, 3},
                            {4, 4}, {6, 2}, {6, 3}, {8, 2}, {5, 4}, {8, 3}, {12, 1}, {12, 2}, {12, 3},
                            {8, 5}, {12, 5}, {16, 6}})
        for (int e = 1; e <= 2; ++e) b->Args({e, mx, my});
    })
    ->ArgNames({"eval", "mx", "my"})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
