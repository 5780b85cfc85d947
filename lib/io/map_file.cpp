#include "io/map_file.hpp"

#include <fmt/format.h>

#include <numbers>

#include "core/error.hpp"
#include "h5/output.hpp"

namespace taifun::io {

namespace {

// Doubles as attributes: NaN is stored as NaN (HDF5 keeps IEEE values).
void put(const Group& g, std::string_view name, double v) { g.set_double_attr(name, v); }

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t nl = s.find('\n', start);
    out.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return out;
}

}  // namespace

int motion_code(analysis::Motion m) {
  switch (m) {
    case analysis::Motion::Flat:
      return 0;
    case analysis::Motion::Buckled:
      return 1;
    case analysis::Motion::Lco:
      return 2;
    case analysis::Motion::QuasiPeriodic:
      return 3;
    case analysis::Motion::Chaotic:
      return 4;
    case analysis::Motion::Diverged:
      return 5;
    case analysis::Motion::Undetermined:
      return 6;
  }
  return 6;
}

analysis::Motion motion_from_code(int code) {
  static const analysis::Motion all[] = {
      analysis::Motion::Flat,          analysis::Motion::Buckled, analysis::Motion::Lco,
      analysis::Motion::QuasiPeriodic, analysis::Motion::Chaotic, analysis::Motion::Diverged,
      analysis::Motion::Undetermined};
  if (code < 0 || code > 6)
    throw Error(ErrorKind::Input, "motion", fmt::format("code must be 0..6 (got {})", code));
  return all[code];
}

int status_code(const std::string& status) {
  if (status == "completed") return 0;
  if (status == "diverged") return 1;
  return 2;
}

void write_point_file(const std::string& path, const PointResult& r, std::string_view tool,
                      int argc, const char* const* argv) {
  // A point file is a member of the map's point folder: a FIFO planted there is replaced,
  // never opened (a writer into it would wait forever).
  OutputOptions oo;
  oo.replace_special = true;
  AtomicOutput out(path, oo);
  File& f = out.file();
  write_provenance(f, tool, argc, argv, "TAIFUN map point");
  f.set_string_attr("taifun_file_kind", "map-point");
  f.set_int_attr("taifun_schema_version", kMapPointSchemaVersion);
  f.set_int_attr("result_version", kMapResultVersion);
  f.set_string_attr("key", r.key);
  f.set_string_attr("point", r.label);
  f.set_string_attr("axis_identifiers", join_lines(r.axis_identifiers));
  f.set_doubles_attr("axis_values", r.axis_values);
  f.write_text("case_text", r.case_text, "canonical effective case of the point (the key's text)");
  f.set_string_attr("motion", analysis::to_string(r.motion));
  f.set_int_attr("motion_code", motion_code(r.motion));
  f.set_string_attr("motion_reason", r.motion_reason);
  put(f, "amplitude", r.amplitude);
  put(f, "omega", 2.0 * std::numbers::pi * r.frequency);
  f.set_int_attr("peaks_per_period", r.peaks_per_period);
  put(f, "static_deflection", r.static_deflection);
  put(f, "max_deflection", r.max_deflection);
  put(f, "mean", r.mean);
  put(f, "chaos_k", r.chaos_k);
  put(f, "lyapunov", r.lyapunov);
  f.set_string_attr("lyapunov_reason", r.lyapunov_reason);
  f.set_string_attr("status", r.status);
  f.set_string_attr("status_message", r.status_message);
  put(f, "tau_end", r.tau_end);
  put(f, "from_tau", r.from_tau);
  f.set_int_attr("steps", static_cast<std::int64_t>(r.steps));
  put(f, "runtime", r.runtime);
  put(f, "xi", r.xi);
  out.commit();
}

PointResult read_point_file(const std::string& path) {
  return read_point_file(File::open_read(path));
}

PointResult read_point_file(const File& f) {
  const std::string& path = f.file_name();
  auto need = [&](bool ok, const std::string& why) {
    if (!ok) throw Error(ErrorKind::Input, path, why);
  };
  PointResult r;
  try {
    need(f.has_attr("taifun_file_kind") && f.string_attr("taifun_file_kind") == "map-point",
         "not a taifun-map point file");
    need(f.has_attr("result_version") && f.int_attr("result_version") == kMapResultVersion,
         fmt::format("written by a taifun-map of another result version (this one: {})",
                     kMapResultVersion));
    r.key = f.string_attr("key");
    r.label = f.string_attr("point");
    r.axis_identifiers = split_lines(f.string_attr("axis_identifiers"));
    r.axis_values = f.doubles_attr("axis_values");
    r.case_text = f.open_dataset("case_text").read_text();
    r.motion = motion_from_code(static_cast<int>(f.int_attr("motion_code")));
    r.motion_reason = f.string_attr("motion_reason");
    r.amplitude = f.double_attr("amplitude");
    r.frequency = f.double_attr("omega") / (2.0 * std::numbers::pi);
    r.peaks_per_period = static_cast<int>(f.int_attr("peaks_per_period"));
    r.static_deflection = f.double_attr("static_deflection");
    r.max_deflection = f.double_attr("max_deflection");
    r.mean = f.double_attr("mean");
    r.chaos_k = f.double_attr("chaos_k");
    r.lyapunov = f.double_attr("lyapunov");
    r.lyapunov_reason = f.string_attr("lyapunov_reason");
    r.status = f.string_attr("status");
    r.status_message = f.string_attr("status_message");
    r.tau_end = f.double_attr("tau_end");
    r.from_tau = f.double_attr("from_tau");
    r.steps = static_cast<std::uint64_t>(f.int_attr("steps"));
    r.runtime = f.double_attr("runtime");
    r.xi = f.double_attr("xi");
  } catch (const Error& e) {
    // Whatever is wrong with the file (a missing or mistyped attribute, a corrupt object), it
    // is not a usable point: an input error (a run recomputes the point).
    if (e.kind() == ErrorKind::Input) throw;
    throw Error(ErrorKind::Input, path, std::string("unusable point file: ") + e.what());
  }
  return r;
}

