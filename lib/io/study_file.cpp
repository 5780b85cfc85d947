#include "io/study_file.hpp"

#include "core/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "io/history.hpp"

namespace taifun::io {

namespace {
Json num(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}
// The analysis's cycles per unit tau as omega, rad per unit tau (the name every tool uses).
double omega(double cycles_per_tau) { return 2.0 * std::numbers::pi * cycles_per_tau; }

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

Json runs_json(const std::vector<StudyRun>& runs) {
  Json list = Json::array();
  for (const StudyRun& e : runs) {
    Json j;
    j["value"] = num(e.value);
    j["classification"] = analysis::to_string(e.classification);
    j["diverged"] = e.diverged;
    j["attempt"] = e.attempt;
    j["log_decrement"] = num(e.log_decrement);
    j["amplitude"] = num(e.amplitude);
    j["omega"] = num(omega(e.frequency));
    j["tau_end"] = num(e.tau_end);
    j["steps"] = e.steps;
    j["wall_seconds"] = num(e.wall_seconds);
    j["history"] = e.history;
    j["reason"] = e.reason;
    list.push_back(std::move(j));
  }
  return list;
}

Json adjustment_json(const StudySearch& r) {
  Json j;
  j["critical"]["parameter"] = r.parameter;
  j["critical"]["value"] = num(r.critical);
  j["critical"]["lower"] = num(r.lower);
  j["critical"]["upper"] = num(r.upper);
  j["critical"]["status"] = r.status;
  j["critical"]["runs"] = r.runs.size();
  j["critical"]["message"] = r.message;
  j["evaluations"] = runs_json(r.runs);
  return j;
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
    freq[i] = omega(e.frequency);
    tau[i] = e.tau_end;
    wall[i] = e.wall_seconds;
    cls[i] = code(e.classification);
    att[i] = e.attempt;
    div[i] = e.diverged ? 1 : 0;
    steps[i] = static_cast<std::int64_t>(e.steps);
  }
  auto d = [&](const char* name, const std::vector<double>& v, const char* ln,
               const char* units = "1") {
    root.write_vector(name, std::span<const double>(v), units, ln).attach_scale(run, 0);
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
  d("omega", freq, "dominant angular frequency (rad per unit tau)");
  d("tau_end", tau, "time at which the run ended (stopped once identified)");
  d("wall_seconds", wall, "wall time of the run", "s");
  root.write_text("runs", taifun::json_text(runs_json(runs), 2),
                  "every run as JSON, with interim history paths");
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
