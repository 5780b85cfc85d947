#pragma once
// The oscillation-analysis result in HDF5: a group /analysis inside a history file (in-run
// analysis) and the analysis file of taifun-analyze (layout: schemas/analysis.json).
#include <string>

#include "analysis/analysis.hpp"
#include "analysis/motion.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

inline constexpr int kAnalysisSchemaVersion = 1;

// Writes the summary as attributes of `g` (classification, attempt, final, log_decrement,
// log_decrement_se, growth_decrement, amplitude, frequency, frequency_crossings, n_stable,
// n_rejected, reason, point, xi) and, with `tables`, the extrema and amplitude tables with
// their own index dimensions `extremum` and `amplitude`.
void write_analysis(const Group& g, const analysis::Result& r, int point, double xi, bool tables);

// When an analysed run ended (integrate::analysed_end_rule): Max tau, the limit the run had
// and the rule applied ("Max tau" when the analysis did not extend the run).
struct AnalysisEnd {
  double max_tau = 0;
  double tau_limit = 0;
  std::string end_rule;
};

// The in-run analysis of a history: the group /analysis (write_analysis) with the end rule
// as its attributes max_tau, tau_limit, end_rule.
void write_history_analysis(const Group& root, const analysis::Result& r, int point, double xi,
                            bool tables, const AnalysisEnd& end);

// The analysis file of taifun-analyze (schemas/analysis.json): at the root the file kind and
// schema version, analysed_history (the history analysed, as given), the summary and tables
// of write_analysis and the motion after the skip time (motion, motion_reason and, where they
// apply, motion_from_tau, static_deflection, lco_amplitude, lco_max_deflection, lco_frequency,
// peaks_per_period, chaos_k). The provenance attributes are the caller's (write_provenance).
void write_analysis_file(const Group& root, const std::string& analysed_history,
                         const analysis::Result& r, int point, double xi,
                         const analysis::MotionResult& m);

// One-object JSON summary: classification, attempt, log_decrement, amplitude, frequency, ...
std::string analysis_json(const analysis::Result& r, int point, double xi);
// The same with the motion fields of write_analysis_file (null where they do not apply).
std::string analysis_json(const analysis::Result& r, int point, double xi,
                          const analysis::MotionResult& m);

}  // namespace taifun::io
