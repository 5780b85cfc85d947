#pragma once
// The boundary file of taifun-boundary -o FILE.h5 (layout: schemas/boundary.json,
// docs/boundary.md): the flutter point of every point of a boundary map, CF/netCDF-4 compatible
// (xarray, h5netcdf, netCDF4, ncdump). The map dimensions `...` are the grid axes in the given
// order (a plain Mach list: mach_number), each a coordinate variable; then
//   lambda_crit[...], omega[...], root_real/root_imag[...]       NaN where not found
//   found[...], branch[...] (1-based, 0 where not found), root_failures[...], steps[...]
//   mode_real/mode_imag[..., mode]                                NaN where not found
//   growth/branch_omega[..., lambda, locus_branch]                with a root locus (NaN where a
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

// Version 2: the angular frequencies are `omega` and `branch_omega` (rad per unit tau; version 1
// called them `frequency` and `branch_frequency`), and files along a trajectory (map dimension `time`) carry the flight.
inline constexpr int kBoundarySchemaVersion = 2;

struct BoundaryAxis {
  std::string name;        // dimension name, e.g. "mach_number" (study::dimension_name)
  std::string identifier;  // input identifier, e.g. "Mach number"
  std::vector<double> values;
  std::string units = "1";  // "s" for the flight time of a dimensional trajectory
};

// taifun-boundary --along-trajectory: the flight at each point (map dimension `time`, one point
// per trajectory row; docs/boundary.md "Flutter margins along a trajectory"). Empty vectors:
// not written (altitude without altitude rows, q/velocity without the panel's SI data).
struct BoundaryFlight {
  std::string file;                 // the trajectory table
  double start = 0;                 // its first time as written
  std::string start_units = "1";    // "s" (dimensional) or "1" (tau)
  std::vector<std::int64_t> row, line;  // 1-based row of the table, its file line
  std::vector<double> tau, mach, mu, lambda_flight, margin_q, margin_speed;
  std::vector<double> altitude;                   // Z [m]
  std::vector<double> q_flight, velocity_flight;  // [Pa], [m/s]
  // The smallest margin q_crit / q_flight over the rows (row 0: no row has one).
  double minimum_margin = 0, minimum_time = 0, minimum_mach = 0;
  std::int64_t minimum_row = 0, minimum_branch = 0;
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
  // A dimensioned case (empty otherwise): the onset in SI per point, NaN where not found:
  // q_crit = lambda_crit D / (2 a^3) [Pa], velocity_crit = sqrt(2 q_crit / rho) [m/s],
  // frequency_hz = omega / (2 pi t0) [Hz].
  std::vector<double> q_crit, velocity_crit, frequency_hz;
  // Laminated plates (every point's Plate model = 'laminate'; empty otherwise): per point its
  // bending stiffness over D11 in the order 11, 12, 22, 66, 16, 26 ([point * 6 + j]), and the
  // reference D11 [N m] of lambda when the points are dimensioned with a ply stack (empty
  // otherwise). A grid over a ply angle changes both from point to point.
  std::vector<double> bending_ratios, reference_bending_stiffness;
  // A dimensioned case whose points share their edges (0: none): a, b [m], for the mode-shape
  // grid in metres beside xi, eta (x_m = xi a, y_m = eta b; b = 0 for the 2-D panel).
  double edge_a_m = 0, edge_b_m = 0;
  // Root attributes describing the case.
  std::string aerodynamics, edges;
  BoundaryFlight flight;  // along a trajectory (empty row: none)
};

// Writes the variables and the root attributes taifun_file_kind = "boundary",
// taifun_schema_version, map_dimensions (the axes' names, space separated), aerodynamics,
// edges. Error(Internal) when the sizes do not fit together.
void write_boundary_map(const Group& root, const BoundaryMapData& data);

// Reads a boundary file back (taifun_file_kind "boundary"; every shape checked against its
// dimensions first). The points carry mach (from the mach_number axis, or the flight's mach
// variable, else NaN), lambda_crit, frequency (from `omega`; `frequency` in version 1), found, branch (0-based, -1 where not found), root, mode (empty where not found),
// root_failures, steps and the locus (when stored). Error(Io) naming the variable on a file of
// another kind or a wrong shape.
BoundaryMapData read_boundary_map(const File& f);

}  // namespace taifun::io
