#pragma once
// Parameter grids of maps (taifun-map) and boundary maps (taifun-boundary --grid): one axis per input identifier, the points their Cartesian product. The axis
// syntax is stated here once, for every tool and the Snakemake workflow:
//   "Identifier=a:b:step"   a, a + step, ... up to b inclusive (b is hit when (b - a)/step is
//                           an integer to 1e-9; a range that does not reach b ends before it)
//   "Identifier=v1,v2,..."  the listed values, in the given order (no repeats)
//   "Identifier=v"          one value
// The identifier is any numeric (real or integer), non-indexed identifier of the input registry
// (docs/input.md), matched as the input file matches it (case and blanks do not matter). Every
// value is checked by the registry's parser (an integer identifier takes integers only).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "input/load_case.hpp"
#include "input/registry.hpp"

namespace taifun::study {

// Most values on one axis, and most points in a grid: a typo such as a step of 1e-9 is refused
// before any work instead of allocating a grid of billions.
inline constexpr std::size_t kMaxAxisValues = 100000;
inline constexpr std::size_t kMaxGridPoints = 1000000;

struct Axis {
  const input::ParameterSpec* spec = nullptr;  // the identifier's registry entry
  std::string identifier;                      // canonical spelling, e.g. "Pre-stress Rx"
  std::string name;                            // file-safe dimension name, e.g. "pre_stress_rx"
  std::string given;                           // the specification as given (for messages)
  std::vector<double> values;                  // in axis order
  std::vector<std::string> texts;              // each value in input syntax (for --set)

  std::size_t size() const { return values.size(); }
  // "Identifier = text" of value i: a --set line (input::ParameterSet::set syntax).
  std::string set_line(std::size_t i) const;
};

// Parses one axis. Throws Error(Usage, "--axis 'given'", rule) naming the rule broken: no '=',
// unknown identifier (with the nearest known one), not numeric or indexed, a value that does
// not parse, step 0 or of the wrong sign, too many values, repeated values.
Axis parse_axis(std::string_view given);

// Parses several axes; also refuses the same identifier on two axes and grids above
// kMaxGridPoints. `option` names the command-line option in messages ("--axis", "--grid").
std::vector<Axis> parse_axes(const std::vector<std::string>& given,
                             std::string_view option = "--axis");

// Refuses a --set line of an identifier that is also an axis: the axis value would override it
// at every point, silently (Error(Usage, "--set 'line'", ...)). A line that is no assignment is
// left to the input parser.
void refuse_sets_on_axes(const std::vector<std::string>& sets, const std::vector<Axis>& axes,
                         std::string_view option = "--axis");
// Splits the workflow's one-string form "ID=a:b:step;ID=v1,v2" at ';' (blank parts dropped).
std::vector<std::string> split_axes(std::string_view list);

// The points: row-major over the axes (the last axis varies fastest), as the arrays of a map
// file are stored. point_count is the product of the axis sizes (1 for no axes).
std::size_t point_count(const std::vector<Axis>& axes);
// The index on every axis of point `flat` (0 <= flat < point_count).
std::vector<std::size_t> point_index(const std::vector<Axis>& axes, std::size_t flat);
// The --set lines of point `flat`, one per axis, in axis order.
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
