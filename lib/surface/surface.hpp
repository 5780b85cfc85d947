#pragma once
// taifun::surface — the surface grid of thesis section 4.3: the modal solution turned into the
// deflection w/h(xi, eta, tau) on an Nx x Ny grid through the modal expansion (eq. 3.35)
//
//   W(xi_i, eta_j, tau) = Scaling * sum_k q_k(tau) X_m(k)(xi_i) Y_n(k)(eta_j),
//
// with X, Y from modes::eval (pinned or clamped; Y = 1 for the 2-D panel, aspect ratio 0).
// Grid: "No. of elements in x" = Nx POINTS xi_i = i/(Nx-1), i = 0..Nx-1, edges included (Nx = 1:
// the centre line xi = 1/2); the same for eta with Ny.
// The shape matrix is computed once; frames are evaluated a block of time steps at a time by one
// matrix product, so writing dominates.
#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/limits.hpp"
#include "h5/hdf5.hpp"
#include "io/surface_file.hpp"
#include "modes/basis.hpp"
#include "modes/beam_functions.hpp"

namespace taifun::input {
struct Configuration;
}

namespace taifun::surface {

using RowMatrix = io::RowMatrix;

struct Window {
  double start = 0, end = 0;  // closed interval of tau
};

// The modes (the basis: edges, a/b with 0 the 2-D panel, Y = 1; modes_x, modes_y, in q order
// k = (n-1) modes_x + m - 1) and the grid and frames written.
struct SurfaceSpec : modes::Basis {
  int points_x = 50, points_y = 50;  // grid points (No. of elements in x / y)
  double scale = 1;                 // Scaling
  // Selection of time samples (sample = index of the (tau, q) pair fed, 0-based):
  // written when sample % every == 0, tau >= start_tau and (windows empty or tau in a window).
  int every = 1;                // Surface plot period
  double start_tau = 0;         // Start surface solution
  std::vector<Window> windows;  // Start/End surface plot(k); empty: all times
  // File options.
  bool tecplot_header = true;  // recorded for taifun-export (Write tecplot header)
  int deflate = 1;             // gzip level of w (1: about as small as 4..9 here, fastest)
  std::uint64_t block = 64;    // frames evaluated (and written) per block
  bool flush_file = true;      // H5Fflush after each written block (a killed run keeps it)
  // SI coordinates and deflection beside the non-dimensional ones (a dimensioned case;
  // input/physical_scales.hpp): 0 = none.
  double edge_a = 0, edge_b = 0;  // a, b [m] (x_m = xi a, y_m = eta b)
  double thickness = 0;           // h [m] (w_m = w h)
  double time_scale = 0;          // t0 [s per unit tau] (time_s = tau t0)

  int modes() const { return size(); }
  void validate() const;  // throws Error(Input, ...) on nx/ny < 1, every < 1, bad windows, ...
  // The resource rule (core/limits.hpp) for a surface of at most `samples` time samples: the
  // grid's shape matrix and a block of frames in memory (--max-memory), every selectable frame
  // written uncompressed (--max-output-bytes). Error(Input) naming the setting to lower.
  void check_resources(std::uint64_t samples, const ResourceLimits& limits) const;
};

// Grid coordinates in [0, 1]: i/(n-1), i = 0..n-1 (n = 1: {0.5}).
std::vector<double> grid(int n);

// Shape matrix transposed: PhiT(k, j*nx + i) = scale * X_m(k)(xi_i) * Y_n(k)(eta_j), so that a
// block of frames is W[t, p] = Q[t, k] PhiT(k, p) (row-major: p = j*nx + i, x fastest).
RowMatrix shape_matrix_t(const SurfaceSpec& spec);

// Decides which samples become frames.
class FrameSelector {
 public:
  explicit FrameSelector(const SurfaceSpec& spec);
  bool operator()(std::uint64_t sample, double tau) const;
  // True when no sample at or after tau can be selected any more (past the last window).
  bool finished(double tau) const;

