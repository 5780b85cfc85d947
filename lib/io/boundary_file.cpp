#include "io/boundary_file.hpp"

#include <fmt/format.h>

#include <tuple>

#include <cmath>
#include <limits>
#include <span>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/detail/layout_check.hpp"
#include "io/detail/metre_axes.hpp"
#include "io/history.hpp"

namespace taifun::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t product(const std::vector<BoundaryAxis>& axes) {
  std::uint64_t n = 1;
  for (const BoundaryAxis& a : axes) n *= a.values.size();
  return n;
}

// The flight along a trajectory: one value per point (row), and the smallest margin as root
// attributes.
template <class Attach>
void write_flight(const Group& root, const BoundaryFlight& f, std::uint64_t np, Attach attach) {
  if (f.row.size() != np || f.line.size() != np)
    throw Error(ErrorKind::Internal, "write_boundary_map", "flight rows do not match the points");
  const std::tuple<const char*, const std::vector<double>*, const char*, const char*> vars[] = {
      {"tau", &f.tau, "1", "non-dimensional time tau of the row (0 at the table's first row)"},
      {"mach", &f.mach, "1", "Mach number of the row"},
      {"mu", &f.mu, "1", "mass ratio mu = rho a / m of the row (the point's)"},
      {"altitude", &f.altitude, "m", "geometric altitude Z of the row"},
      {"lambda_flight", &f.lambda_flight, "1", "lambda = rho U^2 a^3 / D of the flight at the row"},
      {"q_flight", &f.q_flight, "Pa", "flight dynamic pressure q = lambda_flight D / (2 a^3)"},
      {"velocity_flight", &f.velocity_flight, "m/s", "flight speed sqrt(2 q_flight / rho)"},
      {"margin_q", &f.margin_q, "1",
       "flutter margin lambda_crit / lambda_flight = q_crit / q_flight (NaN: no boundary or row "
       "not computed)"},
      {"margin_speed", &f.margin_speed, "1",
       "speed margin U_crit / U_flight = sqrt(margin_q) (the row's density)"}};
  for (const auto& [name, v, units, ln] : vars) {
    if (v->empty()) continue;
    if (v->size() != np)
      throw Error(ErrorKind::Internal, "write_boundary_map", fmt::format("flight {}: size", name));
    attach(root.write_array(name, std::span<const double>(*v), Dims{np}, units, ln));
  }
  attach(root.write_array("trajectory_row", std::span<const std::int64_t>(f.row), Dims{np}, "1",
                          "row of the trajectory table (1-based)"));
  attach(root.write_array("trajectory_line", std::span<const std::int64_t>(f.line), Dims{np}, "1",
                          "line of the row in the trajectory file"));
  root.set_string_attr("trajectory_file", f.file);
  root.set_double_attr("trajectory_start", f.start);
  root.set_string_attr("trajectory_start_units", f.start_units);
  root.set_double_attr("minimum_margin", f.minimum_row > 0 ? f.minimum_margin : kNaN);
  root.set_int_attr("minimum_margin_row", static_cast<int>(f.minimum_row));
  root.set_double_attr("minimum_margin_time", f.minimum_row > 0 ? f.minimum_time : kNaN);
  root.set_double_attr("minimum_margin_mach", f.minimum_row > 0 ? f.minimum_mach : kNaN);
  root.set_int_attr("minimum_margin_branch", static_cast<int>(f.minimum_branch));
}

}  // namespace

