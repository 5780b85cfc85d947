#pragma once
// Reading a history file back (taifun-analyze, taifun-surface, studies).
#include <string>
#include <vector>

#include "input/parameters.hpp"
#include "io/hdf5.hpp"

namespace taifun::io {

struct HistoryData {
  std::vector<double> time;        // tau
  std::vector<double> x;           // xi of the plot points
  RowMatrix w;                     // [time, x]
  input::ParameterSet parameters;  // the run's parameters (from /input), defaults if absent
  bool has_parameters = false;
  std::string status;  // the run's final status ("completed", "diverged", ...; "" if absent)
};

// Reads time, x and w (and the parameters and status). Throws Error(Io) naming the file and
// the missing object when the file is not a TAIFUN history, and naming the dataset when a
// dataset does not match its dimensions (io/layout_check.hpp: w of [time, x], ...).
HistoryData read_history(const File& f);

// Rebuilds the parameter set from the typed attributes of an /input group.
input::ParameterSet read_parameters(const Group& input_group);

}  // namespace taifun::io
