#pragma once
// The work of taifun-analyze (the tool's main only declares options): the
// oscillation analysis of one plot point of a history (thesis 4.4: extrema, amplitudes,
// logarithmic decrements, damped | sustained | excited | undetermined) and the motion after the
// transient (analysis/motion.hpp), written as an analysis file (schemas/analysis.json) and/or a
// JSON object. The analysis options default to the run's own "Solution analysis" parameters
// (the case rebuilt from the history's /input); the request's values override them.
#include <optional>
#include <string>

#include "analysis/analysis.hpp"
#include "core/log.hpp"
#include "io/history_reader.hpp"

namespace taifun::study {

struct AnalyzeRequest {
  std::string input = "-";   // the history file (named in messages and attributes)
  std::string output;        // -o: analysis file (HDF5), '-' = stdout; empty: none
  bool json = false;         // --json: one object on stdout
  std::optional<int> point;  // --point (1-based); unset: the run's Analyse sol. at point
  std::optional<bool> compare_slopes;
  std::optional<int> slopes, min_stable;
  std::optional<double> max_deviation, max_fluctuation, start_at, skip_until;
  double outlier_fraction = analysis::Options{}.outlier_fraction;
  int argc = 0;  // the command line, for the provenance
  const char* const* argv = nullptr;
};

// The options' own rules, before the history is read.
void check_analyze_request(const AnalyzeRequest& request);

// Analyses the history `h` read from request.input; returns kExitOk, errors are thrown.
int run_analyze(const AnalyzeRequest& request, const io::HistoryData& h, Log& log);

}  // namespace taifun::study
