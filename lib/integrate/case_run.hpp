#pragma once
// One run of a case from start to output file: assemble the models, march, write the time
// history atomically (schemas/history.json). Used by taifun-run and by the studies.
#include <cstdint>
#include <string>

#include "core/log.hpp"
#include "input/case.hpp"
#include "input/parameters.hpp"
#include "integrate/adams_bashforth.hpp"

namespace taifun::integrate {

struct CaseRunOptions {
  std::string output;              // file path, "-" for stdout, "" for <Output folder>/history.h5
  int output_every = 1;            // write every n-th step (and always the last state)
  double divergence_bound = 100.;  // |w/h| bound that declares divergence
  bool progress = true;            // progress bar on a terminal
  std::string tool = "taifun-run";
  int argc = 0;                    // command line, for the provenance attributes
  const char* const* argv = nullptr;
};

struct CaseRunResult {
  RunSummary summary;
  std::string output_path;   // where the history went ("" when Plot solution = .false.)
  std::uint64_t rows = 0;    // time samples written
  double wall_seconds = 0;
};

// The output path a case writes to when no -o is given.
std::string default_output_path(const input::Case& c);

CaseRunResult run_case(const input::ParameterSet& parameters, const input::Case& c,
                       const std::string& raw_input, Log& log, const CaseRunOptions& options);

}  // namespace taifun::integrate
