// Cost of a laminated panel against the isotropic one of the same size and basis (square,
// pinned, M = 2, mu = 0.1, immovable edges), single core:
//   - BM_BoundaryPoint: one taifun-boundary point (stability::flutter_boundary, the certified
//     p-method as the tool runs it, the potential-flow transform built in every call), piston
//     theory and potential flow;
//   - BM_LcoSteps: nonlinear time marching with potential flow (ETD-AB4, the fast memory
//     convolution, Delta tau = 5e-4 for all), tau 0..10 from w = 0.1 h in mode 1 at 1.04 times
//     the plate's own lambda_crit (the growing flutter that settles on the limit cycle of
//     tests/cli/laminate_lco_onset.sh); the admittance table is built outside the timing.
//     Counter us_per_step.
// Plates (range(0)): 0 isotropic (nu = 0.3), 1 the laminate of the LCO-onset test (D16 = 0.37,
// D26 = 0.14 D11, A16 = A26 = 0: banded Airy blocks), 2 the same with A16 = 1.0, A26 = 0.4
// (h^2/D11; an unbalanced stack: one dense Airy block). range(1): modes x (x 2 spanwise).
// Run: build/laminate_bench --benchmark_repetitions=3 (docs/structure.md "Laminated plates:
// cost" has the figures). Measured (CPU, median of 3, shared machine): boundary point laminate
// over isotropic 0.94-1.22 (piston 0.714/0.587 ms at 4 x 2, potential 189/194 ms at 8 x 2); LCO
// step 1.65/1.07 us at 4 x 2, 4.07/4.03 us at 8 x 2 (A16, A26 != 0: 1.78, 4.61 us).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>

#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "io/admittance_cache.hpp"
#include "run/case_run.hpp"
#include "run/simulation.hpp"
#include "stability/boundary.hpp"

using namespace taifun;

namespace {

std::string plate_lines(int plate) {
  if (plate == 0) return "Plate model = 'isotropic'\nPoisson ratio = 0.3\n";
  std::string s =
      "Plate model = 'laminate'\nLaminate D12 = 0.30\nLaminate D22 = 0.22\nLaminate D66 = 0.34\n"
      "Laminate D16 = 0.37\nLaminate D26 = 0.14\nLaminate A11 = 12\nLaminate A12 = 3.56\n"
      "Laminate A22 = 2.59\nLaminate A66 = 4.03\n";
  return s + (plate == 1 ? "Laminate A16 = 0\nLaminate A26 = 0\n"
                         : "Laminate A16 = 1.0\nLaminate A26 = 0.4\n");
}

input::Configuration make_case(int plate, int modes, const std::string& aero, double lambda) {
  const std::string text = plate_lines(plate) +
                           "Aspect ratio = 1\nBoundary constraints = 'pinned'\nNumber of modes = " +
                           std::to_string(modes) +
                           "\nSpanwise modes = 2\nNonlinear = .true.\nZero edge displacement = "
                           ".true.\nAerodynamic model = '" +
                           aero +
                           "'\nMach number = 2\nDensity ratio = 0.1\nDelta tau = 5e-4\n"
                           "Max tau = 10\nInitial displ. (1) = 0.1\nOutput to file = .false.\n"
                           "Lambda = " +
                           std::to_string(lambda) + "\n";
  return input::configure(input::ParameterSet::parse(text, "bench.inp"));
}

void BM_BoundaryPoint(benchmark::State& state, const std::string& aero) {
  const input::Configuration c =
      make_case(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), aero, 100);
  stability::BoundaryPoint b;
  for (auto _ : state) b = stability::flutter_boundary(c, {2.0}).front();
  state.counters["lambda_crit"] = b.lambda_crit;
  state.counters["found"] = b.found;
}

void BM_LcoSteps(benchmark::State& state) {
  const int plate = static_cast<int>(state.range(0)), modes = static_cast<int>(state.range(1));
  const double lc =
      stability::flutter_boundary(make_case(plate, modes, "potential", 100), {2.0}).front().lambda_crit;
  const input::Configuration c = make_case(plate, modes, "potential", 1.04 * lc);
  Log log("laminate_bench", false);
  integrate::AeroResources res;
  res.table = integrate::admittance_for(c, nullptr, io::CacheOptions{}, log, false);
  const integrate::Simulation sim = integrate::assemble(c, res);
  std::size_t steps = 0;
  double wmax = 0;
  for (auto _ : state) {
    Eigen::VectorXd q = sim.q0, v = sim.qdot0;
    const Eigen::RowVectorXd shape = sim.shapes.row(1);
    wmax = 0;
    const integrate::RunSummary s = integrate::integrate(
        *sim.plate, *sim.aero, sim.flow, sim.options, q, v,
        [&](std::size_t, double, const Eigen::VectorXd& qq, const Eigen::VectorXd&) {
          wmax = std::max(wmax, std::abs(shape.dot(qq)));
          return true;
        });
    if (s.status != integrate::Status::Completed) state.SkipWithError(s.message.c_str());
    steps += s.steps;
  }
  state.counters["lambda"] = 1.04 * lc;
  state.counters["max_w"] = wmax;
  state.counters["us_per_step"] = benchmark::Counter(
      1e-6 * static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
}

void plates(benchmark::internal::Benchmark* b) {
  b->ArgsProduct({{0, 1, 2}, {4, 8}})->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK_CAPTURE(BM_BoundaryPoint, piston, std::string("piston"))->Apply(plates);
BENCHMARK_CAPTURE(BM_BoundaryPoint, potential, std::string("potential"))->Apply(plates);
BENCHMARK(BM_LcoSteps)->Apply(plates);

BENCHMARK_MAIN();
