#pragma once
// The study file of taifun-run (parameter iteration, critical-value search): one row per run
// along the dimension `run` (layout: schemas/study.json).
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

inline constexpr int kStudySchemaVersion = 1;

// Classification codes of the `classification` variable (CF flag_values / flag_meanings).
inline constexpr const char* kClassificationMeanings = "damped sustained excited undetermined";

// One run of a study as the study file stores it (study::Evaluation, made into this by the
// study driver).
struct StudyRun {
  double value = 0;  // parameter value
  analysis::Classification classification = analysis::Classification::Undetermined;
  bool diverged = false;
  int attempt = 0;
  double log_decrement = 0, amplitude = 0, frequency = 0, tau_end = 0;
  std::uint64_t steps = 0;
  double wall_seconds = 0;
  std::string history;  // interim history file ("" when not kept)
  std::string reason;
};

// The result of a critical-value search (study::AdjustmentResult) as the study file stores it.
struct StudySearch {
  std::string parameter;
  std::string status;  // study::to_string(SearchStatus)
  double lower = 0, upper = 0, critical = 0;
  std::string message;
  std::vector<StudyRun> runs;
};

void write_study_runs(const Group& root, const std::string& study_kind,
                      const std::string& parameter, const std::vector<StudyRun>& runs);
void write_adjustment(const Group& root, const StudySearch& r);

// JSON summaries printed by taifun-run --json.
std::string runs_json(const std::vector<StudyRun>& runs);
std::string adjustment_json(const StudySearch& r);

}  // namespace taifun::io
