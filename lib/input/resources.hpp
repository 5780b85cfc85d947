#pragma once
// What a case will cost, estimated from the validated case before any work: time steps, bytes
// of output, bytes of memory (plate model, plot-point shapes, the potential-flow table and its
// memory states s_max/ds) and runs of a study. A case above a limit is refused with
// Error(Input) naming the identifier, the estimate and the limit, e.g.
//   "case.inp:65: Max tau: 1e+308 / Delta tau = 1e+311 time steps (limit 1e+09, --max-steps)".
// The limits are options of taifun-run (--max-steps, --max-output-bytes, --max-memory,
// --max-runs); the defaults are far above the thesis cases, the examples and the test suite
// (the largest thesis run: 12 modes, Delta tau = 2e-5, Max tau = 10, 5e5 steps, ~0.2 GB).
#include <functional>
#include <string>

#include "core/limits.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"

namespace taifun::input {

// The limits themselves are the process's resource rule (core/limits.hpp).
using taifun::ResourceLimits;

struct ResourceEstimate {
  double steps = 0;          // Max tau / Delta tau
  double history_bytes = 0;  // one run's history (uncompressed)
  double surface_bytes = 0;  // one run's surface grid (Plot surface solution)
  double output_bytes = 0;   // history + surface
  double table_rows = 0;     // potential flow: rows of the admittance table
  double memory_states = 0;  // potential flow: past states in memory, s_max / ds
  double memory_bytes = 0;   // one run
};

// The estimate for a case (constant flow; a trajectory run is estimated at the case's own
// Mach number and lambda).
// `output_every`: taifun-run --output-every (every n-th step stored).
ResourceEstimate estimate_resources(const Configuration& c, int output_every = 1);

// Refuses a case above a limit (Error(Input), located by the identifier's line in
// `parameters`). A study is checked at both ends of its parameter range.
// Runs of a study: a parameter iteration counts its runs (--max-runs), kept interim histories
// add up (--max-output-bytes).
// Delta tau = 'auto': `choose_step` sets the step of a configuration (the run's rule,
// integrate::resolve_auto_step, which input cannot call); without it the step-dependent
// estimates of such a case are left to the run.
using StepChooser = std::function<void(Configuration&)>;
void check_resources(const ParameterSet& parameters, const Configuration& c,
                     const ResourceLimits& limits,
                     const std::string& file, int output_every = 1,
                     const StepChooser& choose_step = {});

using taifun::format_bytes;

}  // namespace taifun::input
