#pragma once
// The one way a tool loads a case (taifun-run, taifun-boundary, taifun-admittance with an input
// file): read the file, parse it, apply the --set lines, enforce the diagnostics policy, build
// and validate the case (errors located "case.inp:12: Mach number: ...") into the components'
// configurations (input/config.hpp), check the resources it will need; then report_input writes
// the parameter report and the warnings to the log.
//
// Policy (docs/input.md "Diagnostics"):
//   - a rejected value (a known identifier whose value does not parse) is an error: every such
//     line is listed as "FILE:LINE: Identifier: rule (got 'text')" and nothing is run;
//     with `lenient` (--lenient, the legacy rule "reported and ignored") each becomes a warning
//     and the identifier keeps its default;
//   - an assignment to an unknown identifier close to a known one (a typo) and a known
//     identifier followed by a value without '=' or ':' are warnings, errors with `strict`;
//   - warnings about ignored values are Log alerts: -q and Output to shell = .false. do not
//     hide them;
//   - a file without a single assignment of a known identifier (empty, binary, UTF-16) and a
//     file whose lines end in CR only are errors; a directory is an I/O error.
#include <string>
#include <vector>

#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "input/resources.hpp"

namespace taifun::input {

struct LoadOptions {
  std::vector<std::string> sets;  // --set lines, applied in order after the file
  bool lenient = false;           // --lenient: rejected values warned about and ignored
  bool strict = false;            // --strict: typos and lines without '=' are errors
  bool check_resources = false;   // estimate the run's cost and refuse it above `limits`
  ResourceLimits limits;
  int output_every = 1;  // taifun-run --output-every, for the output estimate
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

struct LoadedCase {
  std::string file;         // as given
  Provenance provenance;    // the parameters as used and the file's text (for the outputs)
  Configuration config;     // the validated configurations of the components
  std::vector<Diagnostic> warnings;  // the case's own (ignored initial conditions, ...)
};

// Reads the input file. Error(Io) when it does not exist, cannot be read or is a directory.
std::string read_input_file(const std::string& path);

// Loads a case (see the policy above). Errors other than the last are written to `log` (always
// shown); the last is thrown as Error(Input), so every rejected line appears once.
LoadedCase load_case(const std::string& path, const LoadOptions& options, Log& log);
// As load_case, from text already read.
LoadedCase load_case_text(std::string raw, const std::string& file, const LoadOptions& options,
                          Log& log);

// The parameter report (Log::block, when `with_report`: taifun-run's log; the other tools keep
// stderr short) and every diagnostic: ignored values and typos as alerts (never muted),
// duplicates as notes, the case's own warnings as warnings.
void report_input(const LoadedCase& loaded, const LoadOptions& options, Log& log,
                  bool with_report = true);

// The configuration of parameters stored in a file written by taifun-run (the /input group of
// a history): the same build and validation, errors located at `where` (the file and group).
Configuration configure_stored(const ParameterSet& parameters, const std::string& where);

}  // namespace taifun::input
