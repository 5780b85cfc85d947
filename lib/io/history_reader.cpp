#include "io/history_reader.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "input/registry.hpp"
#include "io/layout_check.hpp"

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
  // Every dataset against its dimensions (w of [time, x], q of [time, mode], ...), before
  // anything is indexed.
  check_dimensions(f, history_layout());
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
  if (f.exists("input")) {
    h.parameters = read_parameters(f.open_group("input"));
    h.has_parameters = true;
  }
  return h;
}

}  // namespace taifun::io
