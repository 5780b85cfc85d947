#include "io/history.hpp"

#include "core/json.hpp"

#include <fmt/format.h>


#include <variant>

#include "input/config.hpp"
#include "input/parameters.hpp"
#include "io/admittance_file.hpp"

namespace taifun::io {

namespace {
AppendOptions series_options(int deflate) {
  AppendOptions o;
  o.deflate = deflate;
  o.shuffle = deflate > 0;
  // Rows are written in blocks; the file itself is not flushed per block (H5Fflush of every
  // series dominated the run time): a run that ends in the process (divergence, error)
  // closes the file properly anyway.
  o.flush_rows = 4096;
  o.flush_file = false;
  return o;
}
}  // namespace


HistoryWriter::HistoryWriter(const Group& root, const HistoryLayout& layout) : layout_(layout) {
  const std::uint64_t N = layout.mode_m.size(), P = layout.x.size();
  const AppendOptions opt = series_options(layout.deflate);
  root.set_string_attr("taifun_file_kind", "history");
  root.set_int_attr("taifun_schema_version", kHistorySchemaVersion);

  time_ = root.create_appendable("time", {}, "1", "non-dimensional time tau = t sqrt(D/(m a^4))",
                                 series_options(0));
  time_.dataset().make_scale("time");

  std::vector<std::int64_t> idx(N), mm(N), nn(N);
  for (std::uint64_t k = 0; k < N; ++k) {
    idx[k] = static_cast<std::int64_t>(k + 1);
    mm[k] = layout.mode_m[k];
    nn[k] = layout.mode_n[k];
  }
  Dataset mode = root.write_vector("mode", std::span<const std::int64_t>(idx), "1",
                                   "Galerkin mode number k = (n-1) Nx + m");
  mode.make_scale("mode");
  Dataset dm = root.write_vector("mode_m", std::span<const std::int64_t>(mm), "1",
                                 "streamwise half-wave index m of mode k");
  Dataset dn = root.write_vector("mode_n", std::span<const std::int64_t>(nn), "1",
                                 "spanwise index n of mode k");
  dm.attach_scale(mode, 0);
  dn.attach_scale(mode, 0);
  Dataset x = root.write_vector("x", std::span<const double>(layout.x), "1",
                                "streamwise position xi = x/a of the plot points (eta = 1/2)");
  x.make_scale("x");

  auto series = [&](const char* name, const Dataset& scale, std::uint64_t n, const char* units,
                    const char* long_name) {
    AppendableDataset a = root.create_appendable(name, {n}, units, long_name, opt);
    a.dataset().attach_scale(time_.dataset(), 0);
    a.dataset().attach_scale(scale, 1);
    return a;
  };
  q_ = series("q", mode, N, "1", "generalized coordinate q_k, w/h = sum_k q_k psi_k(xi, eta)");
  qdot_ = series("qdot", mode, N, "1", "generalized velocity dq_k/dtau");
  w_ = series("w", x, P, "1", "panel deflection w/h at the plot points");
  wdot_ = series("wdot", x, P, "1", "deflection rate d(w/h)/dtau at the plot points");
  if (layout.participation)
    part_ = series("participation", mode, N, "1",
                   "modal participation q_k^2 / sum_j q_j^2 (fraction of the modal norm)");
  if (layout.flow) {
    mach_ = root.create_appendable("mach", {}, "1", "Mach number M(tau)", opt);
    mach_.dataset().attach_scale(time_.dataset(), 0);
    lambda_ = root.create_appendable("lambda", {}, "1",
                                     "non-dimensional dynamic pressure lambda(tau)", opt);
    lambda_.dataset().attach_scale(time_.dataset(), 0);
  }
  if (layout.flow_mu) {
    mu_ = root.create_appendable("mu", {}, "1", "density ratio mu(tau) = rho a / m", opt);
    mu_.dataset().attach_scale(time_.dataset(), 0);
  }
  if (layout.time_scale > 0) {
    time_s_ = root.create_appendable("time_s", {}, "s",
                                     "time t = t_start + tau sqrt(m a^4 / D) (SI, beside tau)", opt);
    time_s_.dataset().attach_scale(time_.dataset(), 0);
  }
  if (layout.thickness > 0)
    w_m_ = series("w_m", x, P, "m", "panel deflection w = (w/h) h at the plot points (SI)");
}

void HistoryWriter::append(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                           const Eigen::VectorXd& w, const Eigen::VectorXd& wdot,
                           const Eigen::VectorXd* participation, double mach, double lambda,
                           double mu) {
  time_.append(tau);
  q_.append_row(q.data(), static_cast<std::size_t>(q.size()));
  qdot_.append_row(qdot.data(), static_cast<std::size_t>(qdot.size()));
  w_.append_row(w.data(), static_cast<std::size_t>(w.size()));
  wdot_.append_row(wdot.data(), static_cast<std::size_t>(wdot.size()));
  if (layout_.participation && participation)
    part_.append_row(participation->data(), static_cast<std::size_t>(participation->size()));
  if (layout_.flow) {
    mach_.append(mach);
    lambda_.append(lambda);
  }
  if (layout_.flow_mu) mu_.append(mu);
  if (layout_.time_scale > 0) time_s_.append(layout_.time_offset + tau * layout_.time_scale);
  if (layout_.thickness > 0) {
    wm_ = layout_.thickness * w;
    w_m_.append_row(wm_.data(), static_cast<std::size_t>(wm_.size()));
  }
}

void HistoryWriter::close() {
  for (AppendableDataset* a :
       {&q_, &qdot_, &w_, &wdot_, &part_, &mach_, &lambda_, &mu_, &time_s_, &w_m_})
    if (a->valid()) a->close();
  if (time_.valid()) time_.close();
}

void write_used_admittance(const Group& root, const aero::AdmittanceTable& table,
                           const aero::AccuracyOptions& acc) {
  write_admittance(root.require_group("admittance"), table, acc);
}

void write_model(const Group& root, const ModelRecord& m) {
  Group g = root.require_group("model");
  g.set_string_attr("long_name", "Galerkin model of the run (non-dimensional)");
  g.set_string_attr("edges", m.edges);
  if (m.edges == modes::to_string(modes::Edge::Elastic)) {
    g.set_double_attr("stiffness_x", m.stiffness_x);
    g.set_double_attr("stiffness_y", m.stiffness_y);
  }
  g.set_string_attr("aerodynamic_model", m.aerodynamic_model);
  g.set_string_attr("structural_model", m.structural_model);
  for (const auto& [name, value] : m.structural_parameters) g.set_double_attr(name, value);
  g.set_int_attr("adams_bashforth_order", m.adams_bashforth_order);
  g.set_string_attr("integration_method", m.integration_method);
  g.set_double_attr("divergence_bound", m.divergence_bound);
  g.set_double_attr("dtau", m.dtau);
  if (!m.trajectory_mach_nodes.empty()) {
    g.set_doubles_attr("trajectory_mach_nodes", m.trajectory_mach_nodes);
    g.set_double_attr("trajectory_grid_ds", m.trajectory_grid_ds);
    g.set_int_attr("trajectory_moment_order", m.trajectory_moment_order);
  }
  if (m.has_trajectory_start) {
    g.set_double_attr("trajectory_start", m.trajectory_start);
    g.set_string_attr("trajectory_start_units", m.trajectory_start_in_seconds ? "s" : "1");
  }
  if (!m.bending_ratios.empty()) {
    g.set_string_attr("laminate_reference", "D11");
    g.set_doubles_attr("bending_ratios", m.bending_ratios);
    if (!m.inplane_ratios.empty()) g.set_doubles_attr("inplane_ratios", m.inplane_ratios);
  }
  if (!m.ply_angle.empty()) {
    g.set_doubles_attr("laminate_A", m.laminate_a);
    g.set_doubles_attr("laminate_B", m.laminate_b);
    g.set_doubles_attr("laminate_D", m.laminate_d);
    g.set_double_attr("laminate_thickness", m.laminate_thickness);
    g.set_double_attr("laminate_mass_per_area", m.laminate_mass_per_area);
    g.set_ints_attr("ply_material", m.ply_material);
    g.set_doubles_attr("ply_angle", m.ply_angle);
    g.set_doubles_attr("ply_thickness", m.ply_thickness);
    g.set_doubles_attr("material_table", m.material_table);
  }
  Dataset mode = root.open_dataset("mode");
  Dataset nf = g.write_vector("natural_frequency", std::span<const double>(m.natural_frequency),
                              "1", "natural circular frequencies omega (per unit tau), ascending");
  nf.attach_scale(mode, 0);
  if (m.membrane_tensor.rows() > 0) {
    const RowMatrix& T = m.membrane_tensor;
    Dataset rows = g.create_index_scale("tensor_row", static_cast<std::uint64_t>(T.rows()),
                                        "row j*N + m (0-based) of the membrane tensor");
    Dataset pairs = g.create_index_scale("mode_pair", static_cast<std::uint64_t>(T.cols()),
                                         "mode pair (k <= l), 0-based");
    Dataset t = g.write_matrix("membrane_tensor", T, "1",
                               "cubic membrane force tensor T: f_j = sum T q_m q_k q_l");
    t.attach_scale(rows, 0);
    t.attach_scale(pairs, 1);
    g.write_vector("pair_k", std::span<const std::int64_t>(m.pair_k), "1",
                   "first mode k of the pair")
        .attach_scale(pairs, 0);
    g.write_vector("pair_l", std::span<const std::int64_t>(m.pair_l), "1",
                   "second mode l of the pair")
        .attach_scale(pairs, 0);
  }
}

void write_case_metadata(const Group& root, const input::Provenance& provenance,
                         const input::Configuration& c) {
  const input::ParameterSet& parameters = provenance.parameters;
  const std::string& raw_input = provenance.raw;
  Group in = root.require_group("input");
  in.set_string_attr("long_name",
                     "input parameters: every identifier of the input file with "
                     "the value used (file, default, --set or study)");
  in.set_string_attr("input_file", parameters.file());
  Json json = Json::array();
  for (const input::Entry* e : parameters.entries()) {
    json.push_back({{"identifier", e->identifier},
                    {"value", e->value_text()},
                    {"source", std::string(input::to_string(e->source))},
                    {"line", e->line}});
    // Typed attribute per identifier, named as printed in the input file.
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>)
            in.set_double_attr(e->identifier, v);
          else if constexpr (std::is_same_v<T, int>)
            in.set_int_attr(e->identifier, v);
          else if constexpr (std::is_same_v<T, bool>)
            in.set_string_attr(e->identifier, v ? ".true." : ".false.");
          else
            in.set_string_attr(e->identifier, v);
        },
        e->value);
  }
  in.write_text("parameters", taifun::json_text(json, 2) + "\n",
                "input parameters as JSON (identifier, value, source, line)");
  in.write_text("text", raw_input, "raw text of the input file");

  Group d = root.require_group("derived");
  d.set_string_attr("long_name",
                    "values used by the run (non-dimensional) and, with "
                    "Dimensioned values, the quantities derived from SI input");
  d.set_double_attr("mach", c.aero.flow.mach);
  d.set_double_attr("lambda", c.aero.flow.lambda);
  d.set_double_attr("mu", c.aero.flow.mu);
  d.set_double_attr("aspect_ratio", c.plate.aspect_ratio);
  d.set_int_attr("modes", c.total_modes());
  for (const input::NamedValue& v : c.derived) {
    d.set_double_attr("si_" + v.name, v.value);
    d.set_string_attr("si_" + v.name + "_units", v.unit);
  }
}

void write_run_status(const Group& root, std::string_view status, std::string_view message,
                      std::uint64_t steps, double tau_end) {
  root.set_string_attr("status", status);
  root.set_string_attr("status_message", message);
  root.set_int_attr("steps", static_cast<std::int64_t>(steps));
  root.set_double_attr("tau_end", tau_end);
}

}  // namespace taifun::io
