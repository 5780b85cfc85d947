// Cost of an admittance table (12x1 modes, M = 1.2, ds = 0.01: 600 steps, s_max = 6) for the
// 2-D panel (a/b = 0) and the square panel (a/b = 1): computed only, computed and written to a
// file, and served from the cache (read + verify). Run: build/admittance_bench
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "aero/potential/admittance.hpp"
#include "cache/policy.hpp"
#include "io/admittance_cache.hpp"
#include "io/admittance_file.hpp"
#include "h5/output.hpp"

using namespace taifun;
namespace fs = std::filesystem;

namespace {

aero::AdmittanceSpec spec(double r) {
  aero::AdmittanceSpec s;
  s.mach = 1.2;
  s.aspect_ratio = r;
  s.edges = modes::Edge::Pinned;
  s.modes_x = 12;
  s.modes_y = 1;
  s.ds = 0.01;
  return s;
}

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("taifun_adm_bench_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write(const aero::AdmittanceTable& t, const std::string& path) {
  io::AtomicOutput out(path);
  const char* argv[] = {"admittance_bench", nullptr};
  io::write_provenance(out.file(), "admittance_bench", 1, argv, "TAIFUN admittance functions");
  io::write_admittance(out.file(), t, {});
  out.commit();
}

void compute(benchmark::State& state, double r) {
  for (auto _ : state) {
    aero::AdmittanceTable t = aero::compute_admittance(spec(r));
    benchmark::DoNotOptimize(t.H.data());
  }
}

void compute_and_write(benchmark::State& state, double r) {
  const fs::path d = scratch();
  const std::string path = (d / "table.h5").string();
  for (auto _ : state) {
    aero::AdmittanceTable t = aero::compute_admittance(spec(r));
    write(t, path);
  }
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove_all(d);
}

void write_only(benchmark::State& state, double r) {
  const fs::path d = scratch();
  const std::string path = (d / "table.h5").string();
  const aero::AdmittanceTable t = aero::compute_admittance(spec(r));
  for (auto _ : state) write(t, path);
  fs::remove_all(d);
}

void from_cache(benchmark::State& state, double r) {
  const fs::path d = scratch();
  io::CacheOptions co;
  co.dir = (d / "cache").string();
  std::string origin;
  integrate::load_or_compute(spec(r), {}, co, &origin);  // fill
  for (auto _ : state) {
    aero::AdmittanceTable t = integrate::load_or_compute(spec(r), {}, co, &origin);
    if (origin != "cache") state.SkipWithError("not served from the cache");
    benchmark::DoNotOptimize(t.H.data());
  }
  fs::remove_all(d);
}

}  // namespace

static void BM_Compute_12x1_M1_2_r0(benchmark::State& s) { compute(s, 0.0); }
static void BM_Compute_12x1_M1_2_r1(benchmark::State& s) { compute(s, 1.0); }
static void BM_ComputeWrite_12x1_M1_2_r0(benchmark::State& s) { compute_and_write(s, 0.0); }
static void BM_ComputeWrite_12x1_M1_2_r1(benchmark::State& s) { compute_and_write(s, 1.0); }
static void BM_WriteOnly_12x1_M1_2(benchmark::State& s) { write_only(s, 0.0); }
static void BM_FromCache_12x1_M1_2_r0(benchmark::State& s) { from_cache(s, 0.0); }
static void BM_FromCache_12x1_M1_2_r1(benchmark::State& s) { from_cache(s, 1.0); }
BENCHMARK(BM_Compute_12x1_M1_2_r0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Compute_12x1_M1_2_r1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ComputeWrite_12x1_M1_2_r0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ComputeWrite_12x1_M1_2_r1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteOnly_12x1_M1_2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FromCache_12x1_M1_2_r0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FromCache_12x1_M1_2_r1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
