#include "io/surface_file.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/detail/metre_axes.hpp"

namespace taifun::io {

void write_surface_source(const Group& root, const std::string& history_file) {
  root.set_string_attr("history_file", history_file == "-" ? "<stdin>" : history_file);
}

SurfaceWriter::SurfaceWriter(const Group& root, const SurfaceLayout& layout) {
  const std::uint64_t nx = layout.x.size(), ny = layout.y.size();
  if (nx == 0 || ny == 0)
    throw Error(ErrorKind::Internal, root.where(), "surface grid without points");
  root.set_string_attr("taifun_file_kind", "surface");
  root.set_int_attr("taifun_schema_version", kSurfaceSchemaVersion);
  root.set_string_attr("edges", layout.edges);
  root.set_double_attr("aspect_ratio", layout.aspect_ratio);
  root.set_int_attr("modes", layout.modes);

  AppendOptions topt;
  topt.flush_rows = layout.flush_frames;
  topt.flush_file = false;
  time_ =
      root.create_appendable("time", {}, "1", "non-dimensional time tau = t sqrt(D/(m a^4))", topt);
  time_.dataset().make_scale("time");
  time_.dataset().set_string_attr("standard_name", "time");
  time_.dataset().set_string_attr("axis", "T");

  Dataset y = root.write_vector("y", std::span<const double>(layout.y), "1",
                                "spanwise position eta = y/b of the grid rows");
  y.make_scale("y");
  Dataset x = root.write_vector("x", std::span<const double>(layout.x), "1",
                                "streamwise position xi = x/a of the grid columns");
  x.make_scale("x");

  AppendOptions wopt;
  wopt.chunk_rows = 1;  // one time step per chunk
  wopt.flush_rows = layout.flush_frames;
  wopt.deflate = layout.deflate;
  wopt.shuffle = layout.deflate > 0;
  wopt.flush_file = layout.flush_file;
  w_ = root.create_appendable(
      "w", {ny, nx}, "1",
      layout.scaling == 1.0
          ? std::string("panel deflection w/h")
          : fmt::format("panel deflection w/h scaled by {} (Scaling)", layout.scaling),
      wopt);
  w_.dataset().attach_scale(time_.dataset(), 0);
  w_.dataset().attach_scale(y, 1);
  w_.dataset().attach_scale(x, 2);
  thickness_ = layout.thickness;
  time_scale_ = layout.time_scale;
  if (layout.edge_a > 0) {
    detail::write_metre_axis(root, "x_m", layout.x, layout.edge_a, "streamwise position x = xi a",
                             x);
    if (layout.edge_b > 0)
      detail::write_metre_axis(root, "y_m", layout.y, layout.edge_b, "spanwise position y = eta b",
                               y);
  }
  if (time_scale_ > 0) {
    time_s_ = root.create_appendable("time_s", {}, "s", "time t = tau sqrt(m a^4 / D)", topt);
    time_s_.dataset().attach_scale(time_.dataset(), 0);
  }
  if (thickness_ > 0) {
    w_m_ = root.create_appendable(
        "w_m", {ny, nx}, "m",
        layout.scaling == 1.0 ? std::string("panel deflection w = (w/h) h")
                              : fmt::format("panel deflection w = (w/h) h scaled by {} (Scaling)",
                                            layout.scaling),
        wopt);
    w_m_.dataset().attach_scale(time_.dataset(), 0);
    w_m_.dataset().attach_scale(y, 1);
    w_m_.dataset().attach_scale(x, 2);
  }

  Group in = root.require_group("input");
  in.set_string_attr("long_name", "surface output settings used (thesis appendix D identifiers)");
  in.set_int_attr("No. of elements in x", static_cast<std::int64_t>(nx));
  in.set_int_attr("No. of elements in y", static_cast<std::int64_t>(ny));
  in.set_double_attr("Scaling", layout.scaling);
  in.set_int_attr("Surface plot period", layout.period);
  in.set_double_attr("Start surface solution", layout.start_tau);
  in.set_int_attr("No. of plot periods", static_cast<std::int64_t>(layout.windows.size()));
  for (std::size_t k = 0; k < layout.windows.size(); ++k) {
    in.set_double_attr(fmt::format("Start surface plot({})", k + 1), layout.windows[k].start);
    in.set_double_attr(fmt::format("End surface plot({})", k + 1), layout.windows[k].end);
  }
  in.set_string_attr("Write tecplot header", layout.write_tecplot_header ? ".true." : ".false.");
}

void SurfaceWriter::append(const double* tau, const double* frames, std::size_t n) {
  if (n == 0) return;
  time_.append_rows(tau, n);
  w_.append_rows(frames, n);
  if (time_scale_ > 0) {
    buf_.assign(tau, tau + n);
    for (double& v : buf_) v *= time_scale_;
    time_s_.append_rows(buf_.data(), n);
  }
  if (thickness_ > 0) {
    buf_.assign(frames, frames + n * w_.row_size());
    for (double& v : buf_) v *= thickness_;
    w_m_.append_rows(buf_.data(), n);
  }
}

void SurfaceWriter::close() {
  for (AppendableDataset* a : {&w_m_, &time_s_, &w_})
    if (a->valid()) a->close();
  if (time_.valid()) time_.close();
}

}  // namespace taifun::io
