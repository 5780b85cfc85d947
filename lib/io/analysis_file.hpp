#pragma once
// The oscillation-analysis result in HDF5: a group /analysis inside a history file (in-run
// analysis) and the analysis file of taifun-analyze (layout: schemas/analysis.json).
#include <string>

#include "analysis/analysis.hpp"
#include "io/hdf5.hpp"

namespace taifun::io {

inline constexpr int kAnalysisSchemaVersion = 1;

// Writes the summary as attributes of `g` (classification, attempt, final, log_decrement,
// log_decrement_se, growth_decrement, amplitude, frequency, frequency_crossings, n_stable,
// n_rejected, reason, point, xi) and, with `tables`, the extrema and amplitude tables with
// their own index dimensions `extremum` and `amplitude`.
void write_analysis(const Group& g, const analysis::Result& r, int point, double xi, bool tables);

// One-object JSON summary: classification, attempt, log_decrement, amplitude, frequency, ...
std::string analysis_json(const analysis::Result& r, int point, double xi);

}  // namespace taifun::io
