#pragma once
// Parameter grids of maps (taifun-map) and boundary maps (taifun-boundary --grid): one axis per input identifier, the points their Cartesian product. The axis
// syntax is stated here once, for every tool and the Snakemake workflow:
//   "Identifier=a:b:step"   a, a + step, ... up to b inclusive (b is hit when (b - a)/step is
//                           an integer to 1e-9; a range that does not reach b ends before it)
//   "Identifier=v1,v2,..."  the listed values, in the given order (no repeats)
//   "Identifier=v"          one value
// The identifier is any numeric (real or integer) identifier of the input registry
// (docs/input.md), matched as the input file matches it (case and blanks do not matter). Every
// value is checked by the registry's parser (an integer identifier takes integers only).
// An indexed identifier takes its index, or several that move together:
//   "Ply angle (2)=0:90:15"          ply 2 only
//   "Ply angle (2,15)=0:90:15"       plies 2 and 15 at the same angle (a symmetric stack stays
//                                    symmetric)
//   "Ply angle (1,-2,-15,16)=0:90:5" a minus sign gives that index the negated value: plies 1
//                                    and 16 at +theta, 2 and 15 at -theta (a balanced, symmetric
//                                    [+theta/-theta/.../-theta/+theta] stack)
// Each index is one "Identifier (k) = value" line of the point, loaded as --set loads it; an
// index the case does not have is refused (refuse_missing_indices).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "input/load_case.hpp"
#include "input/parameters.hpp"
#include "input/registry.hpp"

namespace taifun::study {

// Most values on one axis, and most points in a grid: a typo such as a step of 1e-9 is refused
// before any work instead of allocating a grid of billions.
inline constexpr std::size_t kMaxAxisValues = 100000;
inline constexpr std::size_t kMaxGridPoints = 1000000;

struct Axis {
  const input::ParameterSpec* spec = nullptr;  // the identifier's registry entry
  std::string identifier;                      // canonical spelling, e.g. "Pre-stress Rx",
                                               // "Ply angle (2,15)"
  std::string name;                            // file-safe dimension name, e.g. "pre_stress_rx",
                                               // "ply_angle_2_15" ("_m2" for an index -2)
  std::vector<int> indices;                    // indexed identifier: its indices (a negative
                                               // one takes the negated value); empty otherwise
  std::string given;                           // the specification as given (for messages)
  std::vector<double> values;                  // in axis order
  std::vector<std::string> texts;              // each value in input syntax (for --set)

  std::size_t size() const { return values.size(); }
  // The identifiers the axis sets: itself, or one "Identifier (k)" per index.
  std::vector<std::string> identifiers() const;
  // "Identifier = text" of value i, one per identifier (input::ParameterSet::set syntax): --set
  // lines.
  std::vector<std::string> set_lines(std::size_t i) const;
  // True when the axis sets the (indexed) identifier's index k (k = 0: a non-indexed one).
  bool sets(const input::ParameterSpec& s, int k) const;
};

// Parses one axis. Throws Error(Usage, "--axis 'given'", rule) naming the rule broken: no '=',
// unknown identifier (with the nearest known one), not numeric, an indexed identifier without
// its index or with an index that is not an integer >= 1 (or given twice), an index on a
// non-indexed identifier, a value that does not parse, step 0 or of the wrong sign, too many
// values, repeated values.
Axis parse_axis(std::string_view given);

// Parses several axes; also refuses the same identifier (or the same index of an indexed one)
// on two axes and grids above kMaxGridPoints. `option` names the command-line option in messages ("--axis", "--grid").
std::vector<Axis> parse_axes(const std::vector<std::string>& given,
                             std::string_view option = "--axis");

// Refuses a --set line of an identifier that is also an axis: the axis value would override it
// at every point, silently (Error(Usage, "--set 'line'", ...)). A line that is no assignment is
// left to the input parser.
void refuse_sets_on_axes(const std::vector<std::string>& sets, const std::vector<Axis>& axes,
                         std::string_view option = "--axis");
// Refuses an axis index the case does not have, before any work: a ply (Ply ... (k)) or a
// material (Material ... (k)) that `base` (the case's parameters, its file and --set lines)
// does not define, a mode (Initial displ., Initial velocity, Damping ratio of mode (k)) above
// Number of modes x Spanwise modes of `base`, any other indexed identifier `base` does not set.
// The message names the axis, the index and what the case has (Error(Usage)).
void refuse_missing_indices(const std::vector<Axis>& axes, const input::ParameterSet& base,
                            std::string_view option = "--axis");
// The parameters of a case before its points: the file's text parsed and the --set lines of
// `options` applied (no case built: a base case may be valid only with the axes' values).
input::ParameterSet base_parameters(const std::string& raw, const std::string& file,
                                    const input::LoadOptions& options);
// Splits the workflow's one-string form "ID=a:b:step;ID=v1,v2" at ';' (blank parts dropped).
std::vector<std::string> split_axes(std::string_view list);

// The points: row-major over the axes (the last axis varies fastest), as the arrays of a map
// file are stored. point_count is the product of the axis sizes (1 for no axes).
std::size_t point_count(const std::vector<Axis>& axes);
// The index on every axis of point `flat` (0 <= flat < point_count).
std::vector<std::size_t> point_index(const std::vector<Axis>& axes, std::size_t flat);
// The --set lines of point `flat`, in axis order (one per axis, one per index of an indexed
// axis with several).
std::vector<std::string> point_set_lines(const std::vector<Axis>& axes, std::size_t flat);

// The load options of a grid point: `base` (the tool's input policy and --set lines) with the
// point's set lines after the --set lines, so that a point is loaded exactly as --set loads a
// value (every input rule applies) and its axis value wins over a --set of the same identifier.
input::LoadOptions with_point_lines(input::LoadOptions base,
                                    const std::vector<std::string>& point_lines);

// An error of loading the grid point named `where` ("--grid point 'Mach number = 0.5'",
// "point 0 (Mach number=0.5)") as the same error about that point. A rule broken by the value
// of one of the point's axes names the point as its location: the "--set" location its line
// was loaded under (with_point_lines) is dropped, so that the message reads
// "--grid point 'Mach number = 0.5': Mach number: must be >= 1 (got 0.5)". Any other location
// (a line of the input file, a --set of the user) is kept.
Error point_error(const Error& e, const std::vector<Axis>& axes, const std::string& where);

// "Pre-stress Rx" -> "pre_stress_rx": lower case, every run of other characters than [a-z0-9]
// one '_', none at the ends (a netCDF/xarray dimension name).
std::string dimension_name(std::string_view identifier);

}  // namespace taifun::study
