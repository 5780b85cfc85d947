#include "study/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "input/parameters.hpp"

namespace taifun::study {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto at = s.find(sep, start);
    parts.push_back(
        s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
  return parts;
}

// A value of the axis's identifier, checked by the registry's own parser (so that an axis
// accepts exactly what the input file accepts: "1.0d-3", integers for Int identifiers).
double parse_number(const input::ParameterSpec& spec, std::string_view text,
                    const std::string& what) {
  input::Value v;
  std::string error;
  if (!input::parse_value(spec, text, v, error)) throw Error(ErrorKind::Usage, what, error);
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<int>(v);
}

// The shortest text that reads back as the same double (fmt's "{}"), integers without ".0".
std::string value_text(const input::ParameterSpec& spec, double v) {
  if (spec.type == input::ValueType::Int) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{}", v);
}

// The identifier of an indexed spec without "(k)": "Ply angle", "Start surface plot".
std::string indexed_base(const input::ParameterSpec& spec) {
  return std::string(trim(std::string_view(spec.identifier).substr(0, spec.identifier.size() - 3)));
}

// "Ply angle (2, -15)": the indexed spec and its indices, when `text` is an indexed identifier
// followed by a parenthesised list of integers (each optionally negative); `spec` stays null
// when the text before '(' is not an indexed identifier (then it is looked up whole).
struct IndexedAxis {
  const input::ParameterSpec* spec = nullptr;
  std::vector<int> indices;
};

IndexedAxis parse_indexed(std::string_view text, const std::string& what) {
  IndexedAxis out;
  if (text.empty() || text.back() != ')') return out;
  const auto open = text.rfind('(');
  if (open == std::string_view::npos) return out;
  const std::string base(trim(text.substr(0, open)));
  const input::Lookup l = input::find_identifier(base + " (1)");
  if (l.spec == nullptr || !l.spec->indexed) {
    if (const input::Lookup s = input::find_identifier(base); s.spec != nullptr && !s.spec->indexed)
      throw Error(ErrorKind::Usage, what,
                  fmt::format("'{}' is not an indexed identifier; give it without '(...)'",
                              s.spec->identifier));
    return out;
  }
  out.spec = l.spec;
  const std::string_view inner = text.substr(open + 1, text.size() - open - 2);
  for (std::string_view part : split(inner, ',')) {
    part = trim(part);
    int k = 0;
    const char* first = part.data();
    const char* last = first + part.size();
    const bool negated = !part.empty() && *first == '-';
    auto [ptr, ec] = std::from_chars(first + (negated ? 1 : 0), last, k);
    if (part.empty() || ec != std::errc() || ptr != last || k < 1)
      throw Error(ErrorKind::Usage, what,
                  fmt::format("'{}': index {} is not an integer >= 1 (a list such as (2,15), a "
                              "minus sign for the negated value: (1,-2))",
                              l.spec->identifier, input::echo(part)));
    for (int j : out.indices)
      if (std::abs(j) == k)
        throw Error(ErrorKind::Usage, what,
                    fmt::format("'{}': index {} given twice", l.spec->identifier, k));
    out.indices.push_back(negated ? -k : k);
  }
  return out;
}

}  // namespace

std::vector<std::string> Axis::identifiers() const {
  if (indices.empty()) return {identifier};
  std::vector<std::string> out;
  for (int k : indices) out.push_back(input::indexed_identifier(*spec, std::abs(k)));
  return out;
}

std::vector<std::string> Axis::set_lines(std::size_t i) const {
  if (indices.empty()) return {identifier + " = " + texts.at(i)};
  std::vector<std::string> out;
  for (int k : indices) {
    const double v = values.at(i);
    // The negated value of a minus index (0 stays "0", not "-0").
    const std::string text = k > 0 ? texts.at(i) : value_text(*spec, v == 0 ? 0.0 : -v);
    out.push_back(input::indexed_identifier(*spec, std::abs(k)) + " = " + text);
  }
  return out;
}

bool Axis::sets(const input::ParameterSpec& s, int k) const {
  if (&s != spec) return false;
  if (indices.empty()) return k == 0;
  return std::any_of(indices.begin(), indices.end(), [&](int j) { return std::abs(j) == k; });
}

