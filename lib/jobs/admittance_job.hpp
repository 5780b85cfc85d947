#pragma once
// The work of taifun-admittance (the tool's main only declares options): the
// table's parameters resolved from an input file and the options (an option overrides the
// file), every rule checked before any work (errors name the option, or the file, line and
// identifier the value came from), then the table served from the cache or computed (thesis
// eq. 3.36-3.41) and written.
#include <optional>
#include <string>

#include "aero/potential/admittance.hpp"
#include "core/log.hpp"
#include "input/load_case.hpp"

namespace taifun::study {

// What was asked: std::nullopt / empty = not given (the input file's value, else the default).
struct AdmittanceRequest {
  std::string case_file;  // optional input file (thesis appendix D format)
  input::LoadOptions load;
  std::optional<double> mach, aspect_ratio, ds;
  std::string modes;  // --modes "NX" or "NXxNY"
  std::string edges;  // --bc word
  std::string stiffness;  // --stiffness "KX" or "KX,KY" (elastic edges)
  std::optional<int> steps;
  std::optional<int> min_points, max_points, threads;
  std::optional<double> points_per_radian;
  std::string output;  // -o: HDF5 file, "-" = stdout; empty: none
  bool use_cache = false;
  std::string cache_dir;  // implies use_cache
  bool print_key = false;
  bool ticker = true;  // an elapsed-time line on a terminal while computing
  // The command line, for the provenance of the written file.
  int argc = 0;
  const char* const* argv = nullptr;
};

// The resolved and checked parameters.
struct AdmittanceJob {
  aero::AdmittanceSpec spec;
  aero::AccuracyOptions accuracy;
  double s_max = 0;  // M/(M-1)
  double rows = 0;   // step rows up to s_max
};

// "12x1", "12X1" or "12" -> (nx, ny); Error(Usage, "--modes") otherwise.
std::pair<int, int> parse_modes_option(const std::string& text);

// Resolves the request (loading and reporting its input file through input::load_case) and
// checks every rule; nothing is computed.
AdmittanceJob resolve_admittance(const AdmittanceRequest& request, Log& log);

// resolve_admittance, then --print-key, then the table from the cache or computed, then -o.
// Returns the exit code (kExitOk); errors are thrown.
int run_admittance(const AdmittanceRequest& request, Log& log);

}  // namespace taifun::study
