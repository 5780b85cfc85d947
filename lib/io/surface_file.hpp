#pragma once
// The surface file (layout: schemas/surface.json): the deflection w/h on an Nx x Ny grid of the
// panel at selected times, w[time, y, x], one time step per chunk, deflate-compressed, with the
// time/y/x dimension scales and CF attributes that ParaView's netCDF CF reader needs to show it as
// an animated image. Written by taifun-surface and (Plot surface solution) by taifun-run through
// surface::SurfaceRecorder; only the public API of h5/hdf5.hpp is used here.
#include <cstdint>
#include <string>
#include <vector>

#include "h5/hdf5.hpp"

namespace taifun::io {

inline constexpr int kSurfaceSchemaVersion = 1;

struct SurfaceWindowAttr {
  double start = 0, end = 0;
};

struct SurfaceLayout {
  std::vector<double> x;         // xi of the grid columns (in [0, 1])
  std::vector<double> y;         // eta of the grid rows (in [0, 1])
  std::string edges = "pinned";  // pinned | clamped | elastic
  double stiffness_x = 0, stiffness_y = 0;  // elastic edges: k_x, k_y (written for elastic)
  double aspect_ratio = 0;       // a/b (0: 2-D panel)
  std::int64_t modes = 0;        // number of Galerkin modes used
  // The output settings actually used, recorded in /input (appendix D identifiers).
  double scaling = 1;                      // Scaling
  std::int64_t period = 1;                 // Surface plot period
  double start_tau = 0;                    // Start surface solution
  std::vector<SurfaceWindowAttr> windows;  // Start/End surface plot(k); empty: every time
  bool write_tecplot_header = true;        // Write tecplot header (used by taifun-export)
  int deflate = 1;                         // gzip level of w (0 = none)
  std::uint64_t flush_frames = 32;         // frames buffered before a write
  bool flush_file = true;                  // H5Fflush after each written block
  // SI: x_m [x] = xi a, y_m [y] = eta b (when edge_a > 0; y_m only with edge_b > 0),
  // w_m [time, y, x] = w h (thickness > 0), time_s [time] = tau t0 (time_scale > 0).
  double edge_a = 0, edge_b = 0, thickness = 0, time_scale = 0;
};

// The history a surface file was computed from (taifun-surface), as the root attribute
// history_file: the path as given, "<stdin>" for "-".
void write_surface_source(const Group& root, const std::string& history_file);

class SurfaceWriter {
 public:
  SurfaceWriter(const Group& root, const SurfaceLayout& layout);
  // n frames: tau[n] and n * ny * nx values, row-major [frame][y][x].
  void append(const double* tau, const double* frames, std::size_t n);
  std::uint64_t frames() const { return time_.rows(); }
  std::uint64_t frame_size() const { return w_.row_size(); }
  void close();

 private:
  AppendableDataset time_, w_, time_s_, w_m_;
  double thickness_ = 0, time_scale_ = 0;
  std::vector<double> buf_;
};

}  // namespace taifun::io