 private:
  int every_;
  double start_;
  std::vector<Window> windows_;
};

// Evaluates frames: W = Q PhiT for a block of modal states.
class SurfaceGrid {
 public:
  explicit SurfaceGrid(const SurfaceSpec& spec);
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const RowMatrix& shape_t() const { return phit_; }
  std::size_t points() const { return static_cast<std::size_t>(phit_.cols()); }
  // q: [n, modes] row-major; w: resized to [n, ny*nx].
  void evaluate(const Eigen::Ref<const RowMatrix>& q, RowMatrix& w) const;

 private:
  std::vector<double> x_, y_;
  RowMatrix phit_;
};

// Writes a surface file (schemas/surface.json) into `root` from a stream of (tau, q) samples:
// the samples are selected (FrameSelector), buffered, evaluated a block at a time and written.
// taifun-run feeds it every stored state; taifun-surface feeds it the rows of a history.
class SurfaceRecorder {
 public:
  SurfaceRecorder(const io::Group& root, const SurfaceSpec& spec);
  SurfaceRecorder(const SurfaceRecorder&) = delete;
  SurfaceRecorder& operator=(const SurfaceRecorder&) = delete;
  ~SurfaceRecorder();  // writes buffered frames; errors are reported on stderr, never thrown

  // One sample; returns true when it is selected as a frame.
  bool record(double tau, const Eigen::Ref<const Eigen::VectorXd>& q);
  // n samples: tau[n], q [n, modes] row-major. Returns the number selected.
  std::size_t record_block(std::span<const double> tau, const Eigen::Ref<const RowMatrix>& q);

  std::uint64_t samples() const { return samples_; }  // samples fed
  std::uint64_t frames() const { return frames_; }    // frames selected (written or buffered)
  const SurfaceGrid& grid() const { return grid_; }
  const FrameSelector& selector() const { return select_; }
  void flush();  // evaluate and write the buffered frames
  void close();  // flush and close the datasets (throws on error)

 private:
  SurfaceSpec spec_;
  SurfaceGrid grid_;
  FrameSelector select_;
  std::optional<io::SurfaceWriter> writer_;
  RowMatrix qbuf_, wbuf_;
  std::vector<double> tbuf_;
  Eigen::Index nbuf_ = 0;
  std::uint64_t samples_ = 0, frames_ = 0;
};

// The surface settings of a run: from the validated case's configuration (taifun-run) ...
SurfaceSpec spec_from_config(const input::Configuration& c);
// ... or from a history file (schemas/history.json): /model edges, /derived aspect_ratio,
// mode_m/mode_n and the /input identifiers (defaults of docs/input.md when absent).
SurfaceSpec spec_from_history(const io::File& history);

// Where taifun-run writes the surface of a case: next to the history ("<dir>/<stem>.surface.h5"
// for -o <dir>/<stem>.h5), and <Output folder>/surface.h5 when the history goes to stdout ("-") or
// to its default <Output folder>/history.h5.
std::string surface_output_path(const input::Configuration& c, const std::string& history_output);

modes::Edge parse_edges(const std::string& edges, const std::string& where);

// The flutter mode's deflection W(xi, eta) = sum_k x_k X_m(k)(xi) Y_n(k)(eta) (complex; modes
// and their evaluation as the surface grid) on nx x ny points xi = i/(nx-1),
// eta = j/(ny-1) (edges included; the 2-D panel, aspect ratio 0: ny = 1, eta = 1/2, Y = 1).
struct ModeShape {
  std::vector<double> x, y;             // xi, eta of the grid
  std::vector<std::complex<double>> w;  // [j * nx + i] (row-major [y, x])
};
ModeShape flutter_mode_shape(const modes::Basis& basis, const Eigen::VectorXcd& mode, int nx,
                             int ny);

}  // namespace taifun::surface