void write_boundary_map(const Group& root, const BoundaryMapData& d) {
  const std::uint64_t np = product(d.axes);
  if (d.axes.empty() || np != d.points.size())
    throw Error(ErrorKind::Internal, root.where(),
                fmt::format("boundary map: {} points for axes of {} points", d.points.size(), np));
  const std::uint64_t nm = d.mode_m.size(), nl = d.locus_lambda.size();
  const std::uint64_t nx = d.x.size(), ny = d.two_d ? 1 : d.y.size();
  const bool shape = nx > 0;
  if (d.mode_n.size() != nm || (shape && (d.shape_abs.size() != np || d.shape_phase.size() != np)))
    throw Error(ErrorKind::Internal, root.where(), "boundary map: sizes do not fit");
  std::string dims_attr;
  for (const BoundaryAxis& a : d.axes) dims_attr += (dims_attr.empty() ? "" : " ") + a.name;
  root.set_string_attr("taifun_file_kind", "boundary");
  root.set_int_attr("taifun_schema_version", kBoundarySchemaVersion);
  root.set_string_attr("map_dimensions", dims_attr);
  root.set_string_attr("aerodynamics", d.aerodynamics);
  root.set_string_attr("edges", d.edges);

  // Coordinates: the axes (named by their input identifier), then mode, lambda, locus_branch.
  std::vector<Dataset> axes;
  Dims map_dims;
  for (const BoundaryAxis& a : d.axes) {
    Dataset c = root.write_vector(a.name, std::span<const double>(a.values), a.units,
                                  a.name == "time" ? a.identifier
                                                   : a.identifier + " (input identifier)");
    c.set_string_attr("taifun_identifier", a.identifier);
    c.make_scale(a.name);
    axes.push_back(std::move(c));
    map_dims.push_back(a.values.size());
  }
  std::vector<std::int64_t> idx(nm), mm(nm), mn(nm);
  for (std::uint64_t k = 0; k < nm; ++k) {
    idx[k] = static_cast<std::int64_t>(k + 1);
    mm[k] = d.mode_m[k];
    mn[k] = d.mode_n[k];
  }
  Dataset mode = root.write_vector("mode", std::span<const std::int64_t>(idx), "1",
                                   "modal index k (1-based, the order of the modal amplitudes)");
  mode.make_scale("mode");
  root.write_vector("mode_m", std::span<const std::int64_t>(mm), "1",
                    "streamwise index m of mode k")
      .attach_scale(mode, 0);
  root.write_vector("mode_n", std::span<const std::int64_t>(mn), "1", "spanwise index n of mode k")
      .attach_scale(mode, 0);

  // Point-wise variables [...].
  auto attach = [&](const Dataset& ds, const std::vector<const Dataset*>& tail) {
    unsigned k = 0;
    for (const Dataset& a : axes) ds.attach_scale(a, k++);
    for (const Dataset* t : tail) ds.attach_scale(*t, k++);
  };
  auto point_var = [&](const char* name, auto value, const char* units, const char* ln) {
    std::vector<double> v(np);
    for (std::uint64_t i = 0; i < np; ++i) v[i] = value(d.points[i]);
    Dataset ds = root.write_array(name, std::span<const double>(v), map_dims, units, ln);
    attach(ds, {});
    return ds;
  };
  auto point_int = [&](const char* name, auto value, const char* ln) {
    std::vector<std::int64_t> v(np);
    for (std::uint64_t i = 0; i < np; ++i) v[i] = value(d.points[i]);
    Dataset ds = root.write_array(name, std::span<const std::int64_t>(v), map_dims, "1", ln);
    attach(ds, {});
    return ds;
  };
  using P = stability::BoundaryPoint;
  point_var(
      "lambda_crit", [](const P& p) { return p.found ? p.lambda_crit : kNaN; }, "1",
      "critical dynamic pressure lambda = rho U^2 a^3 / D (NaN: no boundary below the limit)");
  point_var(
      "omega", [](const P& p) { return p.found ? p.frequency : kNaN; }, "1",
      "angular frequency |Im p| of the critical root, rad per unit tau (NaN: not found)");
  point_var(
      "root_real", [](const P& p) { return p.found ? p.root.real() : kNaN; }, "1",
      "growth rate Re p of the critical root at lambda_crit (about 0)");
  point_var(
      "root_imag", [](const P& p) { return p.found ? p.root.imag() : kNaN; }, "1",
      "Im p of the critical root at lambda_crit");
  if (!d.q_crit.empty()) {
    if (d.q_crit.size() != np || d.velocity_crit.size() != np || d.frequency_hz.size() != np)
      throw Error(ErrorKind::Internal, "write_boundary_map", "SI values do not match the points");
    const std::pair<const char*, std::tuple<const std::vector<double>*, const char*, const char*>>
        si[] = {{"q_crit", {&d.q_crit, "Pa", "critical dynamic pressure q = lambda_crit D / (2 a^3)"}},
                {"velocity_crit",
                 {&d.velocity_crit, "m/s", "critical flow speed sqrt(2 q_crit / rho)"}},
                {"frequency_hz",
                 {&d.frequency_hz, "Hz", "flutter frequency omega / (2 pi t0) of the critical root"}}};
    for (const auto& [name, v] : si) {
      const auto& [values, units, ln] = v;
      // A plain pointer for the lambda: clang before 16 cannot capture a structured binding
      // (the fuzz build, scripts/fuzz.sh).
      const std::vector<double>* column = values;
      std::size_t k = 0;
      point_var(
          name, [&](const P&) { return (*column)[k++]; }, units, ln);
    }
  }
  if (!d.bending_ratios.empty()) {
    if (d.bending_ratios.size() != np * 6 ||
        (!d.reference_bending_stiffness.empty() && d.reference_bending_stiffness.size() != np))
      throw Error(ErrorKind::Internal, "write_boundary_map",
                  "laminate stiffnesses do not match the points");
    const std::int64_t ij[6] = {11, 12, 22, 66, 16, 26};
    Dataset stiffness = root.write_vector(
        "stiffness", std::span<const std::int64_t>(ij, 6), "1",
        "index ij of the bending stiffness D_ij (11, 12, 22, 66, 16, 26; 6 = xy)");
    stiffness.make_scale("stiffness");
    std::vector<std::uint64_t> ds = map_dims;
    ds.push_back(6);
    attach(root.write_array("bending_ratios", std::span<const double>(d.bending_ratios), ds, "1",
                            "laminate bending stiffness D_ij / D11 of the point (d11 = 1)"),
           {&stiffness});
    if (!d.reference_bending_stiffness.empty()) {
      std::size_t k = 0;
      point_var(
          "reference_bending_stiffness",
          [&](const P&) { return d.reference_bending_stiffness[k++]; }, "N m",
          "D11 of the point's ply stack: the reference of lambda = 2 q a^3 / D11");
    }
  }
  Dataset found = point_int(
      "found", [](const P& p) -> std::int64_t { return p.found ? 1 : 0; },
      "1 when a boundary was found below the lambda limit");
  const std::int64_t fv[2] = {0, 1};
  found.set_ints_attr("flag_values", std::span<const std::int64_t>(fv, 2));
  found.set_string_attr("flag_meanings", "not_found found");
  point_int(
      "branch",
      [](const P& p) -> std::int64_t { return p.found && p.branch >= 0 ? p.branch + 1 : 0; },
      "branch that goes unstable: the mode number (1 = lowest natural frequency) it started "
      "from; above the number of modes a root of the aerodynamic memory; 0: none");
  point_int(
      "root_failures", [](const P& p) -> std::int64_t { return p.root_failures; },
      "continuation steps accepted without passing the branch-safety checks (0: the certified "
      "method has none)");
  point_int(
      "steps", [](const P& p) -> std::int64_t { return p.steps; },
      "accepted lambdas of the scan (the tracker: accepted continuation steps)");
  Dataset kind = point_int(
      "kind", [](const P& p) -> std::int64_t { return p.found ? static_cast<int>(p.kind) : 0; },
      "what goes unstable: 1 flutter (a complex pair crosses), 2 divergence (a real root "
      "crosses 0), 3 unstable_without_flow (a root grows at lambda = 0); 0 none");
  const std::int64_t kv[4] = {0, 1, 2, 3};
  kind.set_ints_attr("flag_values", std::span<const std::int64_t>(kv, 4));
  kind.set_string_attr("flag_meanings", "none flutter divergence unstable_without_flow");
  Dataset status = point_int(
      "status",
      [](const P& p) -> std::int64_t { return p.failed ? 2 : p.found ? 0 : 1; },
      "0 found, 1 not found below the lambda limit, 2 failed (the reason: point_messages)");
  const std::int64_t sv[3] = {0, 1, 2};
  status.set_ints_attr("flag_values", std::span<const std::int64_t>(sv, 3));
  status.set_string_attr("flag_meanings", "found not_found failed");
  // The certificate (docs/boundary-method.md).
  Dataset method = point_int(
      "certificate_method",
      [](const P& p) -> std::int64_t { return static_cast<int>(p.certificate.method); },
      "how the roots were certified: 1 companion (every root of the polynomial det T by a dense "
      "eigen-solve), 2 argument principle (every root in the region Omega counted); 0 none");
  const std::int64_t mv[3] = {0, 1, 2};
  method.set_ints_attr("flag_values", std::span<const std::int64_t>(mv, 3));
  method.set_string_attr("flag_meanings", "none companion argument_principle");
  point_var(
      "certified_lambda_below", [](const P& p) { return p.found ? p.certificate.lambda_below : kNaN; },
      "1", "lambda just below the onset at which no root grows (every root counted)");
  point_var(
      "certified_lambda_above", [](const P& p) { return p.found ? p.certificate.lambda_above : kNaN; },
      "1", "lambda just above the onset at which a root grows (every root counted)");
  point_int(
      "certified_roots", [](const P& p) -> std::int64_t { return p.certificate.roots_counted; },
      "roots counted at certified_lambda_below: 2n (companion) or those in Omega (both "
      "half-planes)");
  point_int(
      "certified_unstable_roots",
      [](const P& p) -> std::int64_t { return p.certificate.unstable_above; },
      "growing roots (upper half-plane and real) at certified_lambda_above");
  point_var(
      "region_sigma", [](const P& p) { return p.found ? p.certificate.sigma : kNaN; }, "1",
      "Omega = {Re p > -region_sigma, |p + region_sigma| < region_radius} (argument principle; 0 "
      "for the companion: every root)");
  point_var(
      "region_radius", [](const P& p) { return p.found ? p.certificate.radius : kNaN; }, "1",
      "the growth bound: no root with Re p > -region_sigma outside |p + region_sigma| = it");
  point_int(
      "certified_samples", [](const P& p) -> std::int64_t { return p.certificate.samples; },
      "lambdas at which every root was certified (the scan, the refinement, the certificate)");
  bool checked = false;
  for (const P& p : d.points) checked = checked || p.check_modes > 0;
  if (checked) {
    point_var(
        "check_lambda_crit", [](const P& p) { return p.check_lambda_crit; }, "1",
        "--check-modes: lambda_crit with more streamwise modes (NaN: not found)");
    point_int(
        "check_modes", [](const P& p) -> std::int64_t { return p.check_modes; },
        "--check-modes: the number of modes of check_lambda_crit");
  }
  if (!d.flight.row.empty()) write_flight(root, d.flight, np, [&](const Dataset& ds) { attach(ds, {}); });
  // Reasons of failed points and notes, as JSON (one entry per point that has any).
  {
    Json list = Json::array();
    for (std::uint64_t i = 0; i < np; ++i) {
      const P& p = d.points[i];
      if (p.reason.empty() && p.notes.empty()) continue;
      list.push_back({{"point", i},
                      {"status", p.failed ? "failed" : p.found ? "found" : "not_found"},
                      {"reason", p.reason},
                      {"notes", p.notes}});
    }
    const std::string json = taifun::json_text(list, 2);
    root.write_text("point_messages", json,
                    "JSON list of {point (row-major index), status, reason, notes} for the points "
                    "with a reason (failed) or notes");
  }

  // Flutter mode [..., mode].
  {
    Dims dm = map_dims;
    dm.push_back(nm);
    std::vector<double> re(np * nm, kNaN), im(np * nm, kNaN);
    for (std::uint64_t i = 0; i < np; ++i) {
      const P& p = d.points[i];
      if (!p.found) continue;
      for (std::uint64_t k = 0; k < nm && k < static_cast<std::uint64_t>(p.mode.size()); ++k) {
        re[i * nm + k] = p.mode(static_cast<Eigen::Index>(k)).real();
        im[i * nm + k] = p.mode(static_cast<Eigen::Index>(k)).imag();
      }
    }
    attach(root.write_array("mode_real", std::span<const double>(re), dm, "1",
                            "flutter mode: real part of modal amplitude k (largest component "
                            "1; NaN: not found)"),
           {&mode});
    attach(root.write_array("mode_imag", std::span<const double>(im), dm, "1",
                            "flutter mode: imaginary part of modal amplitude k"),
           {&mode});
  }

  // Root locus [..., lambda, locus_branch].
  if (nl > 0) {
    std::uint64_t nb = 0;
    for (const P& p : d.points)
      for (const auto& row : p.locus.p) nb = std::max<std::uint64_t>(nb, row.size());
    Dataset lam = root.write_vector("lambda", std::span<const double>(d.locus_lambda), "1",
                                    "dynamic pressure lambda of the root locus");
    lam.make_scale("lambda");
    std::vector<std::int64_t> bi(nb);
    for (std::uint64_t b = 0; b < nb; ++b) bi[b] = static_cast<std::int64_t>(b + 1);
    Dataset br = root.write_vector(
        "locus_branch", std::span<const std::int64_t>(bi), "1",
        "branch of the root locus: the mode number it started from (above the number of "
        "modes: roots of the aerodynamic memory, in the order found)");
    br.make_scale("locus_branch");
    Dims dl = map_dims;
    dl.push_back(nl);
    dl.push_back(nb);
    std::vector<double> g(np * nl * nb, kNaN), f(np * nl * nb, kNaN);
    for (std::uint64_t i = 0; i < np; ++i) {
      const stability::RootLocus& L = d.points[i].locus;
      // The tool asks for the same lambdas at every point; match them (a point whose tracking
      // stopped early has fewer rows: NaN beyond).
      for (std::uint64_t l = 0; l < nl && l < L.lambda.size(); ++l)
        for (std::uint64_t b = 0; b < nb && b < L.p[l].size(); ++b) {
          g[(i * nl + l) * nb + b] = L.p[l][b].real();
          f[(i * nl + l) * nb + b] = L.p[l][b].imag();
        }
    }
    attach(root.write_array("growth", std::span<const double>(g), dl, "1",
                            "growth rate Re p of every branch on the lambda grid (per unit tau; "
                            "positive: unstable)"),
           {&lam, &br});
    attach(root.write_array("branch_omega", std::span<const double>(f), dl, "1",
                            "frequency Im p of every branch on the lambda grid (rad per unit "
                            "tau)"),
           {&lam, &br});
  }

  // Mode shape [..., y, x] or [..., x].
  if (shape) {
    Dataset yv;
    if (!d.two_d) {
      yv = root.write_vector("y", std::span<const double>(d.y), "1",
                             "spanwise position eta = y/b of the grid rows");
      yv.make_scale("y");
    }
    Dataset xv = root.write_vector("x", std::span<const double>(d.x), "1",
                                   "streamwise position xi = x/a of the grid columns");
    xv.make_scale("x");
    if (d.edge_a_m > 0) {
      detail::write_metre_axis(root, "x_m", d.x, d.edge_a_m,
                               "streamwise position x = xi a of the mode-shape grid", xv);
      if (!d.two_d && d.edge_b_m > 0)
        detail::write_metre_axis(root, "y_m", d.y, d.edge_b_m,
                                 "spanwise position y = eta b of the mode-shape grid", yv);
    }
    Dims ds = map_dims;
    if (!d.two_d) ds.push_back(ny);
    ds.push_back(nx);
    std::vector<double> a(np * ny * nx, kNaN), ph(np * ny * nx, kNaN);
    for (std::uint64_t i = 0; i < np; ++i) {
      if (!d.points[i].found) continue;
      for (std::uint64_t q = 0; q < ny * nx && q < d.shape_abs[i].size(); ++q) {
        a[i * ny * nx + q] = d.shape_abs[i][q];
        ph[i * ny * nx + q] = d.shape_phase[i][q];
      }
    }
    std::vector<const Dataset*> tail;
    if (!d.two_d) tail.push_back(&yv);
    tail.push_back(&xv);
    attach(root.write_array("mode_shape_abs", std::span<const double>(a), ds, "1",
                            "flutter mode deflection |W(xi, eta)| = |sum_k x_k X_m(xi) Y_n(eta)| "
                            "(modal amplitudes as mode_real/mode_imag; NaN: not found)"),
           tail);
    Dataset p = root.write_array("mode_shape_phase", std::span<const double>(ph), ds, "rad",
                                 "flutter mode deflection phase arg W(xi, eta) in (-pi, pi]");
    attach(p, tail);
  }
}

