// Cost of the transform cache (io/transform_file.hpp, docs/boundary.md "The transform cache")
// for appendix D's panel (12 clamped modes, a/b = 1, M = 1.35): building the two compressed
// forms from scratch (kernels at the rules' nodes, two compressions: what a cold
// taifun-boundary run pays per Mach number), storing them, and loading an entry (open, read,
// every checksum and consistency check) plus making the two transforms from it (what a warm
// run pays instead). Run: build/transform_cache_bench
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "io/transform_file.hpp"

using namespace taifun;
namespace fs = std::filesystem;

namespace {

aero::AdmittanceSpec appendix_d() {
  aero::AdmittanceSpec s;
  s.mach = 1.35;
  s.aspect_ratio = 1.0;
  s.edges = modes::Edge::Clamped;
  s.modes_x = 12;
  s.modes_y = 1;
  s.ds = 0.01;
  return s;
}

constexpr int kPointsPerPiece = 96;

io::TransformForms build() {
  const aero::AdmittanceKernels k(appendix_d());
  const aero::KernelTransform kt(k, kPointsPerPiece);
  return {kt.compressed().form(), kt.compressed_fine().form()};
}

struct Scratch {
  io::CacheOptions co;
  Scratch() {
    co.dir = (fs::temp_directory_path() / ("taifun_transform_bench_" + std::to_string(::getpid())))
                 .string();
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(co.dir, ec);
  }
};

}  // namespace

static void BM_BuildForms_AppendixD(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(build());
}

static void BM_Store_AppendixD(benchmark::State& state) {
  const Scratch s;
  const io::TransformForms forms = build();
  const io::CacheEntry e = io::transform_cache_entry(appendix_d(), {}, kPointsPerPiece, s.co);
  for (auto _ : state)
    if (!io::transform_cache_store(e, appendix_d(), {}, kPointsPerPiece, forms, s.co))
      state.SkipWithError("not stored");
  state.counters["bytes"] = static_cast<double>(fs::file_size(e.path));
}

static void BM_LoadAndMake_AppendixD(benchmark::State& state) {
  const Scratch s;
  const io::CacheEntry e = io::transform_cache_entry(appendix_d(), {}, kPointsPerPiece, s.co);
  io::transform_cache_store(e, appendix_d(), {}, kPointsPerPiece, build(), s.co);
  for (auto _ : state) {
    const std::optional<io::TransformForms> f = io::transform_cache_load(e, s.co);
    if (!f) {
      state.SkipWithError("not served from the cache");
      break;
    }
    const aero::CompressedTransform coarse(f->coarse), fine(f->fine);
    benchmark::DoNotOptimize(coarse.rank() + fine.rank());
  }
}

BENCHMARK(BM_BuildForms_AppendixD)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Store_AppendixD)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadAndMake_AppendixD)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
