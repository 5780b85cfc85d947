#include "io/history_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/history.hpp"
#include "io/detail/layout_check.hpp"
#include "modes/limits.hpp"

namespace taifun::io {

namespace {

[[noreturn]] void bad(const File& f, const char* dataset, const std::string& why) {
  throw Error(ErrorKind::Input, f.file_name() + ":/" + dataset, why);
}

void check_time(const File& f) {
  if (!f.exists("time")) return;  // each reader names what it needs
  const std::vector<double> t = f.open_dataset("time").read_doubles();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) bad(f, "time", fmt::format("not finite at row {} ({})", i, t[i]));
    if (i > 0 && !(t[i] > t[i - 1]))
      bad(f, "time",
          fmt::format("must increase strictly (row {}: {} after {})", i, t[i], t[i - 1]));
  }
}

void check_x(const File& f) {
  if (!f.exists("x")) return;
  const std::vector<double> x = f.open_dataset("x").read_doubles();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(std::isfinite(x[i]) && x[i] >= 0 && x[i] <= 1))
      bad(f, "x", fmt::format("xi of plot point {} must be finite in [0, 1] (got {})", i + 1, x[i]));
}

void check_modes(const File& f) {
  const std::pair<const char*, int> indices[] = {{"mode_m", modes::kMaxStreamwiseModes},
                                                 {"mode_n", modes::kMaxSpanwiseModes}};
  for (const auto& [name, limit] : indices) {
    if (!f.exists(name)) continue;
    const std::vector<std::int64_t> v = f.open_dataset(name).read_ints();
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] < 1 || v[k] > limit)
        bad(f, name, fmt::format("mode {} has index {} (must be 1..{})", k + 1, v[k], limit));
  }
  if (f.exists("mode_n") && f.exists("derived")) {
    const Group d = f.open_group("derived");
    if (d.has_attr("aspect_ratio") && d.double_attr("aspect_ratio") == 0.0)
      for (std::int64_t n : f.open_dataset("mode_n").read_ints())
        if (n != 1) bad(f, "mode_n", fmt::format("the 2-D panel has mode_n = 1 only (got {})", n));
  }
}

}  // namespace

void check_history(const File& f) {
  const std::string kind = f.has_attr("taifun_file_kind") ? f.string_attr("taifun_file_kind") : "";
  if (kind != "history")
    throw Error(ErrorKind::Input, f.file_name(),
                kind.empty()
                    ? std::string("not a TAIFUN history file (no taifun_file_kind)")
                    : fmt::format("not a TAIFUN history file (taifun_file_kind = '{}')", kind));
  if (f.has_attr("taifun_schema_version")) {
    const std::int64_t v = f.int_attr("taifun_schema_version");
    if (v != kHistorySchemaVersion)
      throw Error(ErrorKind::Input, f.file_name(),
                  fmt::format("history schema version {} is not supported (this build reads {})",
                              v, kHistorySchemaVersion));
  }
  check_dimensions(f, history_layout());
  check_time(f);
  check_x(f);
  check_modes(f);
}

}  // namespace taifun::io