std::string dimension_name(std::string_view identifier) {
  std::string out;
  bool pending = false;
  for (char c : identifier) {
    const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if ((l >= 'a' && l <= 'z') || (l >= '0' && l <= '9')) {
      if (pending && !out.empty()) out.push_back('_');
      pending = false;
      out.push_back(l);
    } else {
      pending = true;
    }
  }
  return out;
}

Axis parse_axis(std::string_view given_in) {
  const std::string given(given_in);
  const std::string what = "--axis " + input::echo(given);
  const auto eq = given.find('=');
  if (eq == std::string::npos)
    throw Error(ErrorKind::Usage, what,
                "expected 'Identifier=a:b:step' or 'Identifier=v1,v2,...' (no '=')");
  const std::string_view id_text = trim(std::string_view(given).substr(0, eq));
  const std::string_view values_text = trim(std::string_view(given).substr(eq + 1));
  const IndexedAxis ix = parse_indexed(id_text, what);
  const input::Lookup l = ix.spec ? input::Lookup{ix.spec, 0, false} : input::find_identifier(id_text);
  if (l.spec == nullptr) {
    const input::Lookup as_indexed = input::find_identifier(std::string(id_text) + " (1)");
    if (as_indexed.spec != nullptr && as_indexed.spec->indexed)
      throw Error(ErrorKind::Usage, what,
                  fmt::format("'{0}' is an indexed identifier: give its index, e.g. '{1} (2)=...', "
                              "or several that move together, '{1} (2,15)=...'",
                              as_indexed.spec->identifier, indexed_base(*as_indexed.spec)));
    const input::Suggestion s = input::nearest_identifier(id_text);
    throw Error(ErrorKind::Usage, what,
                fmt::format("unknown identifier {}{}", input::echo(id_text),
                            s.spec ? fmt::format(" (did you mean '{}'?)", s.spec->identifier)
                                   : std::string()));
  }
  const input::ParameterSpec& spec = *l.spec;
  if (spec.indexed && ix.indices.empty())
    throw Error(ErrorKind::Usage, what,
                fmt::format("'{0}' is an indexed identifier: give its index, e.g. '{1} (2)=...', "
                            "or several that move together, '{1} (2,15)=...'",
                            spec.identifier, indexed_base(spec)));
  if (spec.type != input::ValueType::Real && spec.type != input::ValueType::Int)
    throw Error(ErrorKind::Usage, what,
                fmt::format("'{}' is not numeric ({}); an axis takes a real or integer identifier",
                            spec.identifier, input::to_string(spec.type)));
  if (values_text.empty()) throw Error(ErrorKind::Usage, what, "no values after '='");

  Axis axis;
  axis.spec = &spec;
  axis.indices = ix.indices;
  if (axis.indices.empty()) {
    axis.identifier = spec.identifier;
    axis.name = dimension_name(spec.identifier);
  } else {
    // "Ply angle (2,-15)" and "ply_angle_2_m15".
    const std::string head = spec.identifier.substr(0, spec.identifier.size() - 2);
    axis.identifier = head;
    axis.name = dimension_name(indexed_base(spec));
    for (std::size_t j = 0; j < axis.indices.size(); ++j) {
      const int k = axis.indices[j];
      axis.identifier += fmt::format("{}{}", j ? "," : "", k);
      axis.name += fmt::format("_{}{}", k < 0 ? "m" : "", std::abs(k));
    }
    axis.identifier += ")";
  }
  axis.given = given;
  const bool is_range = values_text.find(':') != std::string_view::npos;
  if (is_range) {
    const auto parts = split(values_text, ':');
    if (parts.size() != 3 || values_text.find(',') != std::string_view::npos)
      throw Error(ErrorKind::Usage, what, "a range is 'a:b:step' (three numbers)");
    const double a = parse_number(spec, trim(parts[0]), what + ": start");
    const double b = parse_number(spec, trim(parts[1]), what + ": end");
    const double step = parse_number(spec, trim(parts[2]), what + ": step");
    if (step == 0.0) throw Error(ErrorKind::Usage, what, "step must not be 0");
    if (b != a && ((b - a) > 0) != (step > 0))
      throw Error(ErrorKind::Usage, what,
                  fmt::format("step {} goes away from the end {} (start {})", step, b, a));
    const double span = (b - a) / step;  // >= 0
    const double n_real = std::floor(span + 1e-9) + 1;
    if (!(n_real <= static_cast<double>(kMaxAxisValues)))
      throw Error(ErrorKind::Usage, what,
                  fmt::format("{} values; at most {} on one axis", n_real, kMaxAxisValues));
    const auto n = static_cast<std::size_t>(n_real);
    for (std::size_t k = 0; k < n; ++k) {
      double v = a + static_cast<double>(k) * step;
      // Snap to 12 significant digits so that 0.1 steps give 0.3, not 0.30000000000000004
      // (a value well inside the range; the end itself when (b - a)/step is integral).
      v = std::stod(fmt::format("{:.12g}", v));
      if (k + 1 == n && std::abs(span - std::round(span)) <= 1e-9) v = b;
      if (spec.type == input::ValueType::Int && v != std::round(v))
        throw Error(ErrorKind::Usage, what,
                    fmt::format("'{}' takes integers; the range gives {}", spec.identifier, v));
      axis.values.push_back(v);
    }
  } else {
    const auto parts = split(values_text, ',');
    if (parts.size() > kMaxAxisValues)
      throw Error(ErrorKind::Usage, what,
                  fmt::format("{} values; at most {} on one axis", parts.size(), kMaxAxisValues));
    for (std::string_view p : parts) {
      p = trim(p);
      if (p.empty()) throw Error(ErrorKind::Usage, what, "an empty value in the list");
      axis.values.push_back(parse_number(spec, p, what));
    }
  }
  for (std::size_t i = 0; i < axis.values.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axis.values[i] == axis.values[j])
        throw Error(ErrorKind::Usage, what, fmt::format("value {} given twice", axis.values[i]));
  for (double v : axis.values) axis.texts.push_back(value_text(spec, v));
  return axis;
}

