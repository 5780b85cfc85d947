// taifun-analyze: oscillation analysis of a time history (thesis 4.4): extrema, amplitudes,
// logarithmic decrements, classification damped | sustained | excited | undetermined; and the
// motion after the transient: flat | buckled | lco | quasi-periodic | chaotic | diverged |
// undetermined (analysis/motion.hpp). main only declares options; the work is
// study::run_analyze (lib/jobs/analyze_job.hpp).
#include "core/tool.hpp"
#include "io/history_reader.hpp"
#include "h5/output.hpp"
#include "jobs/analyze_job.hpp"

int main(int argc, char** argv) {
  taifun::Tool tool("taifun-analyze",
                    "taifun-analyze: classify the motion of a TAIFUN time history (thesis 4.4)");
  CLI::App& app = tool.app();
  taifun::study::AnalyzeRequest r;
  app.add_option("history", r.input, "history file (HDF5) from taifun-run, '-' for stdin");
  app.add_option("-o,--output", r.output, "analysis file (HDF5), '-' for stdout");
  app.add_flag("--json", r.json, "print a one-object JSON summary on stdout");
  app.add_option("--units", r.units,
                 "auto: SI values (m, Hz) beside the non-dimensional ones when the case is "
                 "dimensioned (default); si: required; nondimensional: none")
      ->check(CLI::IsMember({"auto", "si", "nondimensional"}));
  app.add_option("--point", r.point, "plot point (1-based; default: Analyse sol. at point)");
  // Options default to the run's own "Solution analysis" parameters; these override them.
  app.add_option("--compare-slopes", r.compare_slopes,
                 "true: slope method (Fig. 4.5 a); false: direct values");
  app.add_option("--slopes", r.slopes, "No. of values to comp.");
  app.add_option("--min-stable", r.min_stable, "Min. stable amplitudes");
  app.add_option("--max-deviation", r.max_deviation, "Max. allowed deviation");
  app.add_option("--max-fluctuation", r.max_fluctuation, "Max. amp. fluctuation");
  app.add_option("--start-at", r.start_at, "Start analyse at tau");
  app.add_option("--skip-until", r.skip_until, "Skip until tau");
  app.add_option("--outlier-fraction", r.outlier_fraction,
                 "direct method: keep an extremum only above this fraction of the last");
  tool.add_quiet_flag(nullptr, "no log on stderr");
  tool.add_resource_options();
  app.footer(
      "Exit status: 0 analysed, 1 usage/input error, 2 I/O error (also a full disk or a closed "
      "pipe), 4 internal error, 128+N killed by signal N.");
  return tool.run(argc, argv, [&](taifun::Log& log) {
    taifun::study::check_analyze_request(r);
    const taifun::io::HistoryData h = taifun::io::read_history(r.input);
    r.argc = argc;
    r.argv = argv;
    return taifun::study::run_analyze(r, h, log);
  });
}
