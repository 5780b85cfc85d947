// The linear flutter boundary (taifun-boundary's library call), single core:
//   - the p-method per boundary point, the certified onset (range(1) = 1, what
//     taifun-boundary runs) and the continuation tracker (range(1) = 0,
//     BoundaryOptions::certified = false) side by side: 2-D pinned, 8 modes, mu = 0.1,
//     M = 1.05 ... 3, and the thesis appendix D case (12 clamped modes, a/b = 1, M = 1.35),
//     the kernels and their (compressed) transform built in every call; piston theory with
//     12 x 3 modes (BM_Piston12x3: a/b = 1, where the tracker fails on the coincident natural
//     frequencies, and a/b = 0.5);
//   - the earlier p-method (damped fixed point per root, the exact-kernel Laplace
//     transform recomputed at every iterate, geometric scan and bisection), copied here as it
//     was, on the appendix C dip case (4 modes, M = 1.3) and 2-D clamped 8 modes at M = 1.2;
//   - BM_TimeMarchingSearch_AppendixD, the 100x criterion (boundary search against time
//     marching) in one run: the
//     time-marching critical-value search on the appendix D case (taifun-run's study: the
//     file's range, ETD integrator, Max tau = 60, admittance table cache warm, 1 thread), the
//     p-method with the exact transform as it was before the compressed one (node sums,
//     TrackOptions::confirm_convergence), and the p-method as taifun-boundary runs it, with the
//     transform built in the call (cold) and taken from a warm TransformCache (like the
//     search's table cache), and as a new process of taifun-boundary runs it with its
//     transform cache warm (the forms read from disk, no kernel evaluated: *_stored).
//     Counters: times (wall and process CPU, ms) and the ratios; search_over_pmethod is the
//     search over the warm p-method, search_over_pmethod_stored over the stored one.
// Where the time goes: docs/boundary.md, "Time per boundary point".
// Run: build/stability_bench (the time-marching search takes ~20 s; filter with
// --benchmark_filter=PMethod to leave it out).
#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "core/log.hpp"
#include "input/config.hpp"
#include "input/load_case.hpp"
#include "input/parameters.hpp"
#include "cache/policy.hpp"
#include "run/simulation.hpp"
#include "io/admittance_cache.hpp"
#include "stability/boundary.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"
#include "study/study.hpp"

using namespace taifun;
using cd = std::complex<double>;

