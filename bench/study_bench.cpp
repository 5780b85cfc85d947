// Wall time of one automatic critical-value search (2-D pinned panel, piston theory, 6 modes,
// M = 2, mu = 0.01, both cores) and the number of runs it needed. Run: build/study_bench
#include <benchmark/benchmark.h>

#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "study/study.hpp"

using namespace taifun;

static void BM_CriticalSearch_2DPinnedPiston6(benchmark::State& state) {
  const std::string text =
      "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Mach number = 2\nDensity ratio = 0.01\nNumber of modes = 6\nNonlinear = .true.\n"
      "Zero edge displacement = .true.\nDelta tau = 0.0002\nMax tau = 100\n"
      "Initial velocity (1) = 0.001\nOutput to file = .false.\nAnalyse solution = .true.\n"
      "Analyse sol. at point = 3\nMin. stable amplitudes = 20\nAnalysis increment = 250\n"
      "Automatic adjustment = .true.\nLower range value = 600\nUpper range value = 650\n"
      "Expand upper range by = 50\nRange precision = 0.5\nKeep interim solutions = .false.\n";
  const input::ParameterSet p = input::ParameterSet::parse(text, "bench.inp");
  const input::Configuration c = input::configure(p);
  Log log("bench", false);
  study::StudyOptions so;
  so.run.progress = false;
  std::size_t runs = 0;
  double critical = 0;
  for (auto _ : state) {
    const study::AdjustmentResult r = study::run_adjustment(p, c, text, log, so);
    runs = r.runs.size();
    critical = r.critical;
  }
  state.counters["runs"] = static_cast<double>(runs);
  state.counters["lambda_crit"] = critical;
}
BENCHMARK(BM_CriticalSearch_2DPinnedPiston6)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
