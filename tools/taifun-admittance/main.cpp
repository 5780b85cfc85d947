// taifun-admittance: compute the potential-flow admittance table (S, D and the memory kernels
// H(s), I(s), thesis eq. 3.36-3.41) of one panel and write it (HDF5, schemas/admittance.json)
// or store it in the admittance cache. main only declares options; the work is
// study::run_admittance (lib/jobs/admittance_job.hpp).
#include "core/tool.hpp"
#include "input/cli_options.hpp"
#include "jobs/admittance_job.hpp"

int main(int argc, char** argv) {
  taifun::Tool tool("taifun-admittance",
                    "taifun-admittance: potential-flow admittance table (S, D, H(s), I(s); thesis "
                    "eq. 3.36-3.41) of a rectangular panel");
  CLI::App& app = tool.app();
  taifun::study::AdmittanceRequest r;
  app.add_option("case", r.case_file,
                 "input file (thesis appendix D format): Mach number, Aspect ratio, Number of "
                 "modes, Spanwise modes, Boundary constraints, Delta s / Number of time steps "
                 "(with their Set flags); options override it");
  app.add_option("--mach", r.mach, "Mach number M > 1");
  app.add_option("--aspect-ratio", r.aspect_ratio, "a/b (0: the 2-D panel)");
  app.add_option("--modes", r.modes, "modes NX or NXxNY (streamwise x spanwise), e.g. 12x1");
  app.add_option("--bc", r.edges,
                 "edges: pinned | clamped | elastic (default: the input file, else clamped)");
  app.add_option("--stiffness", r.stiffness,
                 "elastic edges: rotational stiffness KX (= K_r a / D) or KX,KY (KY = K_r b / D), "
                 "required with --bc elastic");
  app.add_option("--ds", r.ds,
                 "step of s = U t / a (default: the input file's Delta s with Set delta s, else "
                 "Delta tau sqrt(Lambda / Density ratio), eq. 4.1; without a file 0.01)");
  app.add_option("--steps", r.steps, "number of steps (0: up to s_max = M/(M-1))");
  app.add_option("--min-points", r.min_points, "angle quadrature: minimum nodes per piece (20)");
  app.add_option("--points-per-radian", r.points_per_radian,
                 "angle quadrature: nodes per radian of phase (0.6)");
  app.add_option("--max-points", r.max_points, "angle quadrature: maximum nodes per piece (2000)");
  app.add_option("--threads", r.threads, "worker threads (0: all cores; default 2)");
  app.add_option("-o,--output", r.output, "table file (HDF5), '-' for stdout");
  app.add_flag("--cache", r.use_cache,
               "serve the table from / store it into the admittance cache "
               "(${TAIFUN_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/taifun})");
  app.add_option("--cache-dir", r.cache_dir, "cache directory (implies --cache)");
  app.add_flag("--print-key", r.print_key, "print the cache key of the table on stdout");
  tool.add_quiet_flag();
  taifun::input::add_input_policy_flags(app, r.load);
  tool.add_resource_options();
  // The table's worker threads (default 2) share one table, bounded by --max-memory, but each
  // has its stack and malloc arena.
  tool.set_workers([&] { return r.threads.value_or(2); });
  app.footer(
      "At least one of -o, --cache, --print-key. Without an input file --mach, --modes and "
      "--aspect-ratio are required.\n"
      "Exit status: 0 done, 1 usage/input error (nothing computed), 2 I/O error, 4 internal "
      "error, 6 numerical failure, 128+N killed by signal N.");
  return tool.run(argc, argv, [&](taifun::Log& log) {
    r.ticker = !tool.quiet();
    r.argc = argc;
    r.argv = argv;
    return taifun::study::run_admittance(r, log);
  });
}
