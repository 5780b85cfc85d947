#include "surface/surface.hpp"

#include "input/physical_scales.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/error.hpp"
#include "input/config.hpp"
#include "input/load_case.hpp"
#include "io/history_reader.hpp"

namespace taifun::surface {

namespace {
// Window bounds are compared with a small tolerance: stored times are n * Delta tau.
double tol(double v) { return 1e-9 * std::max(1.0, std::abs(v)); }
}  // namespace

void SurfaceSpec::check_resources(std::uint64_t samples, const ResourceLimits& lim) const {
  const double points = static_cast<double>(points_x) * points_y;
  const double memory = points * (modes() + static_cast<double>(block)) * sizeof(double) * 2;
  if (!(memory <= lim.max_memory_bytes))
    throw Error(ErrorKind::Input, "No. of elements in x",
                fmt::format("a grid of {} x {} points over {} modes needs about {} of memory "
                            "(limit {}, --max-memory)",
                            points_x, points_y, modes(), format_bytes(memory),
                            format_bytes(lim.max_memory_bytes)));
  const double frames = std::floor(static_cast<double>(samples) / std::max(1, every)) + 1;
  const double output = frames * (points + 1) * sizeof(double);
  if (!(output <= lim.max_output_bytes))
    throw Error(ErrorKind::Input, "Surface plot period",
                fmt::format("up to {:.6g} frames of {} x {} points: about {} of output (limit {}, "
                            "--max-output-bytes; or choose windows)",
                            frames, points_x, points_y, format_bytes(output),
                            format_bytes(lim.max_output_bytes)));
}

void SurfaceSpec::validate() const {
  auto bad = [](const std::string& what, const std::string& why) {
    throw Error(ErrorKind::Input, what, why);
  };
  if (points_x < 1) bad("No. of elements in x", fmt::format("must be >= 1 (got {})", points_x));
  if (points_y < 1) bad("No. of elements in y", fmt::format("must be >= 1 (got {})", points_y));
  if (every < 1) bad("Surface plot period", fmt::format("must be >= 1 (got {})", every));
  if (!std::isfinite(scale)) bad("Scaling", "must be finite");
  basis().validate();
  for (std::size_t k = 0; k < windows.size(); ++k)
    if (!(windows[k].end >= windows[k].start))
      bad(fmt::format("End surface plot({})", k + 1),
          fmt::format("must be >= Start surface plot({}) (got {} < {})", k + 1, windows[k].end,
                      windows[k].start));
  if (deflate < 0 || deflate > 9) bad("deflate", "must be 0..9");
  if (block < 1) bad("block", "must be >= 1");
}

std::vector<double> grid(int n) {
  if (n == 1) return {0.5};
  std::vector<double> g(static_cast<std::size_t>(std::max(n, 0)));
  for (int i = 0; i < n; ++i) g[i] = static_cast<double>(i) / (n - 1);
  if (n > 1) g.back() = 1.0;
  return g;
}

RowMatrix shape_matrix_t(const SurfaceSpec& spec) {
  const std::vector<double> x = grid(spec.points_x), y = grid(spec.points_y);
  const modes::Family fx = modes::family_x(spec);
  const modes::Family fy = modes::family_y(spec);
  const int K = spec.modes();
  RowMatrix phit(K, static_cast<Eigen::Index>(x.size() * y.size()));
  for (int k = 0; k < K; ++k) {
    std::vector<double> X(x.size()), Y(y.size());
    for (std::size_t i = 0; i < x.size(); ++i) X[i] = modes::eval(fx, spec.m_of(k), x[i]);
    for (std::size_t j = 0; j < y.size(); ++j) Y[j] = modes::eval(fy, spec.n_of(k), y[j]);
    for (std::size_t j = 0; j < y.size(); ++j)
      for (std::size_t i = 0; i < x.size(); ++i)
        phit(k, static_cast<Eigen::Index>(j * x.size() + i)) = spec.scale * X[i] * Y[j];
  }
  return phit;
}

FrameSelector::FrameSelector(const SurfaceSpec& spec)
    : every_(std::max(1, spec.every)), start_(spec.start_tau), windows_(spec.windows) {}

bool FrameSelector::operator()(std::uint64_t sample, double tau) const {
  if (sample % static_cast<std::uint64_t>(every_) != 0) return false;
  if (tau < start_ - tol(start_)) return false;
  if (windows_.empty()) return true;
  for (const Window& w : windows_)
    if (tau >= w.start - tol(w.start) && tau <= w.end + tol(w.end)) return true;
  return false;
}

bool FrameSelector::finished(double tau) const {
  if (windows_.empty()) return false;
  for (const Window& w : windows_)
    if (tau <= w.end + tol(w.end)) return false;
  return true;
}

SurfaceGrid::SurfaceGrid(const SurfaceSpec& spec)
    : x_(grid(spec.points_x)), y_(grid(spec.points_y)), phit_(shape_matrix_t(spec)) {}

void SurfaceGrid::evaluate(const Eigen::Ref<const RowMatrix>& q, RowMatrix& w) const {
  if (q.cols() != phit_.rows())
    throw Error(
        ErrorKind::Internal, "surface",
        fmt::format("{} modal coordinates given, the grid has {} modes", q.cols(), phit_.rows()));
  w.resize(q.rows(), phit_.cols());
  w.noalias() = q * phit_;
}

namespace {
io::SurfaceLayout layout_of(const SurfaceSpec& spec, const SurfaceGrid& g) {
  io::SurfaceLayout l;
  l.x = g.x();
  l.y = g.y();
  l.edges = std::string(modes::to_string(spec.edges));
  l.stiffness_x = spec.stiffness_x;
  l.stiffness_y = spec.stiffness_y;
  l.aspect_ratio = spec.aspect_ratio;
  l.modes = spec.modes();
  l.scaling = spec.scale;
  l.period = spec.every;
  l.start_tau = spec.start_tau;
  for (const Window& w : spec.windows) l.windows.push_back({w.start, w.end});
  l.write_tecplot_header = spec.tecplot_header;
  l.deflate = spec.deflate;
  l.flush_frames = spec.block;
  l.flush_file = spec.flush_file;
  l.edge_a = spec.edge_a;
  l.edge_b = spec.edge_b;
  l.thickness = spec.thickness;
  l.time_scale = spec.time_scale;
  return l;
}
}  // namespace

SurfaceRecorder::SurfaceRecorder(const io::Group& root, const SurfaceSpec& spec)
    : spec_((spec.validate(), spec)), grid_(spec_), select_(spec_) {
  writer_.emplace(root, layout_of(spec_, grid_));
  qbuf_.resize(static_cast<Eigen::Index>(spec_.block), spec_.modes());
  tbuf_.resize(spec_.block);
}

SurfaceRecorder::~SurfaceRecorder() {
  try {
    flush();
  } catch (const std::exception& e) {
    std::cerr << "taifun: surface: " << e.what() << "\n";
  }
}

bool SurfaceRecorder::record(double tau, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const std::uint64_t s = samples_++;
  if (!select_(s, tau)) return false;
  if (q.size() != qbuf_.cols())
    throw Error(
        ErrorKind::Internal, "surface",
        fmt::format("{} modal coordinates given, the grid has {} modes", q.size(), qbuf_.cols()));
  qbuf_.row(nbuf_) = q.transpose();
  tbuf_[static_cast<std::size_t>(nbuf_)] = tau;
  ++nbuf_;
  ++frames_;
  if (nbuf_ == qbuf_.rows()) flush();
  return true;
}

std::size_t SurfaceRecorder::record_block(std::span<const double> tau,
                                          const Eigen::Ref<const RowMatrix>& q) {
  if (static_cast<Eigen::Index>(tau.size()) != q.rows() || q.cols() != qbuf_.cols())
    throw Error(ErrorKind::Internal, "surface",
                fmt::format("block of {} times and {} x {} modal coordinates ({} modes)",
                            tau.size(), q.rows(), q.cols(), qbuf_.cols()));
  std::size_t selected = 0;
  for (std::size_t r = 0; r < tau.size(); ++r) {
    const std::uint64_t s = samples_++;
    if (!select_(s, tau[r])) continue;
    qbuf_.row(nbuf_) = q.row(static_cast<Eigen::Index>(r));
    tbuf_[static_cast<std::size_t>(nbuf_)] = tau[r];
    ++nbuf_;
    ++frames_;
    ++selected;
    if (nbuf_ == qbuf_.rows()) flush();
  }
  return selected;
}

void SurfaceRecorder::flush() {
  if (nbuf_ == 0 || !writer_) return;
  grid_.evaluate(qbuf_.topRows(nbuf_), wbuf_);
  const std::size_t n = static_cast<std::size_t>(nbuf_);
  nbuf_ = 0;  // dropped also when the write fails: never written twice
  writer_->append(tbuf_.data(), wbuf_.data(), n);
}

void SurfaceRecorder::close() {
  flush();
  if (writer_) {
    writer_->close();
    writer_.reset();
  }
}

std::string surface_output_path(const input::Configuration& c, const std::string& history_output) {
  namespace fs = std::filesystem;
  const std::string& out = c.output.output_folder;
  const fs::path folder = out.empty() ? fs::path(".") : fs::path(out);
  if (history_output.empty() || history_output == "-") return (folder / "surface.h5").string();
  fs::path p(history_output);
  if (p.filename() == "history.h5") return (p.parent_path() / "surface.h5").string();
  return (p.parent_path() / (p.stem().string() + ".surface.h5")).string();
}

modes::Edge parse_edges(const std::string& edges, const std::string& where) {
  if (const auto e = modes::parse_edge(edges)) return *e;
  throw Error(ErrorKind::Input, where,
              fmt::format("edges '{}' (expected {})", edges, modes::edge_words()));
}

SurfaceSpec spec_from_config(const input::Configuration& c) {
  SurfaceSpec s;
  static_cast<modes::Basis&>(s) = c.plate.basis();
  const input::SurfaceOptions& o = c.output.surface;
  s.points_x = o.elements_x;
  s.points_y = o.elements_y;
  s.scale = o.scaling;
  s.every = o.period;
  s.start_tau = o.start_tau;
  for (const auto& w : o.windows) s.windows.push_back({w.start, w.end});
  s.tecplot_header = c.output.write_tecplot_header;
  const input::PhysicalScales& si = c.si;
  if (si.available) {
    s.edge_a = si.edge_a;
    s.edge_b = si.edge_b;
    s.thickness = si.thickness;
    s.time_scale = si.time_scale;
  }
  return s;
}

SurfaceSpec spec_from_history(const io::File& h) {
  const io::HistoryModel m = io::read_history_model(h);
  // The stored parameters rebuilt into the case as taifun-run validated it (the one input
  // path, input/load_case.hpp): the same defaults and rules as the run that wrote the file.
  SurfaceSpec s = spec_from_config(input::configure_stored(m.parameters, m.input_where));
  static_cast<modes::Basis&>(s) = m.basis;
  return s;
}

ModeShape flutter_mode_shape(const modes::Basis& basis, const Eigen::VectorXcd& mode, int nx,
                             int ny) {
  if (nx < 1 || ny < 1)
    throw Error(ErrorKind::Usage, "--mode-grid",
                fmt::format("needs at least one point each way (got {}, {})", nx, ny));
  SurfaceSpec s;
  static_cast<modes::Basis&>(s) = basis;
  s.points_x = nx;
  s.points_y = basis.aspect_ratio == 0.0 ? 1 : ny;  // the 2-D panel: one line (Y = 1)
  s.scale = 1.0;
  const SurfaceGrid g(s);
  ModeShape out;
  out.x = g.x();
  out.y = g.y();
  const Eigen::Index np = static_cast<Eigen::Index>(g.points());
  out.w.assign(static_cast<std::size_t>(np), std::complex<double>(0.0, 0.0));
  if (mode.size() != g.shape_t().rows()) return out;  // no mode (not found): zero, caller NaNs
  // W = x^T PhiT, real and imaginary parts through the surface grid's own shape matrix.
  RowMatrix q(2, mode.size());
  q.row(0) = mode.real().transpose();
  q.row(1) = mode.imag().transpose();
  RowMatrix w;
  g.evaluate(q, w);
  for (Eigen::Index p = 0; p < np; ++p) out.w[static_cast<std::size_t>(p)] = {w(0, p), w(1, p)};
  return out;
}

}  // namespace taifun::surface