std::vector<Axis> parse_axes(const std::vector<std::string>& given, std::string_view option) {
  std::vector<Axis> axes;
  for (const std::string& g : given) {
    Axis a;
    try {
      a = parse_axis(g);
    } catch (const Error& e) {
      if (option == "--axis") throw;
      // The same rule, named by the option the user typed.
      std::string msg = e.what();
      if (msg.rfind("--axis", 0) == 0) msg = std::string(option) + msg.substr(6);
      throw Error(e.kind(), "", msg);
    }
    for (const Axis& b : axes)
      if (b.spec == a.spec &&
          (a.indices.empty() ||
           std::any_of(a.indices.begin(), a.indices.end(),
                       [&](int k) { return b.sets(*a.spec, std::abs(k)); })))
        throw Error(
            ErrorKind::Usage, fmt::format("{} {}", option, input::echo(g)),
            fmt::format("'{}' is already an axis ({})", a.identifier, input::echo(b.given)));
    axes.push_back(std::move(a));
  }
  const double total = [&] {
    double t = 1;
    for (const Axis& a : axes) t *= static_cast<double>(a.size());
    return t;
  }();
  if (total > static_cast<double>(kMaxGridPoints))
    throw Error(ErrorKind::Usage, std::string(option),
                fmt::format("the grid has {} points; at most {}", total, kMaxGridPoints));
  return axes;
}

std::vector<std::string> split_axes(std::string_view list) {
  std::vector<std::string> out;
  for (std::string_view p : split(list, ';')) {
    p = trim(p);
    if (!p.empty()) out.emplace_back(p);
  }
  return out;
}

Error point_error(const Error& e, const std::vector<Axis>& axes, const std::string& where) {
  // The point's lines are applied after the user's --set lines, so a "--set" value of an axis
  // identifier is the point's own (structured fields, no message parsing).
  const bool from_point = e.location().file == input::to_string(input::Source::Override) &&
                          e.location().line == 0 &&
                          std::any_of(axes.begin(), axes.end(),
                                      [&](const Axis& a) {
                                        const auto ids = a.identifiers();
                                        return std::find(ids.begin(), ids.end(), e.subject()) !=
                                               ids.end();
                                      });
  return (from_point ? Error(e.kind(), e.subject(), e.reason()) : e).within(where);
}

void refuse_sets_on_axes(const std::vector<std::string>& sets, const std::vector<Axis>& axes,
                         std::string_view option) {
  for (const std::string& line : sets) {
    const std::size_t sep = line.find_first_of("=:");
    if (sep == std::string::npos) continue;
    const input::Lookup l = input::find_identifier(std::string_view(line).substr(0, sep));
    if (l.spec == nullptr || l.bad_index || (l.spec->indexed && l.index == 0)) continue;
    for (const Axis& a : axes)
      if (a.sets(*l.spec, l.index))
        throw Error(ErrorKind::Usage, fmt::format("--set '{}'", line),
                    fmt::format("{} is also the axis {} '{}': the axis value would override it "
                                "at every point; drop one of them",
                                input::indexed_identifier(*l.spec, l.index), option, a.given));
  }
}

