#pragma once
// Shape checks of the HDF5 readers: every dimension of every dataset of a TAIFUN file against
// its dimension (the coordinate variable of that name, schemas/*.json), so that a reader never
// indexes past the data of a file of the wrong shape (a hand-made or damaged file).
#include <span>
#include <string>
#include <vector>

#include "h5/hdf5.hpp"

namespace taifun::io {

// A variable of a file kind and the names of its dimensions (as in schemas/<kind>.json).
struct VariableDims {
  const char* name;
  std::vector<const char*> dims;
};

// The variables of each file kind (schemas/history.json, surface.json, analysis.json,
// study.json, admittance.json).
std::span<const VariableDims> history_layout();
std::span<const VariableDims> surface_layout();
std::span<const VariableDims> analysis_layout();
std::span<const VariableDims> study_layout();
std::span<const VariableDims> admittance_layout();

// "[101, 1]"
std::string dims_text(const Dims& d);

// For every variable of `layout` present in `g`: a dataset of rank dims.size() whose extents
// equal the sizes of its dimensions. The size of a dimension is the length of its coordinate
// variable (the 1-D variable of the same name) when present, else the extent of the first
// variable present that uses it. Throws Error(Io, "<file>:/<path>", "shape [101, 1] does not
// match x [3]") naming the dataset, its shape and the dimensions it contradicts.
void check_dimensions(const Group& g, std::span<const VariableDims> layout);

// check_dimensions with the layout of the file's kind (root attribute taifun_file_kind), and for
// a history also its /analysis and /admittance groups. Unknown kinds: Error(Io).
void check_file_dimensions(const File& f);

}  // namespace taifun::io
