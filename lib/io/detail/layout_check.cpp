#include "io/detail/layout_check.hpp"

#include <fmt/format.h>

#include <map>

#include "core/error.hpp"

namespace taifun::io {

namespace {
const std::vector<VariableDims> kHistory = {{"time", {"time"}},
                                            {"mode", {"mode"}},
                                            {"mode_m", {"mode"}},
                                            {"mode_n", {"mode"}},
                                            {"x", {"x"}},
                                            {"q", {"time", "mode"}},
                                            {"qdot", {"time", "mode"}},
                                            {"w", {"time", "x"}},
                                            {"wdot", {"time", "x"}},
                                            {"participation", {"time", "mode"}},
                                            {"mach", {"time"}},
                                            {"lambda", {"time"}},
                                            {"mu", {"time"}}};
const std::vector<VariableDims> kSurface = {
    {"time", {"time"}}, {"y", {"y"}}, {"x", {"x"}}, {"w", {"time", "y", "x"}}};
const std::vector<VariableDims> kAnalysis = {
    {"extremum", {"extremum"}},        {"amplitude", {"amplitude"}},
    {"extremum_tau", {"extremum"}},    {"extremum_value", {"extremum"}},
    {"extremum_is_max", {"extremum"}}, {"extremum_sample", {"extremum"}},
    {"amplitude_tau", {"amplitude"}},  {"amplitude_value", {"amplitude"}}};
const std::vector<VariableDims> kStudy = {
    {"run", {"run"}},           {"parameter_value", {"run"}}, {"classification", {"run"}},
    {"attempt", {"run"}},       {"diverged", {"run"}},        {"steps", {"run"}},
    {"log_decrement", {"run"}}, {"amplitude", {"run"}},       {"frequency", {"run"}},
    {"tau_end", {"run"}},       {"wall_seconds", {"run"}}};
const std::vector<VariableDims> kAdmittance = {{"s", {"s"}},
                                               {"mode", {"mode"}},
                                               {"mode_col", {"mode_col"}},
                                               {"mode_m", {"mode"}},
                                               {"mode_n", {"mode"}},
                                               {"H", {"s", "mode", "mode_col"}},
                                               {"I", {"s", "mode", "mode_col"}},
                                               {"S", {"mode", "mode_col"}},
                                               {"D", {"mode", "mode_col"}}};

std::string where_of(const Group& g, const char* name) {
  std::string p = g.path();
  if (p.empty() || p.back() != '/') p += '/';
  return g.file_name() + ":" + p + name;
}
}  // namespace

std::span<const VariableDims> history_layout() { return kHistory; }
std::span<const VariableDims> surface_layout() { return kSurface; }
std::span<const VariableDims> analysis_layout() { return kAnalysis; }
std::span<const VariableDims> study_layout() { return kStudy; }
std::span<const VariableDims> admittance_layout() { return kAdmittance; }

std::string dims_text(const Dims& d) {
  std::string s = "[";
  for (std::size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + std::to_string(d[i]);
  return s + "]";
}

void check_dimensions(const Group& g, std::span<const VariableDims> layout) {
  struct Size {
    std::uint64_t n;
    std::string from;  // the variable that fixed it
  };
  std::map<std::string, Size> size;
  std::map<std::string, Dims> shape;
  for (const VariableDims& v : layout) {
    if (!g.exists(v.name)) continue;
    Dims d;
    try {
      d = g.open_dataset(v.name).dims();
    } catch (const Error&) {
      throw Error(ErrorKind::Io, where_of(g, v.name), "is not a dataset");
    }
    if (d.size() != v.dims.size()) {
      std::string names;
      for (std::size_t i = 0; i < v.dims.size(); ++i)
        names += (i ? ", " : "") + std::string(v.dims[i]);
      throw Error(ErrorKind::Io, where_of(g, v.name),
                  fmt::format("shape {} does not match [{}] (rank {}, expected {})", dims_text(d),
                              names, d.size(), v.dims.size()));
    }
    shape[v.name] = d;
  }
  // Coordinate variables fix the size of their dimension first, then the first user.
  for (const VariableDims& v : layout)
    if (shape.count(v.name) && v.dims.size() == 1 && v.name == std::string(v.dims[0]))
      size[v.name] = {shape[v.name][0], v.name};
  for (const VariableDims& v : layout) {
    if (!shape.count(v.name)) continue;
    const Dims& d = shape[v.name];
    std::string bad;
    for (std::size_t i = 0; i < d.size(); ++i) {
      auto [it, fresh] = size.try_emplace(v.dims[i], Size{d[i], v.name});
      if (!fresh && it->second.n != d[i])
        bad += fmt::format("{}{} [{}]{}", bad.empty() ? "" : ", ", v.dims[i], it->second.n,
                           it->second.from == v.dims[i] ? "" : " (from " + it->second.from + ")");
    }
    if (!bad.empty())
      throw Error(ErrorKind::Io, where_of(g, v.name),
                  fmt::format("shape {} does not match {}", dims_text(d), bad));
  }
}

void check_file_dimensions(const File& f) {
  const std::string kind = f.has_attr("taifun_file_kind") ? f.string_attr("taifun_file_kind") : "";
  if (kind == "history") {
    check_dimensions(f, kHistory);
    if (f.exists("analysis")) check_dimensions(f.open_group("analysis"), kAnalysis);
    if (f.exists("admittance")) check_dimensions(f.open_group("admittance"), kAdmittance);
  } else if (kind == "surface") {
    check_dimensions(f, kSurface);
  } else if (kind == "analysis") {
    check_dimensions(f, kAnalysis);
  } else if (kind == "study") {
    check_dimensions(f, kStudy);
  } else if (kind == "admittance") {
    check_dimensions(f, kAdmittance);
  } else {
    throw Error(ErrorKind::Io, f.file_name(),
                kind.empty() ? std::string("not a TAIFUN file (no taifun_file_kind)")
                             : fmt::format("unknown taifun_file_kind '{}'", kind));
  }
}

}  // namespace taifun::io
