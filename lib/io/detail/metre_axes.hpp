#pragma once
// The metre coordinate beside a non-dimensional grid axis of a dimensioned case (x_m = xi a,
// y_m = eta b): written the same way in every file kind that has a plate grid (surface,
// boundary mode shape), attached to the axis it scales so that xarray and ParaView show it as
// a coordinate of that dimension. Internal to io.
#include <span>
#include <string_view>
#include <vector>

#include "h5/hdf5.hpp"

namespace taifun::io::detail {

// Writes `name` = `length` [m] times each of `unit_values` (the non-dimensional axis), with
// `long_name`, attached to `axis` (the dimension scale of those values).
inline void write_metre_axis(const Group& root, std::string_view name,
                             std::span<const double> unit_values, double length,
                             std::string_view long_name, const Dataset& axis) {
  std::vector<double> metres(unit_values.begin(), unit_values.end());
  for (double& v : metres) v *= length;
  root.write_vector(name, std::span<const double>(metres), "m", long_name).attach_scale(axis, 0);
}

}  // namespace taifun::io::detail