void write_map_file(const std::string& path, const std::vector<MapAxis>& axes,
                    const std::vector<PointResult>& results, const MapFileInfo& info,
                    std::string_view tool, int argc, const char* const* argv) {
  std::size_t n = 1;
  for (const MapAxis& a : axes) n *= a.values.size();
  if (results.size() != n)
    throw Error(ErrorKind::Internal, path,
                fmt::format("{} results for {} points", results.size(), n));
  AtomicOutput out(path);
  File& f = out.file();
  write_provenance(f, tool, argc, argv, "TAIFUN post-flutter map");
  f.set_string_attr("taifun_file_kind", "map");
  f.set_int_attr("taifun_schema_version", kMapSchemaVersion);
  f.set_int_attr("result_version", kMapResultVersion);
  f.set_string_attr("case_file", info.case_file);
  if (info.raw.size() <= kMaxAttributeBytes) f.set_string_attr("case_text", info.raw);
  f.set_string_attr("case_sets", join_lines(info.sets));
  std::string axes_text;
  for (const auto& a : axes) axes_text += a.given + "\n";
  f.set_string_attr("axes", axes_text);
  std::string dim_names;
  for (const auto& a : axes) dim_names += (dim_names.empty() ? "" : " ") + a.name;
  f.set_string_attr("axis_dimensions", dim_names);
  f.write_text("input", info.raw, "the case file as read (raw text)");

  Dims dims;
  std::vector<Dataset> scales;
  for (const MapAxis& a : axes) {
    dims.push_back(a.values.size());
    Dataset d = f.write_vector(a.name, std::span<const double>(a.values), a.unit, a.identifier);
    d.make_scale(a.name);
    d.set_string_attr("taifun_identifier", a.identifier);
    scales.push_back(std::move(d));
  }
  auto attach = [&](const Dataset& d) {
    for (unsigned k = 0; k < scales.size(); ++k) d.attach_scale(scales[k], k);
  };
  auto real = [&](const char* name, auto get, const char* units, const char* long_name) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = get(results[i]);
    Dataset d = f.write_array(name, std::span<const double>(v), dims, units, long_name);
    attach(d);
    return d;
  };
  auto integer = [&](const char* name, auto get, const char* long_name) {
    std::vector<std::int64_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = get(results[i]);
    Dataset d = f.write_array(name, std::span<const std::int64_t>(v), dims, "1", long_name);
    attach(d);
    return d;
  };
  using R = PointResult;
  Dataset m = integer(
      "motion", [](const R& r) { return motion_code(r.motion); },
      "motion after the transient (analysis/motion.hpp)");
  const std::int64_t mflags[7] = {0, 1, 2, 3, 4, 5, 6};
  m.set_ints_attr("flag_values", std::span<const std::int64_t>(mflags, 7));
  m.set_string_attr("flag_meanings", kMotionMeanings);
  real(
      "amplitude", [](const R& r) { return r.amplitude; }, "1",
      "lco: half peak-to-peak of w/h at the analysis point over the window");
  real(
      "omega", [](const R& r) { return 2.0 * std::numbers::pi * r.frequency; }, "1",
      "lco: 2 pi / period of the motion (rad per unit tau)");
  integer(
      "peaks_per_period", [](const R& r) { return r.peaks_per_period; },
      "lco: maxima per period (0 where not periodic)");
  real(
      "static_deflection", [](const R& r) { return r.static_deflection; }, "1",
      "flat, buckled: w/h of the state at rest at the analysis point");
  real(
      "max_deflection", [](const R& r) { return r.max_deflection; }, "1",
      "max |w/h| at the analysis point over the window");
  real(
      "chaos_k", [](const R& r) { return r.chaos_k; }, "1",
      "median K of the 0-1 test for chaos (where computed; ~0 regular, ~1 chaotic)");
  real(
      "lyapunov", [](const R& r) { return r.lyapunov; }, "1",
      "largest Lyapunov exponent per unit tau (Benettin) over the window");
  Dataset s = integer(
      "status", [](const R& r) { return status_code(r.status); }, "status of the run");
  const std::int64_t sflags[3] = {0, 1, 2};
  s.set_ints_attr("flag_values", std::span<const std::int64_t>(sflags, 3));
  s.set_string_attr("flag_meanings", kStatusMeanings);
  real(
      "runtime", [](const R& r) { return r.runtime; }, "s", "wall time of the point");
  real(
      "window_start", [](const R& r) { return r.from_tau; }, "1",
      "tau from which the motion was classified (Skip until tau)");
  real(
      "tau_end", [](const R& r) { return r.tau_end; }, "1", "end of the run (tau)");
  for (auto& d : scales) d.close();
  m.close();
  s.close();
  out.commit();
}

}  // namespace taifun::io
