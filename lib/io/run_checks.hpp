#pragma once
// The convergence checks of a run in its history file (schemas/history.json, root attributes):
// max_abs_w [1] (max |w/h| on the checks' grid), high_mode_energy_share [1], numerical_divergence
// (0/1) and warnings (a JSON list of the run's warnings: assembly, memory check, convergence
// checks).
#include <string>
#include <vector>

#include "h5/hdf5.hpp"

namespace taifun::io {

struct RunChecks {
  double max_abs_w = 0;
  double high_mode_energy_share = 0;
  bool numerical_divergence = false;
  std::vector<std::string> warnings;
};

void write_run_checks(const Group& root, const RunChecks& checks);

}  // namespace taifun::io
