#pragma once
// One run of a case from start to output file: assemble the models, march, write the time
// history atomically (schemas/history.json). Used by taifun-run and by the studies.
#include <cstdint>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "aero/potential_trajectory.hpp"
#include "analysis/analysis.hpp"
#include "core/log.hpp"
#include "input/config.hpp"
#include "integrate/integrate.hpp"
#include "io/admittance_cache.hpp"
#include "trajectory/trajectory.hpp"

namespace taifun::integrate {

struct CaseRunOptions {
  std::string output;              // file path, "-" for stdout, "" for <Output folder>/history.h5
  int output_every = 1;            // write every n-th step (and always the last state)
  double divergence_bound = 100.;  // |w/h| bound that declares divergence
  bool progress = true;            // progress bar on a terminal
  std::string tool = "taifun-run";
  int argc = 0;  // command line, for the provenance attributes
  const char* const* argv = nullptr;
  // Potential flow: a given admittance table (--admittance), else the cache (or computed).
  std::shared_ptr<const aero::AdmittanceTable> admittance;
  io::CacheOptions cache;
  bool verbose = true;  // model/flow lines in the log (off inside studies)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

struct CaseRunResult {
  RunSummary summary;
  std::string output_path;   // where the history went ("" when Plot solution = .false.)
  std::string surface_path;  // surface grid file (Plot surface solution)
  std::uint64_t rows = 0;    // time samples written
  double wall_seconds = 0;
  std::vector<std::string> warnings;  // the physics warnings of the run (also in the log)
  double lowest_period = 0;   // 2 pi / the lowest natural frequency of the panel (0: none > 0)
  double linear_growth = 0;   // Simulation::linear_growth (max Re s, linearized)
  bool analysed = false;      // Analyse solution was on
  analysis::Result analysis;  // its result (the run stops once the motion is identified)
};

// One sentence on when a run of the case ends (Max tau, or the analysed run's rule and cap).
std::string analysed_end_rule(const input::Configuration& c);

// The admittance table of a potential-flow case: `given` when it matches the case (else
// Error(Input) naming the difference), otherwise from the cache or computed.
std::shared_ptr<const aero::AdmittanceTable> admittance_for(
    const input::Configuration& c, const std::shared_ptr<const aero::AdmittanceTable>& given,
    const io::CacheOptions& cache, Log& log, bool verbose);

// The admittance tables at the Mach nodes of a potential-flow trajectory run, from the cache
// (or computed), integrate::trajectory_admittance_specs.
aero::MachNodeTables trajectory_tables(const input::Configuration& c, const trajectory::Trajectory& t,
                                       const CaseRunOptions& options, Log& log);

// The output path a case writes to when no -o is given.
std::string default_output_path(const input::Configuration& c);

// `provenance`: what the files record of the input (input/config.hpp); `c` is what runs.
CaseRunResult run_case(const input::Configuration& c, const input::Provenance& provenance, Log& log,
                       const CaseRunOptions& options);

}  // namespace taifun::integrate
