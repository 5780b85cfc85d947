// Surface grid (lib/surface): 50 x 50 points, 10^4 time steps, 12 modes (6 x 2, square pinned
// panel). Split into shape-matrix set-up, evaluation (W = Q PhiT per block of 64 frames) and
// writing (chunk per frame, gzip level = the benchmark argument), and the whole recorder.
// taifun-surface raises glibc's mmap threshold (see its main); for the same numbers run with
// MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=134217728.
// Run: build/surface_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "h5/hdf5.hpp"
#include "io/surface_file.hpp"
#include "surface/surface.hpp"

namespace {

using namespace taifun;
constexpr int kSteps = 10000, kBlock = 64;

surface::SurfaceSpec spec(int deflate) {
  surface::SurfaceSpec s;
  s.edges = modes::Edge::Pinned;
  s.aspect_ratio = 1.0;
  s.modes_x = 6;
  s.modes_y = 2;
  s.points_x = s.points_y = 50;
  s.deflate = deflate;
  s.block = kBlock;
  s.flush_file = false;
  return s;
}

surface::RowMatrix history(int K) {
  surface::RowMatrix q(kSteps, K);
  for (int n = 0; n < kSteps; ++n)
    for (int k = 0; k < K; ++k) q(n, k) = std::sin(0.01 * n * (k + 1) + k) / (k + 1);
  return q;
}

std::string temp_file() {
  return (std::filesystem::temp_directory_path() /
          ("taifun_surface_bench_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

void BM_ShapeMatrix(benchmark::State& st) {
  const auto s = spec(0);
  for (auto _ : st) benchmark::DoNotOptimize(surface::shape_matrix_t(s));
}
BENCHMARK(BM_ShapeMatrix)->Unit(benchmark::kMillisecond);

// Evaluation only: 10^4 frames in blocks of 64.
void BM_Evaluate(benchmark::State& st) {
  const auto s = spec(0);
  const surface::SurfaceGrid g(s);
  const surface::RowMatrix q = history(s.modes());
  surface::RowMatrix w;
  for (auto _ : st) {
    for (int first = 0; first < kSteps; first += kBlock) {
      g.evaluate(q.middleRows(first, std::min(kBlock, kSteps - first)), w);
      benchmark::DoNotOptimize(w.data());
    }
  }
  st.SetBytesProcessed(st.iterations() * int64_t{kSteps} * 2500 * 8);
}
BENCHMARK(BM_Evaluate)->Unit(benchmark::kMillisecond);

// Writing only: the same frames, precomputed once, through io::SurfaceWriter to a file.
void BM_Write(benchmark::State& st) {
  const auto s = spec(static_cast<int>(st.range(0)));
  const surface::SurfaceGrid g(s);
  surface::RowMatrix w;
  g.evaluate(history(s.modes()).topRows(kBlock), w);  // one block, written repeatedly
  std::vector<double> tau(kBlock);
  const std::string path = temp_file();
  io::SurfaceLayout l;
  l.x = g.x();
  l.y = g.y();
  l.deflate = s.deflate;
  l.flush_frames = kBlock;
  l.flush_file = false;
  for (auto _ : st) {
    io::File f = io::File::create(path);
    {
      io::SurfaceWriter wr(f, l);
      for (int first = 0; first < kSteps; first += kBlock) {
        for (int r = 0; r < kBlock; ++r) tau[r] = (first + r) * 1e-3;
        wr.append(tau.data(), w.data(), static_cast<std::size_t>(std::min(kBlock, kSteps - first)));
      }
      wr.close();
    }
    f.close();
  }
  st.counters["MB_file"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  st.SetBytesProcessed(st.iterations() * int64_t{kSteps} * 2500 * 8);
  std::filesystem::remove(path);
}
BENCHMARK(BM_Write)->Arg(0)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->Iterations(2);

// Whole recorder (what taifun-surface and taifun-run do): select, evaluate, write.
void BM_Recorder(benchmark::State& st) {
  const auto s = spec(static_cast<int>(st.range(0)));
  const surface::RowMatrix q = history(s.modes());
  std::vector<double> tau(kSteps);
  for (int n = 0; n < kSteps; ++n) tau[n] = n * 1e-3;
  const std::string path = temp_file();
  for (auto _ : st) {
    io::File f = io::File::create(path);
    {
      surface::SurfaceRecorder rec(f, s);
      rec.record_block(tau, q);
      rec.close();
    }
    f.close();
  }
  st.counters["MB_file"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  st.SetBytesProcessed(st.iterations() * int64_t{kSteps} * 2500 * 8);
  std::filesystem::remove(path);
}
BENCHMARK(BM_Recorder)->Arg(0)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
