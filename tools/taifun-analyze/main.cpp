// taifun-analyze: oscillation analysis of a time history (thesis 4.4): extrema, amplitudes,
// logarithmic decrements, classification damped | sustained | excited | undetermined; and the
// motion after the transient: flat | buckled | lco | quasi-periodic | chaotic | diverged |
// undetermined (analysis/motion.hpp).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <optional>

#include "analysis/analysis.hpp"
#include "analysis/motion.hpp"
#include "core/error.hpp"
#include "core/tool.hpp"
#include "input/case.hpp"
#include "input/load_case.hpp"
#include "integrate/case_run.hpp"
#include "io/analysis_file.hpp"
#include "io/history.hpp"
#include "io/history_reader.hpp"
#include "io/output.hpp"

namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }

// The motion fields appended to the --json object (null where they do not apply).
std::string motion_json(const taifun::analysis::MotionResult& m) {
  return fmt::format(
      ", \"motion\": {}, \"static_deflection\": {}, \"lco_amplitude\": {}, "
      "\"lco_max_deflection\": {}, \"lco_frequency\": {}, \"peaks_per_period\": {}, "
      "\"chaos_k\": {}, \"motion_from_tau\": {}, \"motion_reason\": {}}}",
      taifun::io::json_quote(taifun::analysis::to_string(m.motion)), num(m.static_deflection),
      num(m.amplitude), num(m.max_deflection), num(m.frequency),
      m.peaks_per_period > 0 ? std::to_string(m.peaks_per_period) : "null", num(m.k01),
      num(m.from_tau), taifun::io::json_quote(m.reason));
}

// The same as attributes of the analysis file (schemas/analysis.json), only those that apply.
void write_motion(const taifun::io::Group& g, const taifun::analysis::MotionResult& m) {
  g.set_string_attr("motion", taifun::analysis::to_string(m.motion));
  g.set_string_attr("motion_reason", m.reason);
  auto put = [&](const char* name, double v) {
    if (std::isfinite(v)) g.set_double_attr(name, v);
  };
  put("motion_from_tau", m.from_tau);
  put("static_deflection", m.static_deflection);
  put("lco_amplitude", m.amplitude);
  put("lco_max_deflection", m.max_deflection);
  put("lco_frequency", m.frequency);
  if (m.peaks_per_period > 0) g.set_int_attr("peaks_per_period", m.peaks_per_period);
  put("chaos_k", m.k01);
}

}  // namespace

