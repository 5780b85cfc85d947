#pragma once
// Reading a history file back (taifun-analyze, taifun-surface, studies).
#include <cstdint>
#include <string>
#include <vector>

#include "input/parameters.hpp"
#include "modes/basis.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

struct HistoryData {
  std::vector<double> time;        // tau
  std::vector<double> x;           // xi of the plot points
  RowMatrix w;                     // [time, x]
  input::ParameterSet parameters;  // the run's parameters (/input)
  std::string input_where;         // "<file>:/input", to name the parameters in messages
  std::string status;  // the run's final status ("completed", "diverged", ...; "" if absent)
};

// Reads time, x and w (and the parameters and status). Throws Error(Io) naming the file and
// the missing object when the file is not a TAIFUN history, and naming the dataset when a
// dataset does not match its dimensions (io/detail/layout_check.hpp: w of [time, x], ...). /input is
// required (schemas/history.json): a history without it is refused, never read with defaults.
HistoryData read_history(const File& f);
// The same from a path ("-": stdin, named <stdin>), the file closed before returning.
HistoryData read_history(const std::string& path);

// What a history says about the model of its run (taifun-surface: surface::spec_from_history).
struct HistoryModel {
  // The modes of the run: /model edges, /derived aspect_ratio, and modes_x, modes_y from the
  // modal index (datasets mode_m, mode_n, which must follow k = (n-1) modes_x + m).
  modes::Basis basis;
  input::ParameterSet parameters;  // every parameter of the run (/input)
  std::string input_where;         // "<file>:/input"
};

// Reads it. Error(Input) naming the file when it is no TAIFUN history (taifun_file_kind), or
// naming the object that is missing (/model, /derived, /input, mode_m, mode_n, q, time: every
// one is required by schemas/history.json, so none is replaced by a default), naming
// <file>:/model for an edge word it does not know and <file>:/mode_m for a modal index out of
// that order, and Error(Io) when a dataset does not match its dimensions.
HistoryModel read_history_model(const File& f);

// The modal states q[time, mode] of a history, read a block of rows at a time.
class HistoryStates {
 public:
  // Error(Input) naming <file>:/q unless q is [time, modes] (at least as many rows as time).
  HistoryStates(const File& f, int modes);
  std::uint64_t rows() const { return rows_; }
  // Rows [first, first + n): the times, and the states (n x modes, row-major).
  std::vector<double> times(std::uint64_t first, std::uint64_t n) const;
  std::vector<double> states(std::uint64_t first, std::uint64_t n) const;

 private:
  Dataset time_, q_;
  std::uint64_t rows_ = 0;
};

// Rebuilds the parameter set from the typed attributes of an /input group.
input::ParameterSet read_parameters(const Group& input_group);

}  // namespace taifun::io