input::ParameterSet base_parameters(const std::string& raw, const std::string& file,
                                    const input::LoadOptions& options) {
  input::ParameterSet p = input::ParameterSet::parse(raw, file);
  for (const std::string& line : options.sets) p.apply_override(line);
  return p;
}

void refuse_missing_indices(const std::vector<Axis>& axes, const input::ParameterSet& base,
                            std::string_view option) {
  const int modes = base.integer("Number of modes") * base.integer("Spanwise modes");
  // The indices `base` sets for any identifier of a family ("Ply ", "Material "): the plies or
  // materials the case defines.
  auto family_indices = [&](std::string_view prefix) {
    std::vector<int> ks;
    for (const input::Entry* e : base.entries())
      if (e->index > 0 && e->spec->identifier.rfind(prefix, 0) == 0) ks.push_back(e->index);
    std::sort(ks.begin(), ks.end());
    ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
    return ks;
  };
  auto listed = [](const std::vector<int>& ks) {
    std::string s;
    for (std::size_t j = 0; j < ks.size(); ++j) s += fmt::format("{}{}", j ? ", " : "", ks[j]);
    return s;
  };
  for (const Axis& a : axes) {
    const std::string& id = a.spec->identifier;
    const std::string what = fmt::format("{} '{}'", option, a.given);
    for (int signed_k : a.indices) {
      const int k = std::abs(signed_k);
      const std::string named = input::indexed_identifier(*a.spec, k);
      struct Family {
        std::string_view prefix, noun, plural;
      };
      for (const Family& f : {Family{"Ply ", "ply", "plies"},
                              Family{"Material ", "material", "materials"}}) {
        if (id.rfind(f.prefix, 0) != 0) continue;
        const std::vector<int> ks = family_indices(f.prefix);
        if (std::find(ks.begin(), ks.end(), k) != ks.end()) continue;
        throw Error(ErrorKind::Usage, what,
                    ks.empty() ? fmt::format("{}: the case has no {} {} (it defines no {}: "
                                             "'{}' needs the ply stack of Plate model = "
                                             "'laminate' in the input file)",
                                             named, f.noun, k, f.plural, id)
                               : fmt::format("{}: the case has no {} {} (its {}: {})", named,
                                             f.noun, k, f.plural, listed(ks)));
      }
      const bool per_mode = id == "Initial displ. (k)" || id == "Initial velocity (k)" ||
                            id == "Damping ratio of mode (k)";
      if (per_mode && k > modes)
        throw Error(ErrorKind::Usage, what,
                    fmt::format("{}: the case has no mode {} (Number of modes x Spanwise modes "
                                "= {})",
                                named, k, modes));
      const bool known_family = per_mode || id.rfind("Ply ", 0) == 0 ||
                                id.rfind("Material ", 0) == 0;
      if (!known_family && base.find(named) == nullptr)
        throw Error(ErrorKind::Usage, what,
                    fmt::format("{}: the case does not set it (an axis changes a value the case "
                                "has; set it in the input file first)",
                                named));
    }
  }
}

input::LoadOptions with_point_lines(input::LoadOptions base,
                                    const std::vector<std::string>& point_lines) {
  base.sets.insert(base.sets.end(), point_lines.begin(), point_lines.end());
  return base;
}

std::size_t point_count(const std::vector<Axis>& axes) {
  std::size_t n = 1;
  for (const Axis& a : axes) n *= a.size();
  return n;
}

std::vector<std::size_t> point_index(const std::vector<Axis>& axes, std::size_t flat) {
  if (flat >= point_count(axes))
    throw Error(ErrorKind::Internal, "point_index", fmt::format("point {} out of range", flat));
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    idx[k] = flat % axes[k].size();
    flat /= axes[k].size();
  }
  return idx;
}

std::vector<std::string> point_set_lines(const std::vector<Axis>& axes, std::size_t flat) {
  const auto idx = point_index(axes, flat);
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < axes.size(); ++k)
    for (std::string& l : axes[k].set_lines(idx[k])) lines.push_back(std::move(l));
  return lines;
}

}  // namespace taifun::study
