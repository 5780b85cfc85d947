#include "io/run_checks.hpp"

#include "core/json.hpp"


namespace taifun::io {

void write_run_checks(const Group& root, const RunChecks& c) {
  root.set_double_attr("max_abs_w", c.max_abs_w);
  root.set_double_attr("high_mode_energy_share", c.high_mode_energy_share);
  root.set_int_attr("numerical_divergence", c.numerical_divergence ? 1 : 0);
  root.set_string_attr("warnings", taifun::json_text(Json(c.warnings)));
}

}  // namespace taifun::io
