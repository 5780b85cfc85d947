#include "io/history_reader.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"
#include "h5/output.hpp"
#include "input/registry.hpp"
#include "io/detail/layout_check.hpp"
#include "io/history_check.hpp"
#include "modes/limits.hpp"

namespace taifun::io {

input::ParameterSet read_parameters(const Group& g) {
  input::ParameterSet p;
  for (const std::string& name : g.attr_names()) {
    const input::Lookup lk = input::find_identifier(name);
    if (!lk.spec) continue;  // long_name, input_file, ...
    const Attribute a = g.open_attr(name);
    std::string value;
    switch (lk.spec->type) {
      case input::ValueType::Real:
        // The word of a Real identifier (Delta tau = 'auto') is stored as a string.
        if (!lk.spec->word.empty() && a.is_string()) {
          value = fmt::format("'{}'", a.read_string());
          break;
        }
        value = fmt::format("{:.17g}", a.read_double());
        break;
      case input::ValueType::Int:
        value = fmt::format("{}", a.read_int());
        break;
      case input::ValueType::Bool:
      case input::ValueType::Identifier:
        value = a.read_string();
        break;
      default:
        value = fmt::format(
            "'{}'", a.read_string());  // not "'" + s + "'": GCC 12 -Wrestrict false positive
    }
    p.apply_override(name + " = " + value);
  }
  return p;
}

HistoryData read_history(const File& f) {
  HistoryData h;
  for (const char* name : {"time", "x", "w"})
    if (!f.exists(name))
      throw Error(ErrorKind::Io, f.file_name(),
                  fmt::format("not a TAIFUN history: no dataset '{}'", name));
  // The one validation of every reader (kind, version, dimensions, time, x, modes), before
  // anything is indexed.
  check_history(f);
  h.time = f.open_dataset("time").read_doubles();
  h.x = f.open_dataset("x").read_doubles();
  h.w = f.open_dataset("w").read_matrix();
  if (static_cast<std::size_t>(h.w.rows()) != h.time.size() ||
      static_cast<std::size_t>(h.w.cols()) != h.x.size())
    throw Error(ErrorKind::Io, f.file_name() + ":/w",
                fmt::format("shape {} does not match time [{}], x [{}]",
                            dims_text({static_cast<std::uint64_t>(h.w.rows()),
                                       static_cast<std::uint64_t>(h.w.cols())}),
                            h.time.size(), h.x.size()));
  if (f.has_attr("status")) h.status = f.string_attr("status");
  if (!f.exists("input"))
    throw Error(ErrorKind::Io, f.file_name() + ":/input",
                "missing in the history file (the run's parameters)");
  h.parameters = read_parameters(f.open_group("input"));
  h.input_where = f.file_name() + ":/input";
  return h;
}

HistoryData read_history(const std::string& path) {
  HistoryData h;
  {
    const File f = open_input(path);
    h = read_history(f);
  }
  h.input_where = (path == "-" ? "<stdin>" : path) + ":/input";
  return h;
}

HistoryModel read_history_model(const File& h) {
  const std::string file = h.file_name();
  check_history(h);  // kind, version, dimensions, time, x, mode indices
  for (const char* p : {"model", "derived", "input", "mode_m", "mode_n", "q", "time"})
    if (!h.exists(p)) throw Error(ErrorKind::Input, file + ":/" + p, "missing in the history file");
  HistoryModel m;
  const std::string edges = h.open_group("model").string_attr("edges");
  if (const auto e = modes::parse_edge(edges))
    m.basis.edges = *e;
  else
    throw Error(ErrorKind::Input, file + ":/model",
                fmt::format("edges '{}' (expected {})", edges, modes::edge_words()));
  if (m.basis.edges == modes::Edge::Elastic) {
    const Group g = h.open_group("model");
    for (const char* a : {"stiffness_x", "stiffness_y"})
      if (!g.has_attr(a))
        throw Error(ErrorKind::Input, file + ":/model",
                    fmt::format("edges 'elastic' without the attribute '{}'", a));
    m.basis.stiffness_x = g.double_attr("stiffness_x");
    m.basis.stiffness_y = g.double_attr("stiffness_y");
  }
  m.basis.aspect_ratio = h.open_group("derived").double_attr("aspect_ratio");
  const std::vector<std::int64_t> mm = h.open_dataset("mode_m").read_ints();
  const std::vector<std::int64_t> mn = h.open_dataset("mode_n").read_ints();
  std::int64_t nx = 0;
  for (std::int64_t v : mm) nx = std::max(nx, v);
  const std::int64_t n = static_cast<std::int64_t>(mm.size());
  if (nx < 1 || nx > n || n % nx != 0 || n / nx > modes::kMaxSpanwiseModes ||
      nx > modes::kMaxStreamwiseModes)
    throw Error(ErrorKind::Input, file + ":/mode_m",
                fmt::format("{} modes with streamwise indices up to {}: not a modal basis", n, nx));
  m.basis.modes_x = static_cast<int>(nx);
  m.basis.modes_y = static_cast<int>(n / nx);
  for (std::int64_t k = 0; k < n; ++k)
    if (mm[k] != m.basis.m_of(static_cast<int>(k)) || mn[k] != m.basis.n_of(static_cast<int>(k)))
      throw Error(ErrorKind::Input, file + ":/mode_m",
                  fmt::format("mode {} has index ({}, {}); the modes must follow k = (n-1) Nx + m",
                              k + 1, mm[k], mn[k]));
  m.parameters = read_parameters(h.open_group("input"));
  m.input_where = file + ":/input";
  return m;
}

HistoryStates::HistoryStates(const File& f, int modes)
    : time_(f.open_dataset("time")), q_(f.open_dataset("q")) {
  const Dims qd = q_.dims();
  rows_ = time_.dims().at(0);
  if (qd.size() != 2 || qd[0] < rows_ || qd[1] != static_cast<std::uint64_t>(modes))
    throw Error(ErrorKind::Input, f.file_name() + ":/q",
                fmt::format("expected [time = {}, mode = {}]", rows_, modes));
}

std::vector<double> HistoryStates::times(std::uint64_t first, std::uint64_t n) const {
  return time_.read_rows(first, n);
}

std::vector<double> HistoryStates::states(std::uint64_t first, std::uint64_t n) const {
  return q_.read_rows(first, n);
}

}  // namespace taifun::io