namespace {

std::string potential_2d(const std::string& edges, int modes) {
  return "Aerodynamic model = 'potential'\nBoundary constraints = '" + edges +
         "'\nAspect ratio = 0\nDensity ratio = 0.1\nNumber of modes = " + std::to_string(modes) +
         "\nNonlinear = .false.\nOutput to file = .false.\n";
}

input::Configuration make_case(const std::string& text) {
  return input::configure(input::ParameterSet::parse(text, "bench.inp"));
}

// ---- the p-method as it was before issue 11 (lib/stability/potential.cpp, boundary.cpp) ----
std::vector<cd> old_roots(const structure::PlateModel& plate, const aero::AdmittanceKernels& k,
                          double lambda, double mu) {
  const int n = plate.size();
  const Eigen::MatrixXcd Minv = plate.mass().inverse().cast<cd>();
  const Eigen::MatrixXcd K = plate.stiffness().cast<cd>(), C = plate.damping().cast<cd>();
  const double c = std::sqrt(mu / lambda);
  const Eigen::VectorXd w = stability::natural_frequencies(plate);
  std::vector<cd> roots;
  for (int j0 = 0; j0 < n; ++j0) {
    cd p(0.0, w(j0));
    for (int it = 0; it < 300; ++it) {
      const Eigen::MatrixXcd A = Minv * (K + p * C + lambda * k.laplace(p * c));
      const Eigen::VectorXcd ev = linalg::complex_eigen(A, false).values;
      cd best = p;
      double bd = 1e300;
      for (int j = 0; j < n; ++j)
        for (double sg : {1.0, -1.0}) {
          const cd r = cd(0, sg) * std::sqrt(ev(j));
          if (std::abs(r - p) < bd) bd = std::abs(r - p), best = r;
        }
      const bool done = std::abs(best - p) < 1e-12 * std::abs(p);
      p = done ? best : 0.5 * (p + best);
      if (done) break;
    }
    roots.push_back(p);
  }
  return roots;
}

double old_boundary(const input::Configuration& c, double mach) {
  structure::PlateSpec ps = c.plate;
  ps.nonlinear = false;
  ps.pressure = 0;
  const structure::PlateModel plate(ps);
  input::Configuration cm = c;
  cm.aero.flow.mach = mach;
  aero::AdmittanceSpec s = integrate::admittance_spec(cm);
  s.ds = 0.01;
  s.nsteps = 0;
  const aero::AdmittanceKernels k(s);
  const double wmax = stability::natural_frequencies(plate).maxCoeff();
  auto growth = [&](double lambda, double* freq) {
    double g = -1e300;
    for (const auto& p : old_roots(plate, k, lambda, c.aero.flow.mu)) {
      if (!std::isfinite(std::abs(p)) || std::abs(p) > 10 * wmax) continue;
      if (p.real() > g) g = p.real(), *freq = std::abs(p.imag());
    }
    return g;
  };
  double f = 0, lo = 1.0;
  for (double hi = lo * 1.15; hi <= 1e5; lo = hi, hi *= 1.15) {
    if (growth(hi, &f) <= 0) continue;
    stability::OnsetOptions oo;
    oo.start = lo;
    oo.step = hi - lo;
    oo.limit = hi * (1 + 1e-12);
    oo.rel_tolerance = 1e-4;
    return stability::find_onset(growth, oo).value;
  }
  return 0;
}

const std::string kDip = std::string(TAIFUN_BENCH_SOURCE_DIR) + "/examples/appendix-c-dip.inp";
const std::string kAppD = std::string(TAIFUN_BENCH_SOURCE_DIR) + "/examples/appendix-d.inp";

// Wall and process CPU time of f() in seconds, the best of `repeats` runs.
template <class F>
std::pair<double, double> best_of(int repeats, F&& f) {
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  double wall = 1e300, proc = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu();
    f();
    proc = std::min(proc, cpu() - c0);
    wall = std::min(wall,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {wall, proc};
}

// The p-method with the exact transform as it ran before the compressed one (exact = true: the
// kernels and their node table built in the call, every Q^ a node sum, Newton's iterations
// confirmed), or as it runs now (for its counts).
stability::FlutterResult pmethod(const input::Configuration& c, bool exact) {
  structure::PlateSpec ps = c.plate;
  ps.nonlinear = false;
  ps.pressure = 0;
  const structure::PlateModel plate(ps);
  aero::AdmittanceSpec s = integrate::admittance_spec(c);
  s.ds = 0.01;
  s.nsteps = 0;
  const aero::AdmittanceKernels k(s);
  const aero::KernelTransform Q(k);
  const stability::BoundaryOptions bo;
  stability::TrackOptions t;
  t.lambda_start = 1.0;  // the tracker's start
  t.onset_from = 1.0;
  t.lambda_limit = bo.lambda_limit;
  t.rel_tolerance = bo.rel_tolerance;
  t.max_factor = bo.max_factor;
  t.confirm_convergence = exact;
  return stability::potential_flutter(
      plate, Q, c.aero.flow.mu, t,
      exact ? stability::TransformForm::Exact : stability::TransformForm::Compressed);
}

// A private temporary directory for a transform cache (removed by the caller).
std::string scratch_cache_dir() {
  std::string t = (std::filesystem::temp_directory_path() / "taifun-bench-XXXXXX").string();
  if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
  return t;
}

input::Configuration load(const std::string& file, const std::vector<std::string>& sets = {}) {
  Log log("bench", false);
  input::LoadOptions lo;
  lo.sets = sets;
  return input::load_case(file, lo, log).config;
}

}  // namespace

// range(1): 1 the certified onset, 0 the continuation tracker.
stability::BoundaryOptions method(const benchmark::State& state, int arg = 1) {
  stability::BoundaryOptions o;
  o.certified = state.range(arg) != 0;
  return o;
}

void counters(benchmark::State& state, const stability::BoundaryPoint& b) {
  state.counters["lambda_crit"] = b.lambda_crit;
  state.counters["branch"] = b.branch + 1;
  state.counters["steps"] = b.steps;
  state.counters["failed"] = b.failed;
  state.counters["certified_samples"] = b.certificate.samples;
  state.counters["evaluations"] = static_cast<double>(b.certificate.evaluations);
}

// state.range(0) = 100 M.
static void BM_PMethod_2DPinned8(benchmark::State& state) {
  const input::Configuration c = make_case(potential_2d("pinned", 8));
  const double mach = static_cast<double>(state.range(0)) / 100.0;
  const stability::BoundaryOptions o = method(state);
  stability::BoundaryPoint b;
  for (auto _ : state) b = stability::flutter_boundary(c, {mach}, o).front();
  counters(state, b);
}
BENCHMARK(BM_PMethod_2DPinned8)
    ->ArgsProduct({{105, 110, 120, 160, 200, 300}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

static void BM_PMethod_AppendixD(benchmark::State& state) {
  const input::Configuration c = load(kAppD);
  const stability::BoundaryOptions o = method(state, 0);
  stability::BoundaryPoint b;
  for (auto _ : state) b = stability::flutter_boundary(c, {1.35}, o).front();
  counters(state, b);
}
BENCHMARK(BM_PMethod_AppendixD)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same with the transform from a warm TransformCache (the time of the root finding alone,
// as in BM_TimeMarchingSearch_AppendixD's search_over_pmethod): for profiling the per-p work.
static void BM_PMethod_AppendixD_Warm(benchmark::State& state) {
  const input::Configuration c = load(kAppD);
  const stability::BoundaryOptions o = method(state, 0);
  stability::TransformCache cache;
  stability::BoundaryPoint b = stability::flutter_point(c, 1.35, o, &cache);
  for (auto _ : state) b = stability::flutter_point(c, 1.35, o, &cache);
  counters(state, b);
}
BENCHMARK(BM_PMethod_AppendixD_Warm)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Piston theory, 12 x 3 modes, pinned, mu = 0.01, M = 2: a/b = 1 (range(0) = 100: modes (m, n)
// and (n, m) have one frequency: the tracker fails, "modes 2 and 3 converged to the same
// root") and a/b = 0.5 (50).
static void BM_Piston12x3(benchmark::State& state) {
  const double r = static_cast<double>(state.range(0)) / 100.0;
  const input::Configuration c = make_case(
      "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = " +
      std::to_string(r) +
      "\nDensity ratio = 0.01\nNumber of modes = 12\nSpanwise modes = 3\nMach number = 2\n"
      "Nonlinear = .false.\nOutput to file = .false.\n");
  const stability::BoundaryOptions o = method(state);
  stability::BoundaryPoint b;
  for (auto _ : state) {
    try {
      b = stability::flutter_boundary(c, {2.0}, o).front();
    } catch (const Error&) {  // the tracker: exit 6
      b = stability::BoundaryPoint{};
      b.failed = true;
    }
  }
  counters(state, b);
}
BENCHMARK(BM_Piston12x3)->ArgsProduct({{100, 50}, {0, 1}})->Unit(benchmark::kMillisecond);

// A new process's call with the transform cache warm: the forms from disk into an empty
// TransformCache at every iteration (what a cold taifun-boundary run costs after the first).
static void BM_PMethod_AppendixD_Stored(benchmark::State& state) {
  const input::Configuration c = load(kAppD);
  const std::string dir = scratch_cache_dir();
  io::CacheOptions co;
  co.dir = dir;
  const std::shared_ptr<stability::TransformStore> store = integrate::transform_store(co);
  stability::BoundaryPoint b;
  {
    stability::TransformCache fill(store);
    b = stability::flutter_point(c, 1.35, {}, &fill);
  }
  int rules = 0;
  for (auto _ : state) {
    stability::TransformCache fresh(store);
    b = stability::flutter_point(c, 1.35, {}, &fresh);
    rules = fresh.rules_built();
  }
  std::filesystem::remove_all(dir);
  state.counters["lambda_crit"] = b.lambda_crit;
  state.counters["rules_built"] = rules;
}
BENCHMARK(BM_PMethod_AppendixD_Stored)->Unit(benchmark::kMillisecond);

// One evaluation of the compressed transform on the appendix D panel (the kernels as
// stability/boundary.cpp builds them: rank 26, 181 Legendre coefficients), Q^ and dQ^/dp
// (range(0) = 1) or Q^ alone (0), at p cycling over the p-method's range: the tracking's inner
// work per p (lib/aero/potential/compressed_transform.cpp; TAIFUN_SIMD=portable|avx2|avx512
// forces an implementation of its products).
static void BM_CompressedEvaluate_AppendixD(benchmark::State& state) {
  input::Configuration c = load(kAppD);
  c.aero.flow.mach = 1.35;
  aero::AdmittanceSpec s = input::admittance_spec(c);
  s.ds = 0.01;
  s.nsteps = 0;
  const aero::AdmittanceKernels k(s);
  const aero::KernelTransform q(k);
  const aero::CompressedTransform& t = q.compressed();
  const cd ps[] = {cd(0.0, 5.0), cd(-0.05, 20.0), cd(0.01, 60.0), cd(-0.3, 110.0), cd(0.2, 2.0)};
  Eigen::MatrixXcd Q, dQ;
  std::size_t i = 0;
  for (auto _ : state) {
    t.evaluate(ps[i++ % std::size(ps)], Q, state.range(0) ? &dQ : nullptr);
    benchmark::DoNotOptimize(Q.data());
  }
  state.counters["rank"] = t.rank();
  state.counters["coefficients"] = t.coefficients();
}
BENCHMARK(BM_CompressedEvaluate_AppendixD)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

static void BM_PMethod_Dip(benchmark::State& state) {
  const input::Configuration c = load(kDip, {"Compute trajectory = .false."});
  stability::BoundaryPoint b;
  for (auto _ : state) b = stability::flutter_boundary(c, {1.3}).front();
  state.counters["lambda_crit"] = b.lambda_crit;
}
BENCHMARK(BM_PMethod_Dip)->Unit(benchmark::kMillisecond);

static void BM_PMethodBeforeIssue11_Dip(benchmark::State& state) {
  const input::Configuration c = load(kDip, {"Compute trajectory = .false."});
  double lc = 0;
  for (auto _ : state) lc = old_boundary(c, 1.3);
  state.counters["lambda_crit"] = lc;
}
BENCHMARK(BM_PMethodBeforeIssue11_Dip)->Unit(benchmark::kMillisecond)->Iterations(1);

static void BM_PMethod_2DClamped8_M12(benchmark::State& state) {
  const input::Configuration c = make_case(potential_2d("clamped", 8));
  stability::BoundaryPoint b;
  for (auto _ : state) b = stability::flutter_boundary(c, {1.2}).front();
  state.counters["lambda_crit"] = b.lambda_crit;
}
BENCHMARK(BM_PMethod_2DClamped8_M12)->Unit(benchmark::kMillisecond);

static void BM_PMethodBeforeIssue11_2DClamped8_M12(benchmark::State& state) {
  const input::Configuration c = make_case(potential_2d("clamped", 8));
  double lc = 0;
  for (auto _ : state) lc = old_boundary(c, 1.2);
  state.counters["lambda_crit"] = lc;
}
BENCHMARK(BM_PMethodBeforeIssue11_2DClamped8_M12)->Unit(benchmark::kMillisecond)->Iterations(1);

// Not a timing: every result of the p-method benchmarks to 17 digits with its evaluation
// counts, to check that a speed-up leaves the iterates bit-identical
// (--benchmark_filter=Digest, compare the output before and after).
static void BM_Digest(benchmark::State& state) {
  for (auto _ : state) {
    // The certified onset (taifun-boundary's), then the tracker's (the digest before it).
    auto show = [](const char* name, const input::Configuration& c, double mach) {
      stability::BoundaryOptions tracker;
      tracker.certified = false;
      const stability::BoundaryPoint b = stability::flutter_boundary(c, {mach}).front();
      const stability::BoundaryPoint t = stability::flutter_boundary(c, {mach}, tracker).front();
      std::fprintf(stderr, "%s M=%.2f lambda=%.17g freq=%.17g branch=%d failures=%d\n", name, mach,
                   b.lambda_crit, b.frequency, b.branch, b.root_failures);
      std::fprintf(stderr, "%s M=%.2f tracker lambda=%.17g freq=%.17g branch=%d failures=%d "
                   "(certified - tracker)/tracker = %.2e\n",
                   name, mach, t.lambda_crit, t.frequency, t.branch, t.root_failures,
                   (b.lambda_crit - t.lambda_crit) / t.lambda_crit);
    };
    for (double m : {1.05, 1.1, 1.2, 1.6, 2.0, 3.0})
      show("pinned8", make_case(potential_2d("pinned", 8)), m);
    show("appD", load(kAppD), 1.35);
    show("dip", load(kDip, {"Compute trajectory = .false."}), 1.3);
    show("clamped8", make_case(potential_2d("clamped", 8)), 1.2);
    for (bool exact : {false, true}) {
      const stability::FlutterResult r = pmethod(load(kAppD), exact);
      std::fprintf(stderr, "appD exact=%d lambda=%.17g evaluations=%ld scouts=%ld newton=%ld\n",
                   exact, r.lambda_crit, static_cast<long>(r.evaluations),
                   static_cast<long>(r.scout_evaluations), static_cast<long>(r.newton_iterations));
    }
  }
}
BENCHMARK(BM_Digest)->Unit(benchmark::kMillisecond)->Iterations(1);

// The time-domain search of the same boundary (docs/integration.md, "The thesis example").
static void BM_TimeMarchingSearch_AppendixD(benchmark::State& state) {
  const std::vector<std::string> sets{
      "Analyse solution = .true.",          "Initial velocity (1) = 0.01",
      "Integration method = 'exponential'", "Max tau = 60",
      "Output to file = .false.",           "Output to shell = .false.",
      "Keep interim solutions = .false."};
  Log log("bench", false);
  input::LoadOptions lo;
  lo.sets = sets;
  const input::LoadedCase lc = input::load_case(kAppD, lo, log);
  study::StudyOptions so;
  so.run.progress = false;
  so.threads = 1;                                               // single core, like the p-method
  study::run_adjustment(lc.provenance.parameters, lc.config, lc.provenance.raw, log, so);  // warms the table cache
  study::AdjustmentResult r;
  double search_s = 0;
  double search_cpu = 0;
  for (auto _ : state) {
    const auto t =
        best_of(1, [&] { r = study::run_adjustment(lc.provenance.parameters, lc.config, lc.provenance.raw, log, so); });
    search_s = t.first;
    search_cpu = t.second;
  }
  state.counters["runs"] = static_cast<double>(r.runs.size());
  state.counters["lambda_crit"] = r.critical;
  // The p-method on the same case in the same run (wall clock like the search, and CPU).
  stability::FlutterResult old;
  const auto t_old = best_of(3, [&] { old = pmethod(lc.config, true); });
  const stability::FlutterResult now = pmethod(lc.config, false);
  stability::BoundaryPoint cold, warm;
  const auto t_cold =
      best_of(3, [&] { cold = stability::flutter_boundary(lc.config, {lc.config.aero.flow.mach}).front(); });
  stability::TransformCache cache;
  stability::flutter_point(lc.config, lc.config.aero.flow.mach, {}, &cache);  // builds the transform, compressed
  const auto t_warm =
      best_of(10, [&] { warm = stability::flutter_point(lc.config, lc.config.aero.flow.mach, {}, &cache); });
  stability::BoundaryOptions tracker;
  tracker.certified = false;
  stability::BoundaryPoint warm_tracker;
  const auto t_warm_tracker = best_of(
      10, [&] { warm_tracker = stability::flutter_point(lc.config, lc.config.aero.flow.mach, tracker, &cache); });
  // As taifun-boundary runs it in a new process with its transform cache warm (like the
  // search's admittance table cache): an empty in-memory cache, the forms read from disk.
  const std::string dir = scratch_cache_dir();
  io::CacheOptions co;
  co.dir = dir;
  const std::shared_ptr<stability::TransformStore> store = integrate::transform_store(co);
  stability::BoundaryPoint stored;
  {
    stability::TransformCache fill(store);  // builds and stores the forms
    stability::flutter_point(lc.config, lc.config.aero.flow.mach, {}, &fill);
  }
  int rules = 0;
  const auto t_stored = best_of(10, [&] {
    stability::TransformCache fresh(store);
    stored = stability::flutter_point(lc.config, lc.config.aero.flow.mach, {}, &fresh);
    rules = fresh.rules_built();
  });
  std::filesystem::remove_all(dir);
  state.counters["search_ms"] = 1e3 * search_s;
  state.counters["search_cpu_ms"] = 1e3 * search_cpu;
  state.counters["exact_pmethod_ms"] = 1e3 * t_old.first;
  state.counters["exact_pmethod_cpu_ms"] = 1e3 * t_old.second;
  state.counters["exact_pmethod_lambda_crit"] = old.lambda_crit;
  state.counters["exact_pmethod_evaluations"] = static_cast<double>(old.evaluations);
  state.counters["pmethod_cold_ms"] = 1e3 * t_cold.first;
  state.counters["pmethod_cold_cpu_ms"] = 1e3 * t_cold.second;
  state.counters["pmethod_stored_ms"] = 1e3 * t_stored.first;
  state.counters["pmethod_stored_cpu_ms"] = 1e3 * t_stored.second;
  state.counters["pmethod_stored_rules_built"] = rules;
  state.counters["pmethod_stored_lambda_crit"] = stored.lambda_crit;
  state.counters["search_over_pmethod_stored"] = search_s / t_stored.first;
  state.counters["tracker_pmethod_ms"] = 1e3 * t_warm_tracker.first;
  state.counters["tracker_pmethod_cpu_ms"] = 1e3 * t_warm_tracker.second;
  state.counters["tracker_pmethod_lambda_crit"] = warm_tracker.lambda_crit;
  state.counters["pmethod_ms"] = 1e3 * t_warm.first;
  state.counters["pmethod_cpu_ms"] = 1e3 * t_warm.second;
  state.counters["pmethod_lambda_crit"] = warm.lambda_crit;
  state.counters["pmethod_evaluations"] = static_cast<double>(now.evaluations);
  state.counters["pmethod_scout_evaluations"] = static_cast<double>(now.scout_evaluations);
  state.counters["pmethod_lambda_rel_diff"] =
      std::abs(warm.lambda_crit - old.lambda_crit) / old.lambda_crit;
  state.counters["search_over_pmethod"] = search_s / t_warm.first;
  state.counters["search_over_pmethod_cpu"] = search_cpu / t_warm.second;
  state.counters["search_over_pmethod_cold"] = search_s / t_cold.first;
  state.counters["search_over_exact_pmethod"] = search_s / t_old.first;
  state.counters["exact_over_pmethod"] = t_old.first / t_warm.first;
}
BENCHMARK(BM_TimeMarchingSearch_AppendixD)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
