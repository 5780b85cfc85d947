#include "io/analysis_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "io/history.hpp"

namespace taifun::io {

namespace {
// The analysis measures frequencies in cycles per unit tau; the files give omega in rad per
// unit tau (the name every tool uses), and frequency_hz in Hz.
double omega(double cycles_per_tau) { return 2.0 * std::numbers::pi * cycles_per_tau; }
// JSON null for a non-finite value.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}
}  // namespace

void write_analysis(const Group& g, const analysis::Result& r, int point, double xi, bool tables,
                    const input::PhysicalScales& si) {
  g.set_string_attr("classification", analysis::to_string(r.classification));
  g.set_int_attr("attempt", r.attempt);
  g.set_int_attr("final", r.final ? 1 : 0);
  g.set_double_attr("log_decrement", r.log_decrement);
  g.set_double_attr("log_decrement_se", r.log_decrement_se);
  g.set_double_attr("growth_decrement", r.growth_decrement);
  g.set_double_attr("amplitude", r.amplitude);
  g.set_double_attr("omega", omega(r.frequency));
  g.set_double_attr("omega_crossings", omega(r.frequency_crossings));
  if (si.available) {
    g.set_double_attr("amplitude_m", si.meters(r.amplitude));
    g.set_double_attr("frequency_hz", si.hertz(omega(r.frequency)));
  }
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

Json analysis_json(const analysis::Result& r, int point, double xi,
                                     const input::PhysicalScales& si) {
  Json j;
  j["classification"] = analysis::to_string(r.classification);
  j["attempt"] = r.attempt;
  j["final"] = r.final;
  j["log_decrement"] = number(r.log_decrement);
  j["amplitude"] = number(r.amplitude);
  j["omega"] = number(omega(r.frequency));
  j["omega_crossings"] = number(omega(r.frequency_crossings));
  if (si.available) {
    j["amplitude_m"] = number(si.meters(r.amplitude));
    j["frequency_hz"] = number(si.hertz(omega(r.frequency)));
  }
  j["n_extrema"] = r.extrema.size();
  j["n_amplitudes"] = r.amplitudes.size();
  j["point"] = point;
  j["xi"] = number(xi);
  j["diverged"] = r.diverged;
  j["diverged_at_tau"] = number(r.diverged_at_tau);
  j["reason"] = r.reason;
  return j;
}

namespace {
// The motion attributes of the analysis file, only those that apply.
void write_motion(const Group& g, const analysis::MotionResult& m,
                  const input::PhysicalScales& si) {
  g.set_string_attr("motion", analysis::to_string(m.motion));
  g.set_string_attr("motion_reason", m.reason);
  auto put = [&](const char* name, double v) {
    if (std::isfinite(v)) g.set_double_attr(name, v);
  };
  put("motion_from_tau", m.from_tau);
  put("static_deflection", m.static_deflection);
  put("lco_amplitude", m.amplitude);
  put("lco_max_deflection", m.max_deflection);
  put("lco_omega", omega(m.frequency));
  if (m.peaks_per_period > 0) g.set_int_attr("peaks_per_period", m.peaks_per_period);
  put("chaos_k", m.k01);
  if (!si.available) return;
  put("static_deflection_m", si.meters(m.static_deflection));
  put("lco_amplitude_m", si.meters(m.amplitude));
  put("lco_max_deflection_m", si.meters(m.max_deflection));
  put("lco_frequency_hz", si.hertz(omega(m.frequency)));
}
}  // namespace

void write_analysis_file(const Group& root, const std::string& analysed_history,
                         const analysis::Result& r, int point, double xi,
                         const analysis::MotionResult& m, const input::PhysicalScales& si) {
  root.set_string_attr("taifun_file_kind", "analysis");
  root.set_int_attr("taifun_schema_version", kAnalysisSchemaVersion);
  root.set_string_attr("analysed_history", analysed_history);
  write_analysis(root, r, point, xi, true, si);
  write_motion(root, m, si);
}

Json analysis_json(const analysis::Result& r, int point, double xi,
                                     const analysis::MotionResult& m,
                                     const input::PhysicalScales& si) {
  Json j = analysis_json(r, point, xi, si);
  j["motion"] = analysis::to_string(m.motion);
  j["static_deflection"] = number(m.static_deflection);
  j["lco_amplitude"] = number(m.amplitude);
  j["lco_max_deflection"] = number(m.max_deflection);
  j["lco_omega"] = number(omega(m.frequency));
  if (si.available) {
    j["static_deflection_m"] = number(si.meters(m.static_deflection));
    j["lco_amplitude_m"] = number(si.meters(m.amplitude));
    j["lco_max_deflection_m"] = number(si.meters(m.max_deflection));
    j["lco_frequency_hz"] = number(si.hertz(omega(m.frequency)));
  }
  j["peaks_per_period"] =
      m.peaks_per_period > 0 ? Json(m.peaks_per_period) : nullptr;
  j["chaos_k"] = number(m.k01);
  j["motion_from_tau"] = number(m.from_tau);
  j["motion_reason"] = m.reason;
  return j;
}

void write_history_analysis(const Group& root, const analysis::Result& r, int point, double xi,
                            bool tables, const AnalysisEnd& end, const input::PhysicalScales& si) {
  const Group g = root.require_group("analysis");
  write_analysis(g, r, point, xi, tables, si);
  g.set_double_attr("max_tau", end.max_tau);
  g.set_double_attr("tau_limit", end.tau_limit);
  g.set_string_attr("end_rule", end.end_rule);
}

}  // namespace taifun::io
