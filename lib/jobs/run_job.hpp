#pragma once
// The work of taifun-run (the tool's main only declares options): one case
// file loaded (input::load_case, with the resource checks), its outputs checked against its
// inputs, the log file opened beside the output, the input reported, an admittance table read
// when given, and the case driven (a single run or a study, study::drive).
#include <string>

#include "core/log.hpp"
#include "input/load_case.hpp"
#include "jobs/driver.hpp"

namespace taifun::study {

struct RunRequest {
  std::string case_file;    // required
  std::string output;       // -o: empty = <Output folder>/history.h5, "-" = stdout
  input::LoadOptions load;  // --set, --lenient, --strict, the resource limits
  DriverOptions driver;     // --output-every, --divergence-bound, --cache-dir, --threads
  std::string admittance;   // --admittance FILE|- (empty: the cache or computed)
  bool use_cache = true;    // !--no-cache
  bool json = false;        // --json: the summary object on stdout
  bool quiet = false;       // -q (overrides Output to shell)
  int argc = 0;             // the command line, for the provenance
  const char* const* argv = nullptr;
};

// Returns the run's exit code (kExitOk, kExitDiverged, kExitNotConverged, ...); errors are
// thrown.
int run_from_file(const RunRequest& request, Log& log);

}  // namespace taifun::study
