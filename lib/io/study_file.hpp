#pragma once
// The study file of taifun-run (parameter iteration, critical-value search): one row per run
// along the dimension `run` (layout: schemas/study.json).
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "study/study.hpp"

namespace taifun::io {

inline constexpr int kStudySchemaVersion = 1;

// Classification codes of the `classification` variable (CF flag_values / flag_meanings).
inline constexpr const char* kClassificationMeanings = "damped sustained excited undetermined";

void write_study_runs(const Group& root, const std::string& study_kind,
                      const std::string& parameter, const std::vector<study::Evaluation>& runs);
void write_adjustment(const Group& root, const study::AdjustmentResult& r);

// JSON summaries printed by taifun-run --json.
std::string runs_json(const std::vector<study::Evaluation>& runs);
std::string adjustment_json(const study::AdjustmentResult& r);

}  // namespace taifun::io
