#include "io/study_file.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/history.hpp"

namespace taifun::io {

namespace {
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }

std::int64_t code(analysis::Classification c) {
  switch (c) {
    case analysis::Classification::Damped:
      return 0;
    case analysis::Classification::Sustained:
      return 1;
    case analysis::Classification::Excited:
      return 2;
    case analysis::Classification::Undetermined:
      return 3;
  }
  return 3;
}
}  // namespace

std::string runs_json(const std::vector<StudyRun>& runs) {
  std::string s = "[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const StudyRun& e = runs[i];
    s += fmt::format(
        "{}{{\"value\": {}, \"classification\": {}, \"diverged\": {}, \"attempt\": {}, "
        "\"log_decrement\": {}, \"amplitude\": {}, \"frequency\": {}, \"tau_end\": {}, "
        "\"steps\": {}, \"wall_seconds\": {}, \"history\": {}, \"reason\": {}}}",
        i ? ", " : "", num(e.value), json_quote(analysis::to_string(e.classification)),
        e.diverged ? "true" : "false", e.attempt, num(e.log_decrement), num(e.amplitude),
        num(e.frequency), num(e.tau_end), e.steps, num(e.wall_seconds), json_quote(e.history),
        json_quote(e.reason));
  }
  return s + "]";
}

std::string adjustment_json(const StudySearch& r) {
  return fmt::format(
      "{{\"critical\": {{\"parameter\": {}, \"value\": {}, \"lower\": {}, \"upper\": {}, "
      "\"status\": {}, \"runs\": {}, \"message\": {}}}, \"evaluations\": {}}}",
      json_quote(r.parameter), num(r.critical), num(r.lower), num(r.upper), json_quote(r.status),
      r.runs.size(), json_quote(r.message), runs_json(r.runs));
}

void write_study_runs(const Group& root, const std::string& study_kind,
                      const std::string& parameter, const std::vector<StudyRun>& runs) {
  root.set_string_attr("taifun_file_kind", "study");
  root.set_int_attr("taifun_schema_version", kStudySchemaVersion);
  root.set_string_attr("study", study_kind);
  root.set_string_attr("parameter", parameter);
  const std::uint64_t n = runs.size();
  Dataset run = root.create_index_scale("run", n, "run number in the order made (0-based)");
  std::vector<double> value(n), dec(n), amp(n), freq(n), tau(n), wall(n);
  std::vector<std::int64_t> cls(n), att(n), div(n), steps(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const StudyRun& e = runs[i];
    value[i] = e.value;
    dec[i] = e.log_decrement;
    amp[i] = e.amplitude;
    freq[i] = e.frequency;
    tau[i] = e.tau_end;
    wall[i] = e.wall_seconds;
    cls[i] = code(e.classification);
    att[i] = e.attempt;
    div[i] = e.diverged ? 1 : 0;
    steps[i] = static_cast<std::int64_t>(e.steps);
  }
  auto d = [&](const char* name, const std::vector<double>& v, const char* ln) {
    root.write_vector(name, std::span<const double>(v), "1", ln).attach_scale(run, 0);
  };
  auto di = [&](const char* name, const std::vector<std::int64_t>& v, const char* ln) {
    Dataset ds = root.write_vector(name, std::span<const std::int64_t>(v), "1", ln);
    ds.attach_scale(run, 0);
    return ds;
  };
  d("parameter_value", value, ("value of the study parameter '" + parameter + "'").c_str());
  Dataset c = di("classification", cls, "classification of the motion by the oscillation analysis");
  const std::int64_t flags[4] = {0, 1, 2, 3};
  c.set_ints_attr("flag_values", std::span<const std::int64_t>(flags, 4));
  c.set_string_attr("flag_meanings", kClassificationMeanings);
  di("attempt", att, "analysis attempt that decided (0 = none)");
  di("diverged", div, "1 when the run diverged");
  di("steps", steps, "time steps taken");
  d("log_decrement", dec, "logarithmic decrement per cycle (positive = damped), eq. 4.4");
  d("amplitude", amp, "amplitude of w/h at the analysis point at the end of the run");
  d("frequency", freq, "dominant frequency (cycles per unit tau)");
  d("tau_end", tau, "time at which the run ended (stopped once identified)");
  d("wall_seconds", wall, "wall time of the run");
  root.write_text("runs", runs_json(runs), "every run as JSON, with interim history paths");
}

void write_adjustment(const Group& root, const StudySearch& r) {
  write_study_runs(root, "adjustment", r.parameter, r.runs);
  root.set_string_attr("search_status", r.status);
  root.set_double_attr("critical_value", r.critical);
  root.set_double_attr("critical_lower", r.lower);
  root.set_double_attr("critical_upper", r.upper);
  root.set_string_attr("search_message", r.message);
}

}  // namespace taifun::io
