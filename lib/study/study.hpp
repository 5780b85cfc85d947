#pragma once
// Parameter studies of thesis 4.4 built on single runs: the parameter iteration (sweep) and
// the automatic identification of the critical value (bracket, expand, bisect). Runs are
// independent and use every core; each run is classified by the oscillation analysis.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "run/case_run.hpp"

namespace taifun::study {

// Outcome of one run inside a study.
struct Evaluation {
  double value = 0;  // parameter value
  analysis::Classification classification = analysis::Classification::Undetermined;
  int attempt = 0;
  double log_decrement = 0, amplitude = 0, frequency = 0;
  integrate::Status status = integrate::Status::Completed;
  double tau_end = 0;
  std::uint64_t steps = 0;
  double wall_seconds = 0;
  std::string history;  // interim history file ("" when not kept)
  std::string reason;
  double lowest_period = 0;  // 2 pi / lowest natural frequency of the panel (0: unknown)
  double linear_growth = 0;  // max Re s of the linearized system (structure + instantaneous aero)
  // Diverged before one period of the lowest natural mode, and faster than the linearized
  // physics allows (max Re s * tau_end < 1: the physics grew by less than a factor e where the
  // run grew from its excitation to the divergence bound): the time integration's instability,
  // not flutter. Far above the boundary a physical flutter can diverge within one period; the
  // second condition keeps that from counting as early.
  bool diverged_early() const;
  // Damped: below the boundary. Excited, sustained and diverged: at or above it. An
  // undetermined run with a measured global decrement counts by the sign of the decrement.
  bool stable() const;
};

struct StudyOptions {
  // The options of the single run (taifun-run's command line: divergence bound, output-every,
  // cache, admittance table, provenance, ...). Every run of the study gets a COPY of the whole
  // struct with only its output path, verbosity, progress bar and HDF5 lock changed, so that a
  // study run behaves exactly as the single run with the same options; a new field of
  // CaseRunOptions reaches the studies without any change here.
  integrate::CaseRunOptions run;
  int threads = 0;             // 0 = hardware concurrency
  std::string interim_folder;  // where interim histories go ("" = not kept)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// The options of run `index` of a study: a copy of o.run with the output path (an interim
// history in o.interim_folder, or none), verbosity and progress changed for a study run.
integrate::CaseRunOptions study_run_options(const StudyOptions& o, std::size_t index, double value);

// The physics warnings of a study's runs (the step-size bound of Adams-Bashforth, a panel at
// rest, ...): each kind (the identifier it names) is logged once per study, with the value of
// the first run that raised it, not once per run.
struct StudyWarnings {
  std::vector<std::string> kinds;  // identifiers already warned about
  std::vector<std::string> texts;  // the warnings logged, in order
};

// Runs the case with `identifier` set to each value (in parallel), analysis forced on (runs
// the user did not ask to analyse still end at Max tau). Results come back in the order of
// `values`. `warnings`: the study's record of warnings given (nullptr: this call's own).
std::vector<Evaluation> evaluate(const input::ParameterSet& base, const std::string& raw_input,
                                 const std::string& identifier, const std::vector<double>& values,
                                 Log& log, const StudyOptions& options,
                                 StudyWarnings* warnings = nullptr);

// Values of the parameter iteration: from the input value to `Iteration limit` by adding or
// multiplying `Iteration increment` (the limit included when hit to round-off).
std::vector<double> iteration_values(double start, const input::IterationOptions& it);

struct IterationResult {
  std::string parameter;
  std::vector<Evaluation> runs;
};
IterationResult run_iteration(const input::ParameterSet& base, const input::Configuration& c,
                              const std::string& raw_input, Log& log, const StudyOptions& o);

// LowerLimit: the range reached 0 of a parameter that cannot be negative (Lambda, Density
// ratio, Aspect ratio) with the lower end still not damped. Unstable: every run so far
// diverged before one period of the lowest mode (numerical instability; taifun-run exit 1).
enum class SearchStatus { Converged, MaxSteps, NoChange, Undetermined, LowerLimit, Unstable };
std::string to_string(SearchStatus s);

struct AdjustmentResult {
  std::string parameter;
  SearchStatus status = SearchStatus::NoChange;
  double lower = 0, upper = 0;   // final bracket: lower damped, upper not damped
  double critical = 0;           // midpoint of the final bracket
  std::vector<Evaluation> runs;  // every evaluation, in the order made
  std::string message;
};
// Searches the value of `Adjustment parameter` where the motion turns from damped to
// excited: evaluates both ends, expands the range while it does not contain the change
// (`Expand upper range by`; the lower end moves down by the same step when it is not
// damped), then bisects (with two or more threads: splits into threads+1 parts per round)
// until upper - lower <= `Range precision` or `Max. adjustment steps` runs were made.
// Never below 0 for Lambda, Density ratio and Aspect ratio (clipped to 0, then LowerLimit);
// stops (Unstable) when every run so far diverged early (Evaluation::diverged_early).
AdjustmentResult run_adjustment(const input::ParameterSet& base, const input::Configuration& c,
                                const std::string& raw_input, Log& log, const StudyOptions& o);

// Time resolution index of thesis eq. (5.1): TRI = Fs |eps| r^p / (r^p - 1), with
// eps = (f_coarse - f_fine) / f_fine, r = 2, p = 1.75, in percent.
double time_resolution_index(double coarse, double fine, double fs, double r = 2.0,
                             double p = 1.75);

}  // namespace taifun::study
