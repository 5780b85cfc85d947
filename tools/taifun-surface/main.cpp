// taifun-surface: the surface grid w(xi, eta, tau)/h of a time history (thesis 4.3, eq. 3.35),
// written as a CF/netCDF-4 compatible HDF5 file (schemas/surface.json). main only parses options.
#include <fmt/format.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <optional>

#include "core/error.hpp"
#include "core/signals.hpp"
#include "core/tool.hpp"
#include "h5/hdf5.hpp"
#include "io/history_reader.hpp"
#include "h5/output.hpp"
#include "io/surface_file.hpp"
#include "surface/surface.hpp"

namespace {

taifun::surface::Window parse_window(const std::string& s) {
  const auto colon = s.find(':');
  auto bad = [&]() -> taifun::surface::Window {
    throw taifun::Error(taifun::ErrorKind::Usage, "--window",
                        fmt::format("'{}' is not START:END (two numbers)", s));
  };
  if (colon == std::string::npos) return bad();
  try {
    std::size_t n1 = 0, n2 = 0;
    const std::string a = s.substr(0, colon), b = s.substr(colon + 1);
    const double start = std::stod(a, &n1), end = std::stod(b, &n2);
    if (n1 != a.size() || n2 != b.size()) return bad();
    if (end < start)
      throw taifun::Error(taifun::ErrorKind::Usage, "--window",
                          fmt::format("'{}': END must be >= START", s));
    return {start, end};
  } catch (const std::logic_error&) {
    return bad();
  }
}

}  // namespace

int main(int argc, char** argv) {
  // The deflate filter allocates its ~300 KiB state per chunk (one chunk per frame); above
  // glibc's mmap threshold every allocation is an mmap/munmap pair with page faults, which
  // doubled the run time (sys 3.2 s of 6.5 s for 10^4 frames of 50 x 50). Keep them on the heap.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  taifun::Tool tool(
      "taifun-surface",
      "taifun-surface: surface grid w/h(xi, eta, tau) of a time history (thesis 4.3, eq. 3.35)");
  CLI::App& app = tool.app();
  std::string input, output;
  std::optional<int> nx, ny, every, deflate;
  std::optional<double> scale, start;
  std::vector<std::string> windows;
  bool all_times = false;
  app.add_option("history", input, "history file of taifun-run (HDF5); '-' reads stdin");
  app.add_option("-o,--output", output, "surface file (HDF5); '-' writes to stdout")->required();
  app.add_option("--nx", nx, "grid points in x (default: No. of elements in x)")
      ->check(CLI::PositiveNumber);
  app.add_option("--ny", ny, "grid points in y (default: No. of elements in y)")
      ->check(CLI::PositiveNumber);
  app.add_option("--scale", scale, "factor on w/h (default: Scaling)");
  app.add_option("--window", windows,
                 "time window START:END, repeatable; replaces Start/End surface plot(k)");
  app.add_flag("--all", all_times, "no time windows: every (selected) step from --start on");
  app.add_option("--every", every, "write every n-th stored step (default: Surface plot period)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start", start, "first time written (default: Start surface solution)");
  app.add_option("--deflate", deflate, "gzip level of w, 0..9 (default 1)")
      ->check(CLI::Range(0, 9));
  tool.add_quiet_flag(nullptr, "no summary on stderr");
  tool.add_resource_options();
  app.footer(
      "Grid: N points per direction, xi_i = i/(N-1) (edges included). Defaults come from the "
      "/input parameters stored in the history. Exit status: 0 ok, 1 input or usage error, 2 I/O "
      "error, 4 internal error, 128+N killed by signal N.");
  return tool.run(argc, argv, [&](taifun::Log& log) {
    if (input.empty())
      throw taifun::Error(taifun::ErrorKind::Usage, "", "no history file given (see --help)");
    taifun::io::refuse_output_overwriting_input(output, {input});
    std::vector<taifun::surface::Window> ws;
    for (const std::string& w : windows) ws.push_back(parse_window(w));
    if (all_times && !ws.empty())
      throw taifun::Error(taifun::ErrorKind::Usage, "--all", "cannot be combined with --window");

    taifun::io::File h = taifun::io::open_input(input);
    taifun::surface::SurfaceSpec spec = taifun::surface::spec_from_history(h);
    if (nx) spec.points_x = *nx;
    if (ny) spec.points_y = *ny;
    if (scale) spec.scale = *scale;
    if (every) spec.every = *every;
    if (start) spec.start_tau = *start;
    if (deflate) spec.deflate = *deflate;
    if (!ws.empty()) spec.windows = ws;
    if (all_times) spec.windows.clear();
    spec.flush_file = false;  // the output is a temporary until commit
    spec.validate();

    const taifun::io::HistoryStates states(h, spec.modes());
    const std::uint64_t rows = states.rows();
    spec.check_resources(rows, tool.limits());

    taifun::io::AtomicOutput out(output);
    taifun::io::write_provenance(out.file(), "taifun-surface", argc, argv,
                                 "TAIFUN panel surface deflection");
    taifun::io::write_surface_source(out.file(), input);
    std::uint64_t frames = 0;
    {
      taifun::surface::SurfaceRecorder rec(out.file(), spec);
      constexpr std::uint64_t kBlock = 4096;
      for (std::uint64_t first = 0; first < rows; first += kBlock) {
        taifun::throw_if_interrupted();  // the temporary is removed on the way out
        const std::uint64_t n = std::min(kBlock, rows - first);
        const std::vector<double> t = states.times(first, n);
        if (rec.selector().finished(t.front())) break;
        const std::vector<double> qv = states.states(first, n);
        rec.record_block(t, Eigen::Map<const taifun::io::RowMatrix>(
                                qv.data(), static_cast<Eigen::Index>(n), spec.modes()));
      }
      rec.close();
      frames = rec.frames();
    }
    out.commit();
    log.info(fmt::format("{} frames of {} x {} points from {} steps -> {}", frames, spec.points_x,
                         spec.points_y, rows, output));
    // An alert: shown with -q too (an empty surface file is rarely what was meant).
    if (frames == 0) log.alert("no time step falls into the selected windows");
    return taifun::kExitOk;
  });
}
