#pragma once
// What taifun-run does with a validated case: a single run, a parameter iteration or a
// critical-value search, each written to its file; the JSON summary for --json.
#include <string>

#include "core/log.hpp"
#include "input/config.hpp"
#include "run/case_run.hpp"

namespace taifun::study {

struct DriverOptions {
  integrate::CaseRunOptions run;  // output path, progress, provenance
  int threads = 0;                // study runs in parallel (0 = all cores)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

struct DriverOutcome {
  int exit_code = 0;
  std::string json;  // one-object summary
};

DriverOutcome drive(const input::Configuration& c, const input::Provenance& provenance, Log& log,
                    const DriverOptions& options);

}  // namespace taifun::study