BoundaryMapData read_boundary_map(const File& f) {
  const std::string file = f.file_name();
  const std::string kind = f.has_attr("taifun_file_kind") ? f.string_attr("taifun_file_kind") : "";
  if (kind != "boundary")
    throw Error(ErrorKind::Io, file,
                kind.empty() ? std::string("not a TAIFUN file (no taifun_file_kind)")
                             : fmt::format("not a boundary file (taifun_file_kind = '{}')", kind));
  if (!f.has_attr("map_dimensions"))
    throw Error(ErrorKind::Io, file, "no map_dimensions attribute");
  BoundaryMapData d;
  d.aerodynamics = f.has_attr("aerodynamics") ? f.string_attr("aerodynamics") : "";
  d.edges = f.has_attr("edges") ? f.string_attr("edges") : "";
  std::vector<std::string> names;
  {
    const std::string s = f.string_attr("map_dimensions");
    std::size_t a = 0;
    while (a < s.size()) {
      std::size_t b = s.find(' ', a);
      if (b == std::string::npos) b = s.size();
      if (b > a) names.push_back(s.substr(a, b - a));
      a = b + 1;
    }
  }
  if (names.empty()) throw Error(ErrorKind::Io, file, "map_dimensions is empty");
  // The shape of every variable against its dimensions (io/detail/layout_check.hpp) before reading.
  std::vector<std::string> keep;  // storage of the names VariableDims points into
  std::vector<VariableDims> layout;
  auto with = [&](std::vector<const char*> tail) {
    std::vector<const char*> v;
    for (const std::string& n : names) v.push_back(n.c_str());
    v.insert(v.end(), tail.begin(), tail.end());
    return v;
  };
  for (const std::string& n : names) layout.push_back({n.c_str(), {n.c_str()}});
  for (const char* c : {"mode", "lambda", "locus_branch", "x", "y"}) layout.push_back({c, {c}});
  layout.push_back({"mode_m", {"mode"}});
  layout.push_back({"mode_n", {"mode"}});
  // Version 1 called the critical root's angular frequency `frequency`.
  const std::int64_t version =
      f.has_attr("taifun_schema_version") ? f.int_attr("taifun_schema_version") : 0;
  if (version < 1 || version > kBoundarySchemaVersion)
    throw Error(ErrorKind::Io, file,
                fmt::format("boundary file layout version {} (this program reads 1 to {})", version,
                            kBoundarySchemaVersion));
  const char* omega_name = version >= 2 ? "omega" : "frequency";
  for (const char* v : {"lambda_crit", omega_name, "root_real", "root_imag", "found", "branch",
                        "root_failures", "steps", "kind", "status", "certificate_method",
                        "certified_lambda_below", "certified_lambda_above", "certified_roots",
                        "certified_unstable_roots", "region_sigma", "region_radius",
                        "certified_samples", "check_lambda_crit", "check_modes", "mach"})
    layout.push_back({v, with({})});
  layout.push_back({"mode_real", with({"mode"})});
  layout.push_back({"mode_imag", with({"mode"})});
  layout.push_back({"growth", with({"lambda", "locus_branch"})});
  layout.push_back({"branch_omega", with({"lambda", "locus_branch"})});
  layout.push_back({"branch_frequency", with({"lambda", "locus_branch"})});
  const bool has_y = f.exists("y");
  layout.push_back({"mode_shape_abs", has_y ? with({"y", "x"}) : with({"x"})});
  layout.push_back({"mode_shape_phase", has_y ? with({"y", "x"}) : with({"x"})});
  for (const char* v : {"lambda_crit", omega_name, "found", "branch", "mode", "mode_real",
                        "mode_imag", "mode_m", "mode_n"})
    if (!f.exists(v))
      throw Error(ErrorKind::Io, file + ":/" + v,
                  fmt::format("missing in the boundary file (layout version {})", version));
  for (const std::string& n : names)
    if (!f.exists(n)) throw Error(ErrorKind::Io, file + ":/" + n, "missing in the boundary file");
  check_dimensions(f, layout);

  for (const std::string& n : names) {
    BoundaryAxis a;
    a.name = n;
    const Dataset c = f.open_dataset(n);
    a.identifier = c.has_attr("taifun_identifier") ? c.string_attr("taifun_identifier") : n;
    a.values = c.read_doubles();
    d.axes.push_back(std::move(a));
  }
  for (std::int64_t v : f.open_dataset("mode_m").read_ints())
    d.mode_m.push_back(static_cast<int>(v));
  for (std::int64_t v : f.open_dataset("mode_n").read_ints())
    d.mode_n.push_back(static_cast<int>(v));
  const std::uint64_t np = product(d.axes), nm = d.mode_m.size();
  auto doubles = [&](const char* n) { return f.open_dataset(n).read_doubles(); };
  auto ints = [&](const char* n) { return f.open_dataset(n).read_ints(); };
  const auto lc = doubles("lambda_crit"), fr = doubles(omega_name), re = doubles("mode_real"),
             im = doubles("mode_imag");
  const auto fo = ints("found"), br = ints("branch");
  const auto rr = f.exists("root_real") ? doubles("root_real") : std::vector<double>(np, kNaN);
  const auto ri = f.exists("root_imag") ? doubles("root_imag") : std::vector<double>(np, kNaN);
  const auto rf =
      f.exists("root_failures") ? ints("root_failures") : std::vector<std::int64_t>(np, 0);
  const auto st = f.exists("steps") ? ints("steps") : std::vector<std::int64_t>(np, 0);
  // Written since the certified onset (older files: kind from found, status from found).
  auto ints_or = [&](const char* n, std::int64_t v) {
    return f.exists(n) ? ints(n) : std::vector<std::int64_t>(np, v);
  };
  auto doubles_or = [&](const char* n) {
    return f.exists(n) ? doubles(n) : std::vector<double>(np, kNaN);
  };
  const auto kd = ints_or("kind", -1), sd = ints_or("status", -1), cm = ints_or("certificate_method", 0);
  const auto cr = ints_or("certified_roots", 0), cu = ints_or("certified_unstable_roots", 0);
  const auto cs = ints_or("certified_samples", 0);
  const auto lb = doubles_or("certified_lambda_below"), la = doubles_or("certified_lambda_above");
  const auto rs = doubles_or("region_sigma"), rr2 = doubles_or("region_radius");
  const auto ck = doubles_or("check_lambda_crit");
  const auto cn = ints_or("check_modes", 0);
  std::size_t mach_axis = names.size();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == "mach_number") mach_axis = k;
  const std::vector<double> flight_mach =  // along a trajectory: the rows' Mach numbers
      mach_axis == names.size() && f.exists("mach") ? doubles("mach") : std::vector<double>{};
  if (f.exists("lambda")) d.locus_lambda = doubles("lambda");
  const std::uint64_t nl = d.locus_lambda.size();
  std::vector<double> g, bf;
  std::uint64_t nb = 0;
  const char* branch_omega = version >= 2 ? "branch_omega" : "branch_frequency";
  if (nl > 0 && f.exists("growth") && f.exists(branch_omega)) {
    g = doubles("growth");
    bf = doubles(branch_omega);
    nb = np * nl > 0 ? g.size() / (np * nl) : 0;  // an empty axis: no points
  }
  d.points.resize(np);
  for (std::uint64_t i = 0; i < np; ++i) {
    stability::BoundaryPoint& p = d.points[i];
    p.found = fo[i] != 0;
    p.lambda_crit = p.found ? lc[i] : 0.0;
    p.frequency = p.found ? fr[i] : 0.0;
    p.branch = p.found ? static_cast<int>(br[i]) - 1 : -1;
    p.root = {rr[i], ri[i]};
    p.root_failures = static_cast<int>(rf[i]);
    p.steps = static_cast<int>(st[i]);
    p.kind = kd[i] >= 0 && kd[i] <= 3 ? static_cast<stability::InstabilityKind>(kd[i])
             : p.found               ? stability::InstabilityKind::Flutter
                                     : stability::InstabilityKind::None;
    p.failed = sd[i] == 2;
    p.certificate.method = cm[i] >= 0 && cm[i] <= 2
                               ? static_cast<stability::CertificateMethod>(cm[i])
                               : stability::CertificateMethod::None;
    p.certificate.roots_counted = static_cast<int>(cr[i]);
    p.certificate.unstable_above = static_cast<int>(cu[i]);
    p.certificate.samples = static_cast<int>(cs[i]);
    p.certificate.lambda_below = lb[i];
    p.certificate.lambda_above = la[i];
    p.certificate.sigma = rs[i];
    p.certificate.radius = rr2[i];
    p.check_lambda_crit = ck[i];
    p.check_modes = static_cast<int>(cn[i]);
    if (mach_axis < names.size()) {
      std::uint64_t stride = 1;
      for (std::size_t k = names.size(); k-- > mach_axis + 1;) stride *= d.axes[k].values.size();
      p.mach = d.axes[mach_axis].values[(i / stride) % d.axes[mach_axis].values.size()];
    } else {
      p.mach = i < flight_mach.size() ? flight_mach[i] : kNaN;
    }
    if (p.found) {
      p.mode.resize(static_cast<Eigen::Index>(nm));
      for (std::uint64_t k = 0; k < nm; ++k)
        p.mode(static_cast<Eigen::Index>(k)) = {re[i * nm + k], im[i * nm + k]};
    }
    for (std::uint64_t l = 0; l < nl && nb > 0; ++l) {
      // Every branch column (NaN where a branch has no root at this lambda), trailing NaN
      // columns dropped (a point with fewer branches).
      std::vector<std::complex<double>> row;
      for (std::uint64_t b = 0; b < nb; ++b)
        row.emplace_back(g[(i * nl + l) * nb + b], bf[(i * nl + l) * nb + b]);
      while (!row.empty() && std::isnan(row.back().real())) row.pop_back();
      p.locus.lambda.push_back(d.locus_lambda[l]);
      p.locus.p.push_back(std::move(row));
    }
  }
  if (f.exists("x") && f.exists("mode_shape_abs")) {
    d.x = doubles("x");
    d.two_d = !has_y;
    d.y = has_y ? doubles("y") : std::vector<double>{0.5};
    const auto a = doubles("mode_shape_abs"), ph = doubles("mode_shape_phase");
    const std::uint64_t n = d.x.size() * d.y.size();
    for (std::uint64_t i = 0; i < np; ++i) {
      d.shape_abs.emplace_back(a.begin() + static_cast<std::ptrdiff_t>(i * n),
                               a.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
      d.shape_phase.emplace_back(ph.begin() + static_cast<std::ptrdiff_t>(i * n),
                                 ph.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
    }
  }
  return d;
}

}  // namespace taifun::io
