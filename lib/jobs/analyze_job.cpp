#include "jobs/analyze_job.hpp"

#include <fmt/format.h>

#include "analysis/analysis.hpp"
#include "analysis/motion.hpp"
#include "core/error.hpp"
#include "input/load_case.hpp"
#include "run/case_run.hpp"
#include "io/analysis_file.hpp"
#include "io/history.hpp"
#include "h5/output.hpp"

namespace taifun::study {

void check_analyze_request(const AnalyzeRequest& q) {
  if (q.json && q.output == "-")
    throw Error(ErrorKind::Usage, "--json", "stdout carries the HDF5 output with -o -");
}

int run_analyze(const AnalyzeRequest& q, const io::HistoryData& h, Log& log) {
  const input::Configuration c = input::configure_stored(h.parameters, h.input_where);
  analysis::Options o = c.analysis.options;
  o.outlier_fraction = q.outlier_fraction;
  if (q.compare_slopes) o.compare_slopes = *q.compare_slopes;
  if (q.slopes) o.n_slopes = *q.slopes;
  if (q.min_stable) o.min_stable_amplitudes = *q.min_stable;
  if (q.max_deviation) o.max_allowed_deviation = *q.max_deviation;
  if (q.max_fluctuation) o.max_amp_fluctuation = *q.max_fluctuation;
  if (q.start_at) o.start_analyse_at_tau = *q.start_at;
  if (q.skip_until) o.skip_until_tau = *q.skip_until;
  // A given --point is never replaced by the default (0 is out of range, not "default").
  const int p = q.point ? *q.point : c.analysis.point;
  if (p < 1 || static_cast<std::size_t>(p) > h.x.size())
    throw Error(
        q.point ? ErrorKind::Usage : ErrorKind::Input,
        q.point ? "--point" : "Analyse sol. at point",
        fmt::format("must be 1..{} (the plot points of {}) (got {})", h.x.size(), q.input, p),
        q.point ? SourceLocation{} : SourceLocation{q.input});
  std::vector<double> w(h.time.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.w(static_cast<Eigen::Index>(i), p - 1);
  // A run that diverged keeps the non-finite states it reached: the finite part is analysed
  // and the result says `diverged` (also when the run stopped at the divergence bound).
  analysis::Result r = analysis::analyze_finite(h.time, w, o);
  if (h.status == "diverged" && !r.diverged) {
    r.diverged = true;
    r.reason += "; the run diverged (status of the history)";
  }
  // The motion after the transient (the same skip time), from the whole record.
  analysis::MotionOptions mo;
  mo.skip_until_tau = o.skip_until_tau;
  mo.damping = o;
  analysis::MotionResult m = analysis::classify_motion(h.time, w, mo);
  if (h.status == "diverged" && m.motion != analysis::Motion::Diverged) {
    m.motion = analysis::Motion::Diverged;
    m.reason = "the run diverged (status of the history); " + m.reason;
  }
  const double xi = h.x[static_cast<std::size_t>(p - 1)];
  log.info(fmt::format("{} at xi = {}: {}; {}", q.input, xi, analysis::brief(r), r.reason));
  log.info(fmt::format("motion from tau = {:g}: {}; {}", mo.skip_until_tau,
                       analysis::to_string(m.motion), m.reason));
  if (!q.output.empty()) {
    io::AtomicOutput out(q.output);
    io::write_provenance(out.file(), "taifun-analyze", q.argc, q.argv,
                         "TAIFUN oscillation analysis");
    io::write_analysis_file(out.file(), q.input, r, p, xi, m);
    out.commit();
  }
  if (q.json) {
    io::write_text_output("-", io::analysis_json(r, p, xi, m) + "\n");  // checked: exit 2 on loss
  }
  return kExitOk;
}

}  // namespace taifun::study
