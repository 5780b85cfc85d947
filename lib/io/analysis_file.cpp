#include "io/analysis_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "io/history.hpp"

namespace taifun::io {

namespace {
std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }
}  // namespace

void write_analysis(const Group& g, const analysis::Result& r, int point, double xi, bool tables) {
  g.set_string_attr("classification", analysis::to_string(r.classification));
  g.set_int_attr("attempt", r.attempt);
  g.set_int_attr("final", r.final ? 1 : 0);
  g.set_double_attr("log_decrement", r.log_decrement);
  g.set_double_attr("log_decrement_se", r.log_decrement_se);
  g.set_double_attr("growth_decrement", r.growth_decrement);
  g.set_double_attr("amplitude", r.amplitude);
  g.set_double_attr("frequency", r.frequency);
  g.set_double_attr("frequency_crossings", r.frequency_crossings);
  g.set_int_attr("n_stable", static_cast<std::int64_t>(r.n_stable));
  g.set_int_attr("n_rejected", static_cast<std::int64_t>(r.n_rejected));
  g.set_int_attr("n_extrema", static_cast<std::int64_t>(r.extrema.size()));
  g.set_int_attr("n_amplitudes", static_cast<std::int64_t>(r.amplitudes.size()));
  g.set_string_attr("reason", r.reason);
  g.set_int_attr("diverged", r.diverged ? 1 : 0);
  if (r.diverged) g.set_double_attr("diverged_at_tau", r.diverged_at_tau);
  g.set_int_attr("point", point);
  g.set_double_attr("xi", xi);
  if (!tables) return;
  const std::uint64_t ne = r.extrema.size(), na = r.amplitudes.size();
  Dataset de = g.create_index_scale("extremum", ne, "extremum number (0-based)");
  Dataset da = g.create_index_scale("amplitude", na, "amplitude number (0-based)");
  std::vector<double> et(ne), ev(ne), at(na), av(na), ld;
  std::vector<std::int64_t> emax(ne), ei(ne);
  for (std::uint64_t i = 0; i < ne; ++i) {
    et[i] = r.extrema[i].tau;
    ev[i] = r.extrema[i].value;
    emax[i] = r.extrema[i].is_max ? 1 : 0;
    ei[i] = static_cast<std::int64_t>(r.extrema[i].index);
  }
  for (std::uint64_t i = 0; i < na; ++i) {
    at[i] = r.amplitudes[i].tau;
    av[i] = r.amplitudes[i].value;
  }
  auto attach = [](Dataset d, const Dataset& s) { d.attach_scale(s, 0); };
  attach(g.write_vector("extremum_tau", std::span<const double>(et), "1",
                        "time of the extremum (parabolic refinement)"),
         de);
  attach(g.write_vector("extremum_value", std::span<const double>(ev), "1", "w/h at the extremum"),
         de);
  attach(g.write_vector("extremum_is_max", std::span<const std::int64_t>(emax), "1",
                        "1 = maximum, 0 = minimum"),
         de);
  attach(g.write_vector("extremum_sample", std::span<const std::int64_t>(ei), "1",
                        "index of the extreme sample in the series"),
         de);
  attach(g.write_vector("amplitude_tau", std::span<const double>(at), "1",
                        "mean time of the two extrema of the amplitude"),
         da);
  attach(g.write_vector("amplitude_value", std::span<const double>(av), "1",
                        "amplitude: half peak-to-peak of successive extrema"),
         da);
}

std::string analysis_json(const analysis::Result& r, int point, double xi) {
  return fmt::format(
      "{{\"classification\": {}, \"attempt\": {}, \"final\": {}, \"log_decrement\": {}, "
      "\"amplitude\": {}, \"frequency\": {}, \"frequency_crossings\": {}, \"n_extrema\": {}, "
      "\"n_amplitudes\": {}, \"point\": {}, \"xi\": {}, \"diverged\": {}, "
      "\"diverged_at_tau\": {}, \"reason\": {}}}",
      json_quote(analysis::to_string(r.classification)), r.attempt, r.final ? "true" : "false",
      json_number(r.log_decrement), json_number(r.amplitude), json_number(r.frequency),
      json_number(r.frequency_crossings), r.extrema.size(), r.amplitudes.size(), point,
      json_number(xi), r.diverged ? "true" : "false", json_number(r.diverged_at_tau),
      json_quote(r.reason));
}

namespace {
// The motion attributes of the analysis file, only those that apply.
void write_motion(const Group& g, const analysis::MotionResult& m) {
  g.set_string_attr("motion", analysis::to_string(m.motion));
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

void write_analysis_file(const Group& root, const std::string& analysed_history,
                         const analysis::Result& r, int point, double xi,
                         const analysis::MotionResult& m) {
  root.set_string_attr("taifun_file_kind", "analysis");
  root.set_int_attr("taifun_schema_version", kAnalysisSchemaVersion);
  root.set_string_attr("analysed_history", analysed_history);
  write_analysis(root, r, point, xi, true);
  write_motion(root, m);
}

std::string analysis_json(const analysis::Result& r, int point, double xi,
                          const analysis::MotionResult& m) {
  std::string j = analysis_json(r, point, xi);
  j.pop_back();  // the closing brace: the motion fields follow
  return j + fmt::format(
                 ", \"motion\": {}, \"static_deflection\": {}, \"lco_amplitude\": {}, "
                 "\"lco_max_deflection\": {}, \"lco_frequency\": {}, \"peaks_per_period\": {}, "
                 "\"chaos_k\": {}, \"motion_from_tau\": {}, \"motion_reason\": {}}}",
                 json_quote(analysis::to_string(m.motion)), json_number(m.static_deflection),
                 json_number(m.amplitude), json_number(m.max_deflection), json_number(m.frequency),
                 m.peaks_per_period > 0 ? std::to_string(m.peaks_per_period) : "null",
                 json_number(m.k01), json_number(m.from_tau), json_quote(m.reason));
}

void write_history_analysis(const Group& root, const analysis::Result& r, int point, double xi,
                            bool tables, const AnalysisEnd& end) {
  const Group g = root.require_group("analysis");
  write_analysis(g, r, point, xi, tables);
  g.set_double_attr("max_tau", end.max_tau);
  g.set_double_attr("tau_limit", end.tau_limit);
  g.set_string_attr("end_rule", end.end_rule);
}

}  // namespace taifun::io
