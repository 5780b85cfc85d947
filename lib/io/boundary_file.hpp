#pragma once
// The boundary file of taifun-boundary -o FILE.h5 (layout: schemas/boundary.json,
// docs/boundary.md): the flutter point of every point of a boundary map, CF/netCDF-4 compatible
// (xarray, h5netcdf, netCDF4, ncdump). The map dimensions `...` are the grid axes in the given
// order (a plain Mach list: mach_number), each a coordinate variable; then
//   lambda_crit[...], frequency[...], root_real/root_imag[...]   NaN where not found
//   found[...], branch[...] (1-based, 0 where not found), root_failures[...], steps[...]
//   mode_real/mode_imag[..., mode]                                NaN where not found
//   growth/branch_frequency[..., lambda, locus_branch]            with a root locus (NaN where a
//                                                                 point has fewer branches)
//   mode_shape_abs/mode_shape_phase[..., y, x] ([..., x] when every point is a 2-D panel)
// The locus's branch dimension is `locus_branch`, not `branch`: `branch` is the critical branch
// variable, and a netCDF variable named like a dimension must be its 1-D coordinate.
#include <cstdint>
#include <string>
#include <vector>

#include "h5/hdf5.hpp"
#include "stability/boundary.hpp"

namespace taifun::io {

inline constexpr int kBoundarySchemaVersion = 1;

struct BoundaryAxis {
  std::string name;        // dimension name, e.g. "mach_number" (study::dimension_name)
  std::string identifier;  // input identifier, e.g. "Mach number"
  std::vector<double> values;
};

struct BoundaryMapData {
  std::vector<BoundaryAxis> axes;                // map dimensions, row-major (last fastest)
  std::vector<stability::BoundaryPoint> points;  // prod(axes sizes), row-major
  std::vector<int> mode_m, mode_n;               // the modal index: mode dimension
  std::vector<double> locus_lambda;              // empty: no root locus stored
  // Mode shape (empty x: none): grid and |W|, arg W (radians) per point, [point][y * nx + x].
  std::vector<double> x, y;
  bool two_d = false;  // every point a 2-D panel: [..., x] (y holds the one eta = 1/2)
  std::vector<std::vector<double>> shape_abs, shape_phase;
  // Root attributes describing the case.
  std::string aerodynamics, edges;
};

// Writes the variables and the root attributes taifun_file_kind = "boundary",
// taifun_schema_version, map_dimensions (the axes' names, space separated), aerodynamics,
// edges. Error(Internal) when the sizes do not fit together.
void write_boundary_map(const Group& root, const BoundaryMapData& data);

// Reads a boundary file back (taifun_file_kind "boundary"; every shape checked against its
// dimensions first). The points carry mach (from the mach_number axis, else NaN), lambda_crit,
// frequency, found, branch (0-based, -1 where not found), root, mode (empty where not found),
// root_failures, steps and the locus (when stored). Error(Io) naming the variable on a file of
// another kind or a wrong shape.
BoundaryMapData read_boundary_map(const File& f);

}  // namespace taifun::io