int main(int argc, char** argv) {
  taifun::Tool tool("taifun-analyze",
                    "taifun-analyze: classify the motion of a TAIFUN time history (thesis 4.4)");
  CLI::App& app = tool.app();
  std::string input = "-", output;
  bool json = false;
  std::optional<int> point;  // unset: the run's `Analyse sol. at point`
  taifun::analysis::Options o;
  std::vector<std::function<void()>> overrides;
  app.add_option("history", input, "history file (HDF5) from taifun-run, '-' for stdin");
  app.add_option("-o,--output", output, "analysis file (HDF5), '-' for stdout");
  app.add_flag("--json", json, "print a one-object JSON summary on stdout");
  app.add_option("--point", point, "plot point (1-based; default: Analyse sol. at point)");
  // Options default to the run's own "Solution analysis" parameters; these override them.
  std::optional<bool> cs;
  std::optional<int> ns, ms;
  std::optional<double> dev, fl, st, sk;
  app.add_option("--compare-slopes", cs, "true: slope method (Fig. 4.5 a); false: direct values");
  app.add_option("--slopes", ns, "No. of values to comp.");
  app.add_option("--min-stable", ms, "Min. stable amplitudes");
  app.add_option("--max-deviation", dev, "Max. allowed deviation");
  app.add_option("--max-fluctuation", fl, "Max. amp. fluctuation");
  app.add_option("--start-at", st, "Start analyse at tau");
  app.add_option("--skip-until", sk, "Skip until tau");
  app.add_option("--outlier-fraction", o.outlier_fraction,
                 "direct method: keep an extremum only above this fraction of the last");
  tool.add_quiet_flag(nullptr, "no log on stderr");
  app.footer(
      "Exit status: 0 analysed, 1 usage/input error, 2 I/O error (also a full disk or a closed "
      "pipe), 4 internal error, 128+N killed by signal N.");
  return tool.run(argc, argv, [&](taifun::Log& log) {
    if (json && output == "-")
      throw taifun::Error(taifun::ErrorKind::Usage, "--json",
                          "stdout carries the HDF5 output with -o -");
    taifun::io::HistoryData h;
    {
      taifun::io::File f = taifun::io::open_input(input);
      h = taifun::io::read_history(f);
    }
    const taifun::input::Case c = taifun::input::build_stored_case(
        h.parameters, (input == "-" ? "<stdin>" : input) + ":/input");
    const double outlier = o.outlier_fraction;
    o = taifun::integrate::analysis_options(c);
    o.outlier_fraction = outlier;
    if (cs) o.compare_slopes = *cs;
    if (ns) o.n_slopes = *ns;
    if (ms) o.min_stable_amplitudes = *ms;
    if (dev) o.max_allowed_deviation = *dev;
    if (fl) o.max_amp_fluctuation = *fl;
    if (st) o.start_analyse_at_tau = *st;
    if (sk) o.skip_until_tau = *sk;
    // A given --point is never replaced by the default (0 is out of range, not "default").
    const int p = point ? *point : c.analysis.point;
    if (p < 1 || static_cast<std::size_t>(p) > h.x.size())
      throw taifun::Error(
          point ? taifun::ErrorKind::Usage : taifun::ErrorKind::Input,
          point ? "--point" : "Analyse sol. at point",
          fmt::format("must be 1..{} (the plot points of {}) (got {})", h.x.size(), input, p),
          point ? taifun::SourceLocation{} : taifun::SourceLocation{input});
    std::vector<double> w(h.time.size());
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.w(static_cast<Eigen::Index>(i), p - 1);
    // A run that diverged keeps the non-finite states it reached: the finite part is analysed
    // and the result says `diverged` (also when the run stopped at the divergence bound).
    taifun::analysis::Result r = taifun::analysis::analyze_finite(h.time, w, o);
    if (h.status == "diverged" && !r.diverged) {
      r.diverged = true;
      r.reason += "; the run diverged (status of the history)";
    }
    // The motion after the transient (the same skip time), from the whole record.
    taifun::analysis::MotionOptions mo;
    mo.skip_until_tau = o.skip_until_tau;
    mo.damping = o;
    taifun::analysis::MotionResult m = taifun::analysis::classify_motion(h.time, w, mo);
    if (h.status == "diverged" && m.motion != taifun::analysis::Motion::Diverged) {
      m.motion = taifun::analysis::Motion::Diverged;
      m.reason = "the run diverged (status of the history); " + m.reason;
    }
    const double xi = h.x[static_cast<std::size_t>(p - 1)];
    log.info(fmt::format(
        "{} at xi = {}: {}{} (attempt {}), log decrement {:.4g}, amplitude {:.4g}, "
        "frequency {:.4g}; {}",
        input, xi, taifun::analysis::to_string(r.classification), r.diverged ? ", diverged" : "",
        r.attempt, r.log_decrement, r.amplitude, r.frequency, r.reason));
    log.info(fmt::format("motion from tau = {:g}: {}; {}", mo.skip_until_tau,
                         taifun::analysis::to_string(m.motion), m.reason));
    if (!output.empty()) {
      taifun::io::AtomicOutput out(output);
      taifun::io::write_provenance(out.file(), "taifun-analyze", argc, argv,
                                   "TAIFUN oscillation analysis");
      out.file().set_string_attr("taifun_file_kind", "analysis");
      out.file().set_int_attr("taifun_schema_version", taifun::io::kAnalysisSchemaVersion);
      out.file().set_string_attr("analysed_history", input);
      taifun::io::write_analysis(out.file(), r, p, xi, true);
      write_motion(out.file(), m);
      out.commit();
    }
    if (json) {
      std::string j = taifun::io::analysis_json(r, p, xi);
      j.pop_back();  // the closing brace: the motion fields follow
      taifun::io::write_text_output("-", j + motion_json(m) + "\n");  // checked: exit 2 on loss
    }
    return taifun::kExitOk;
  });
}
