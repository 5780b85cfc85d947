#include "jobs/boundary_job.hpp"

#include <fmt/format.h>

#include <limits>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/limits.hpp"
#include "input/config.hpp"
#include "modes/limits.hpp"
#include "cache/policy.hpp"
#include "run/simulation.hpp"
#include "io/boundary_file.hpp"
#include "io/history.hpp"
#include "h5/output.hpp"
#include "study/grid.hpp"
#include "surface/surface.hpp"
#include "taifun/version.hpp"

namespace taifun::study {

namespace {

namespace st = stability;

// The points of the boundary: a grid's cases, or the case at each Mach number of a list.
struct Points {
  std::vector<Axis> axes;  // empty for a Mach list
  std::vector<input::Configuration> cases;
  std::vector<double> mach;
  std::vector<std::string> text;  // "Mach number = 1.2, Aspect ratio = 1" or "M = 1.2"
  std::size_t size() const { return cases.size(); }
};

// --format, else the extension of -o ('-' and no extension: CSV). True for HDF5.
bool hdf5_output(const BoundaryRequest& q) {
  if (!q.format.empty()) {
    if (q.format != "h5" && q.format != "csv")
      throw Error(ErrorKind::Usage, "--format",
                  fmt::format("must be h5 or csv (got '{}')", q.format));
    return q.format == "h5";
  }
  if (q.output == "-") return false;
  std::string ext = std::filesystem::path(q.output).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".h5" || ext == ".hdf5" || ext == ".nc") return true;
  if (!ext.empty() && ext != ".csv")
    throw Error(ErrorKind::Usage, "-o " + q.output,
                fmt::format("unknown extension '{}' (.csv for CSV; .h5, .hdf5 or .nc for HDF5; "
                            "or --format h5|csv)",
                            ext));
  return false;
}

// --mode-grid NX[,NY] -> (NX, NY); (0, 0) when not given.
std::pair<int, int> mode_grid(const std::string& text, bool h5) {
  if (text.empty()) return {0, 0};
  int nx = 0, ny = 0;
  char comma = 0;
  std::istringstream ms(text);
  if (!(ms >> nx) || nx < 2) nx = -1;
  if (nx > 0 && !ms.eof() && (!(ms >> comma >> ny) || comma != ',' || ny < 2)) nx = -1;
  if (nx > 0 && !ms.eof()) nx = -1;
  if (nx > 0 && ny == 0) ny = nx;
  if (nx < 0 || nx > 10000 || ny > 10000)
    throw Error(ErrorKind::Usage, "--mode-grid",
                fmt::format("need NX or NX,NY with 2 <= NX, NY <= 10000 (got '{}')", text));
  if (!h5)
    throw Error(ErrorKind::Usage, "--mode-grid",
                "the mode shape goes into the HDF5 file: use -o FILE.h5");
  return {nx, ny};
}

// The Mach numbers of a list: --mach or a range --from/--to/--points; else the case's own.
std::vector<double> mach_list(const BoundaryRequest& q, const input::Configuration& c) {
  std::vector<double> machs = q.machs;
  double from = q.from, to = q.to;
  const int n = q.points > 0 ? q.points : 21;
  if (from > 0 || to > 0) {
    if (!(to > from) || n < 2)
      throw Error(ErrorKind::Usage, "--from/--to/--points",
                  fmt::format("need from < to and points >= 2 (got {}, {}, {})", from, to, n));
    if (static_cast<std::size_t>(n) > kMaxGridPoints)
      throw Error(ErrorKind::Usage, "--points",
                  fmt::format("at most {} Mach numbers (got {})", kMaxGridPoints, n));
    for (int i = 0; i < n; ++i) machs.push_back(from + (to - from) * i / (n - 1));
  }
  if (q.grids.empty() && machs.empty()) machs.push_back(c.aero.flow.mach);
  return machs;
}

// --locus FROM:TO:N -> the lambda grid of the root locus (empty when not given).
std::vector<double> locus_grid(const BoundaryRequest& q, bool h5) {
  // CSV output keeps the locus in its own file; the HDF5 file holds it.
  if (q.locus_range.empty() ? !q.locus_output.empty() : (!h5 && q.locus_output.empty()))
    throw Error(ErrorKind::Usage, "--locus",
                "--locus and --locus-output go together (with CSV output)");
  std::vector<double> grid;
  if (q.locus_range.empty()) return grid;
  double a = 0, b = 0;
  int nl = 0;
  char c1 = 0, c2 = 0;
  std::istringstream ls(q.locus_range);
  if (!(ls >> a >> c1 >> b >> c2 >> nl) || c1 != ':' || c2 != ':' || !ls.eof() || !(a > 0) ||
      !(b > a) || nl < 2)
    throw Error(
        ErrorKind::Usage, "--locus",
        fmt::format("need FROM:TO:N with 0 < FROM < TO and N >= 2 (got '{}')", q.locus_range));
  // Every lambda of the locus is a p-method solve and a row of roots in the file: bounded like
  // a grid's points, and by the memory rule (all roots of every row are kept until written).
  if (static_cast<std::size_t>(nl) > kMaxLocusPoints)
    throw Error(ErrorKind::Usage, "--locus",
                fmt::format("at most {} lambda values (got N = {})", kMaxLocusPoints, nl));
  const double per_row = 2.0 * modes::kMaxStreamwiseModes * modes::kMaxSpanwiseModes * 32;
  const double limit = process_limits().max_memory_bytes;
  if (nl * per_row > limit)
    throw Error(ErrorKind::Usage, "--locus",
                fmt::format("{} lambda values may keep up to {} of roots (limit {}, --max-memory)",
                            nl, format_bytes(nl * per_row), format_bytes(limit)));
  grid.reserve(static_cast<std::size_t>(nl));
  for (int i = 0; i < nl; ++i) grid.push_back(a + (b - a) * i / (nl - 1));
  if (!q.locus_output.empty()) io::refuse_output_overwriting_input(q.locus_output, {q.case_file});
  return grid;
}

// A grid's cases are built from the input file with the point's lines applied after the --set
// lines (exactly as --set: every input rule holds, errors name the point), all before any
// work; a Mach list is the case at each Mach number.
Points build_points(const BoundaryRequest& q, const input::LoadedCase& loaded,
                    const std::vector<double>& machs) {
  Points pts;
  if (q.grids.empty()) {
    for (double m : machs) {
      pts.cases.push_back(loaded.config);
      pts.mach.push_back(m);
      pts.text.push_back(fmt::format("M = {:.6g}", m));
    }
    return pts;
  }
  pts.axes = parse_axes(q.grids, "--grid");
  refuse_sets_on_axes(q.load.sets, pts.axes, "--grid");
  refuse_missing_indices(pts.axes, loaded.provenance.parameters, "--grid");
  const std::size_t np = point_count(pts.axes);
  Log silent("taifun-boundary", false);
  for (std::size_t i = 0; i < np; ++i) {
    const std::vector<std::string> lines = point_set_lines(pts.axes, i);
    std::string text;
    for (const std::string& l : lines) text += (text.empty() ? "" : ", ") + l;
    try {
      pts.cases.push_back(
          input::load_case_text(loaded.provenance.raw, q.case_file, with_point_lines(q.load, lines),
                                silent)
              .config);
    } catch (const Error& e) {
      throw point_error(e, pts.axes, fmt::format("--grid point '{}'", text));
    }
    pts.mach.push_back(pts.cases.back().aero.flow.mach);
    pts.text.push_back(text);
  }
  return pts;
}

// "M = 1.2, M = 1.3" (at most `limit` points, then "and N more").
std::string point_list(const Points& pts, const std::vector<std::size_t>& idx,
                       std::size_t limit = 6) {
  std::string s;
  for (std::size_t k = 0; k < idx.size() && k < limit; ++k)
    s += (k ? "; " : "") + pts.text[idx[k]];
  if (idx.size() > limit) s += fmt::format("; and {} more", idx.size() - limit);
  return s;
}

// Each point's line, then every warning once per run with the points it concerns.
void log_points(const Points& pts, const std::vector<st::BoundaryPoint>& curve,
                const st::BoundaryOptions& bo, Log& log) {
  std::vector<std::size_t> without_flow, high_mode, moved;
  std::map<std::string, std::vector<std::size_t>> notes;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const st::BoundaryPoint& b = curve[i];
    if (b.failed) {
      log.error(fmt::format("{}: not computed: {}", pts.text[i], b.reason));
      continue;
    }
    for (const std::string& n : b.notes)
      if (b.kind != st::InstabilityKind::UnstableWithoutFlow) notes[n].push_back(i);
    if (b.kind == st::InstabilityKind::UnstableWithoutFlow) without_flow.push_back(i);
    // One of the two highest modes kept (of four or more) goes unstable: the onset may move
    // with the mode count (weak single-mode flutter of a high mode).
    if (b.found && b.modes >= 4 && b.branch >= b.modes - 2 && b.branch < b.modes)
      high_mode.push_back(i);
    if (b.found && b.check_modes > 0 &&
        !(std::abs(b.check_lambda_crit - b.lambda_crit) <= 0.01 * b.lambda_crit))
      moved.push_back(i);
    log.info(fmt::format(
        "{}: lambda_crit = {}{}", pts.text[i],
        b.found ? fmt::format("{:.6g}", b.lambda_crit)
                : fmt::format("none below {}", bo.lambda_limit),
        b.found ? fmt::format(" ({}, branch {})", st::to_string(b.kind), b.branch + 1) : ""));
  }
  if (!without_flow.empty()) {
    std::string why;
    for (std::size_t i : without_flow)
      if (!curve[i].notes.empty()) why = "; " + curve[i].notes.front();
    log.warning(fmt::format(
        "lambda_crit = 0 at {}: the flat panel is unstable without flow (kind "
        "unstable_without_flow{}); this linear analysis about the flat state does not describe "
        "the buckled panel (map it by time marching: taifun-map)",
        point_list(pts, without_flow), why));
  }
  for (const auto& [text, idx] : notes) log.warning(fmt::format("{}: {}", point_list(pts, idx), text));
  if (!high_mode.empty()) {
    std::string which;
    for (std::size_t k = 0; k < high_mode.size() && k < 6; ++k) {
      const st::BoundaryPoint& b = curve[high_mode[k]];
      which += fmt::format("{}{} (mode {} of {})", k ? "; " : "", pts.text[high_mode[k]],
                           b.branch + 1, b.modes);
    }
    if (high_mode.size() > 6) which += fmt::format("; and {} more", high_mode.size() - 6);
    log.warning(fmt::format(
        "the critical branch is one of the two highest modes kept at {}: the onset may move "
        "with more modes (--check-modes N computes every point again with N more streamwise "
        "modes, at about the cost of the run itself)",
        which));
  }
  if (!moved.empty()) {
    std::string which;
    for (std::size_t k = 0; k < moved.size() && k < 6; ++k) {
      const st::BoundaryPoint& b = curve[moved[k]];
      which += fmt::format("{}{}: {:.6g} with {} modes, {:.6g} with {}", k ? "; " : "",
                           pts.text[moved[k]], b.lambda_crit, b.modes, b.check_lambda_crit,
                           b.check_modes);
    }
    if (moved.size() > 6) which += fmt::format("; and {} more", moved.size() - 6);
    log.warning(fmt::format("the onset moves by more than 1 % with more modes: {}", which));
  }
}

// Axis columns of a grid's CSV rows ("" for a Mach list: the columns of a plain boundary).
std::string axis_cells(const Points& pts, std::size_t i) {
  std::string s;
  if (pts.axes.empty()) return s;
  const auto idx = point_index(pts.axes, i);
  for (std::size_t k = 0; k < pts.axes.size(); ++k)
    s += fmt::format("{:.10g},", pts.axes[k].values[idx[k]]);
  return s;
}

std::string axis_header(const Points& pts) {
  std::string h;
  for (const auto& a : pts.axes) h += a.name + ",";
  return h;
}

// The root locus CSV (mach,lambda,branch,growth,omega per branch and lambda).
std::string locus_csv(const Points& pts, const std::vector<st::BoundaryPoint>& curve) {
  std::ostringstream loc;
  loc << axis_header(pts) << "mach,lambda,branch,growth,omega\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const st::RootLocus& locus = curve[i].locus;
    for (std::size_t l = 0; l < locus.lambda.size(); ++l)
      for (std::size_t k = 0; k < locus.p[l].size(); ++k)
        if (!std::isnan(locus.p[l][k].real()))
          loc << axis_cells(pts, i)
            << fmt::format("{:.10g},{:.10g},{},{:.8g},{:.8g}\n", pts.mach[i], locus.lambda[l],
                           k + 1, locus.p[l][k].real(), locus.p[l][k].imag());
  }
  return loc.str();
}

// The boundary CSV: provenance comments, then one row per point.
std::string boundary_csv(const BoundaryRequest& q, const input::Configuration& c, const Points& pts,
                         const std::vector<st::BoundaryPoint>& curve) {
  int nmodes = 0;  // the most of any point (a grid over Number of modes: NaN beyond)
  for (const auto& ci : pts.cases) nmodes = std::max(nmodes, ci.total_modes());
  std::ostringstream csv;
  csv << "# taifun-boundary " << kVersion << " (" << kGitCommit << "):";
  for (int i = 0; i < q.argc; ++i) csv << ' ' << q.argv[i];
  csv << fmt::format("\n# {} aerodynamics, {} edges, aspect ratio {}, {} modes, mu = {}\n",
                     aero::to_string(c.aero.kind), modes::to_string(c.plate.edges),
                     c.plate.aspect_ratio, c.total_modes(), c.aero.flow.mu);
  // branch: the natural mode (1 = lowest frequency) whose root crosses into instability; kind:
  // flutter, divergence, unstable_without_flow or none; status: found, not_found (below the
  // limit) or failed (reason: why); certified_roots: the roots counted just below the onset.
  const bool checked = q.options.check_modes > 0;
  // A dimensioned case: the onset in SI beside lambda_crit and omega (each point's scales).
  const bool si = std::all_of(pts.cases.begin(), pts.cases.end(),
                              [](const auto& ci) { return ci.si.available; });
  csv << axis_header(pts) << "mach,lambda_crit,omega";
  if (si) csv << ",q_crit_pa,velocity_crit_m_s,frequency_hz";
  csv << ",root_failures,branch,kind,status,certified_roots";
  if (checked) csv << ",check_lambda_crit,check_modes";
  if (q.with_mode)
    for (int k = 1; k <= nmodes; ++k) csv << ",mode_real_" << k << ",mode_imag_" << k;
  csv << ",reason\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const st::BoundaryPoint& b = curve[i];
    const char* status = b.failed ? "failed" : b.found ? "found" : "not_found";
    csv << axis_cells(pts, i)
        << fmt::format("{:.10g},{},{}", pts.mach[i],
                       b.found ? fmt::format("{:.8g}", b.lambda_crit) : "nan",
                       b.found ? fmt::format("{:.8g}", b.frequency) : "nan");
    if (si) {
      const input::PhysicalScales& s = pts.cases[i].si;
      csv << (b.found ? fmt::format(",{:.10g},{:.10g},{:.10g}", s.dynamic_pressure(b.lambda_crit),
                                    s.flow_speed(b.lambda_crit), s.hertz(b.frequency))
                      : std::string(",nan,nan,nan"));
    }
    csv << fmt::format(",{},{},{},{},{}", b.root_failures,
                       b.found && b.branch >= 0 ? std::to_string(b.branch + 1) : "nan",
                       b.found ? st::to_string(b.kind) : "none", status,
                       b.certificate.roots_counted);
    if (checked)
      csv << fmt::format(",{},{}",
                         std::isnan(b.check_lambda_crit) ? "nan"
                                                         : fmt::format("{:.8g}", b.check_lambda_crit),
                         b.check_modes);
    if (q.with_mode)
      for (int k = 0; k < nmodes; ++k) {
        const bool has = b.found && k < b.mode.size();
        csv << ',' << (has ? fmt::format("{:.8g}", b.mode(k).real()) : "nan") << ','
            << (has ? fmt::format("{:.8g}", b.mode(k).imag()) : "nan");
      }
    // The reason of a failed point, or the notes, quoted (RFC 4180: "" for a quote).
    std::string why = b.reason;
    for (const std::string& n : b.notes) why += (why.empty() ? "" : "; ") + n;
    std::string quoted;
    for (char ch : why) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    csv << ",\"" << quoted << "\"\n";
  }
  return csv.str();
}

// |w| and phase of each point's flutter mode on the mode grid (NX x NY plate points).
void add_mode_shapes(io::BoundaryMapData& d, const Points& pts,
                     const std::vector<st::BoundaryPoint>& curve, int mode_nx, int mode_ny) {
  d.two_d = std::all_of(pts.cases.begin(), pts.cases.end(),
                        [](const auto& ci) { return ci.plate.aspect_ratio == 0.0; });
  const int ny = d.two_d ? 1 : mode_ny;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const surface::ModeShape s =
        surface::flutter_mode_shape(pts.cases[i].plate.basis(), curve[i].mode, mode_nx, ny);
    if (i == 0 || s.y.size() > d.y.size()) {
      d.x = s.x;
      d.y = s.y;
    }
    std::vector<double> a, ph;
    // A 2-D point of a map that also has plates: its line repeated over eta (Y = 1).
    const std::size_t rows = static_cast<std::size_t>(ny), cols = s.x.size();
    for (std::size_t j = 0; j < rows; ++j)
      for (std::size_t k = 0; k < cols; ++k) {
        const std::complex<double> w = s.w[(s.y.size() == 1 ? 0 : j) * cols + k];
        a.push_back(std::abs(w));
        ph.push_back(std::arg(w));
      }
    d.shape_abs.push_back(std::move(a));
    d.shape_phase.push_back(std::move(ph));
  }
  if (!d.two_d && d.y.size() != static_cast<std::size_t>(ny)) d.y = surface::grid(ny);
}

// ---- Along a trajectory (--along-trajectory): one point per row of the table, at the row's own
// Mach number and mass ratio mu, and the flutter margin q_crit / q_flight at each row.

// The rows of the trajectory as boundary points, with the flight at each.
struct Flight {
  std::string file;
  bool seconds = false;  // a dimensional table: time in s
  double start = 0;      // the first time as written
  double seconds_per_tau = 0;
  std::vector<double> time, tau, mach, lambda, mu, altitude, density;
  std::vector<int> line;
  std::vector<std::string> reason;  // a row not computed: why ("" computed)
  // q [Pa] = lambda d_eff / (2 a^3), with d_eff = D / (Trajectory a3/D factor), when the
  // panel's SI data are known (0: lambda only).
  double d_eff = 0, edge_a = 0;
  bool mu_from_rows = false;  // each row's mu = rho a / m (a table with densities)
  bool has_density = false;   // rho known at every row (for the speeds)
  std::string rule;           // how the rows were read, for the log and the files
};

// The case's trajectory rows (every row, by the case's reading rules) and the flight at each.
Flight read_flight(const BoundaryRequest& q, const input::LoadedCase& loaded, Log& log) {
  const input::Configuration& c = loaded.config;
  if (!c.trajectory.enabled)
    throw Error(ErrorKind::Usage, "--along-trajectory",
                "the case has Compute trajectory = .false. (give the table: --along-trajectory "
                "TABLE, read by the case's Trajectory units, Trajectory pressure and 1st line of "
                "data)");
  integrate::TrajectoryRows rows = integrate::load_trajectory_rows(c, q.case_file);
  const trajectory::Trajectory& t = rows.table;
  Flight f;
  f.file = t.file;
  f.seconds = t.seconds_per_tau > 0;
  f.seconds_per_tau = t.seconds_per_tau;
  f.start = t.start;
  f.time = f.seconds ? t.time_s : t.tau;
  if (!f.seconds)
    for (double& x : f.time) x += t.start;  // as written
  f.tau = t.tau;
  f.mach = t.mach;
  f.lambda = t.lambda;
  f.line = t.line;
  f.reason = rows.reasons;
  f.altitude = t.altitude;
  f.mu_from_rows = !t.mu.empty();
  const trajectory::Scaling& s = rows.scaling;
  if (s.dimensional) {
    f.d_eff = s.bending_stiffness / s.a3_over_d_factor;
    f.edge_a = s.edge_a;
  } else if (c.si.available) {
    f.d_eff = c.si.bending_stiffness / s.a3_over_d_factor;
    f.edge_a = c.si.edge_a;
  }
  const double m = s.dimensional ? s.mass_per_area : c.si.mass_per_area;
  for (std::size_t i = 0; i < t.tau.size(); ++i) {
    f.mu.push_back(f.mu_from_rows ? t.mu[i] : c.aero.flow.mu);
    // rho: the row's (altitude or atmosphere rows), else the case's flight condition, else
    // from mu = rho a / m where a and m are known.
    f.density.push_back(!t.density.empty()  ? t.density[i]
                        : c.si.available    ? c.si.fluid_density
                        : m > 0 && f.edge_a > 0 ? f.mu.back() * m / f.edge_a
                                            : 0.0);
  }
  f.has_density = f.d_eff > 0 && !f.density.empty() && f.density.front() != 0;
  f.rule = !c.trajectory.dimensional ? "tau, M, lambda (Trajectory units = 'nondimensional')"
           : c.trajectory.altitude
               ? "t [s], M, Z [m]: rho, p and c from the 1976 standard atmosphere, q = rho (M "
                 "c)^2 / 2 (Trajectory pressure = 'altitude')"
           : c.trajectory.atmosphere
               ? "t [s], M, rho [kg/m^3], p [Pa], lambda = kappa M^2 p a^3 / D (Trajectory "
                 "pressure = 'atmosphere')"
           : c.trajectory.static_pressure
               ? "t [s], M, p [Pa] static, lambda = kappa M^2 p a^3 / D (Trajectory pressure = "
                 "'static')"
               : "t [s], M, q [Pa] (Trajectory pressure = 'dynamic')";
  log.info(fmt::format("trajectory {}: {} rows read as {}; {}{}", f.file, t.tau.size(), f.rule,
                       f.mu_from_rows ? "mu = rho a / m at each row"
                                      : fmt::format("mu = {:.6g} (Density ratio of the case; the "
                                                    "table gives no density) at every row",
                                                    c.aero.flow.mu),
                       s.a3_over_d_factor != 1.0
                           ? fmt::format(", Trajectory a3/D factor {}", s.a3_over_d_factor)
                           : ""));
  // The rule of taifun-run: the table's first row is tau = 0 (never a hold at the first row).
  if (t.start != 0)
    log.alert(fmt::format("trajectory {}: the table starts at {} = {}, not 0: tau = 0 is its first "
                          "row (the table is shifted by {} {}; the times are reported as written)",
                          f.file, f.seconds ? "t" : "tau", t.start, -t.start,
                          f.seconds ? "s" : "in tau"));
  return f;
}

// The points of the rows: each row's case (its mu; the Mach number goes with the point). A row
// that cannot be computed (not converted, or outside the aerodynamic model's Mach range) keeps
// its reason and is not passed on.
Points flight_points(const input::LoadedCase& loaded, Flight& f,
                     const std::vector<std::string>& mach_text, const std::vector<double>& machs) {
  Points pts;
  for (std::size_t i = 0; i < f.tau.size(); ++i) {
    input::Configuration ci = loaded.config;
    if (f.reason[i].empty() && !(f.mu[i] > 0))
      f.reason[i] = fmt::format("{}:{}: mu = rho a / m = {:.6g}: must be > 0", f.file, f.line[i],
                                f.mu[i]);
    if (f.reason[i].empty()) {
      ci.aero.flow.mu = f.mu[i];
      if (ci.si.available && f.density[i] > 0) ci.si.fluid_density = f.density[i];
      try {
        st::check_point_input(ci, machs[i]);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::Input) throw;
        f.reason[i] = fmt::format("{}:{}: {}", f.file, f.line[i], e.what());
      }
    }
    pts.cases.push_back(std::move(ci));
    pts.mach.push_back(machs[i]);
    pts.text.push_back(fmt::format("row {} ({} = {:.6g}{}, {})", i + 1, f.seconds ? "t" : "tau",
                                   f.time[i], f.seconds ? " s" : "", mach_text[i]));
  }
  return pts;
}

// Every computable row through the boundary (flutter_map); the others as failed points with
// their reasons.
std::vector<st::BoundaryPoint> flight_curve(const Points& pts, const Flight& f,
                                            const st::BoundaryOptions& bo,
                                            const BoundaryRequest& q, const io::CacheOptions& cache,
                                            Log& log) {
  std::vector<std::size_t> run;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (f.reason[i].empty()) run.push_back(i);
  std::vector<input::Configuration> cases;
  std::vector<double> machs;
  for (std::size_t i : run) {
    cases.push_back(pts.cases[i]);
    machs.push_back(pts.mach[i]);
  }
  Progress progress("taifun-boundary", static_cast<double>(run.size()), q.progress);
  const std::vector<st::BoundaryPoint> some =
      run.empty() ? std::vector<st::BoundaryPoint>{}
                  : st::flutter_map(
                        cases, machs, bo, q.jobs,
                        [&](std::size_t done) { progress.update(double(done)); },
                        [&](std::size_t k) { return pts.text[run[k]]; },
                        integrate::transform_store(cache));
  progress.finish();
  std::vector<st::BoundaryPoint> curve(pts.size());
  for (std::size_t k = 0; k < run.size(); ++k) curve[run[k]] = some[k];
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!f.reason[i].empty()) {
      curve[i].mach = pts.mach[i];
      curve[i].failed = true;
      curve[i].reason = f.reason[i];
      curve[i].modes = pts.cases[i].total_modes();
    }
  (void)log;
  return curve;
}

// The flight values at each row and the smallest margin (io::BoundaryFlight).
io::BoundaryFlight flight_values(const Flight& f, const Points& pts,
                                 const std::vector<st::BoundaryPoint>& curve) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::BoundaryFlight b;
  b.file = f.file;
  b.start = f.start;
  b.start_units = f.seconds ? "s" : "1";
  b.tau = f.tau;
  b.mach = pts.mach;
  b.mu = f.mu;
  b.altitude = f.altitude;
  b.lambda_flight = f.lambda;
  const double a3 = 2.0 * f.edge_a * f.edge_a * f.edge_a;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const st::BoundaryPoint& p = curve[i];
    b.row.push_back(static_cast<std::int64_t>(i + 1));
    b.line.push_back(f.line[i]);
    // margin = lambda_crit / lambda_flight = q_crit / q_flight (q = lambda D / (2 a^3), the
    // same D and a); U = sqrt(2 q / rho) at the row's rho: U_crit / U_flight = sqrt(margin).
    const double margin = p.found && !p.failed ? p.lambda_crit / f.lambda[i] : nan;
    b.margin_q.push_back(margin);
    b.margin_speed.push_back(std::sqrt(margin));
    if (f.d_eff > 0) b.q_flight.push_back(f.lambda[i] * f.d_eff / a3);
    if (f.has_density) b.velocity_flight.push_back(std::sqrt(2.0 * b.q_flight.back() / f.density[i]));
    if (std::isfinite(margin) && (b.minimum_row == 0 || margin < b.minimum_margin)) {
      b.minimum_margin = margin;
      b.minimum_row = static_cast<std::int64_t>(i + 1);
      b.minimum_time = f.time[i];
      b.minimum_mach = pts.mach[i];
      b.minimum_branch = p.branch >= 0 ? p.branch + 1 : 0;
    }
  }
  return b;
}

// q_crit [Pa], velocity_crit [m/s] and frequency_hz [Hz] of each row (NaN where not found or
// not known): q = lambda_crit D / (2 a^3), U = sqrt(2 q / rho), f = omega / (2 pi t0).
void flight_si(const Flight& f, const std::vector<st::BoundaryPoint>& curve,
               const Points& pts, std::vector<double>& qc, std::vector<double>& uc,
               std::vector<double>& hz) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double a3 = 2.0 * f.edge_a * f.edge_a * f.edge_a;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const st::BoundaryPoint& p = curve[i];
    const bool ok = p.found && !p.failed;
    const double q = ok ? p.lambda_crit * f.d_eff / a3 : nan;
    qc.push_back(q);
    uc.push_back(ok && f.has_density ? std::sqrt(2.0 * q / f.density[i]) : nan);
    const double t0 = f.seconds_per_tau > 0 ? f.seconds_per_tau : pts.cases[i].si.time_scale;
    hz.push_back(ok && t0 > 0 ? p.frequency / (2.0 * std::numbers::pi * t0) : nan);
  }
}

std::string minimum_line(const io::BoundaryFlight& b, const Flight& f,
                         const std::vector<st::BoundaryPoint>& curve) {
  if (b.minimum_row == 0) return "no row has a flutter boundary (below --lambda-limit)";
  const std::size_t i = static_cast<std::size_t>(b.minimum_row - 1);
  return fmt::format("minimum margin q_crit/q_flight = {:.6g} (speed margin {:.6g}) at row {} "
                     "(line {}), {} = {:.6g}{}, M = {:.6g}: branch {}, {}",
                     b.minimum_margin, std::sqrt(b.minimum_margin), b.minimum_row, f.line[i],
                     f.seconds ? "t" : "tau", b.minimum_time, f.seconds ? " s" : "",
                     b.minimum_mach, b.minimum_branch, st::to_string(curve[i].kind));
}

// The CSV of the margins: provenance and the minimum as comments, then one row per table row.
std::string flight_csv(const BoundaryRequest& q, const input::Configuration& c, const Flight& f,
                       const Points& pts, const std::vector<st::BoundaryPoint>& curve,
                       const io::BoundaryFlight& b) {
  std::vector<double> qc, uc, hz;
  flight_si(f, curve, pts, qc, uc, hz);
  const bool pa = f.d_eff > 0, alt = !f.altitude.empty();
  const bool hertz = std::any_of(hz.begin(), hz.end(), [](double x) { return !std::isnan(x); }) ||
                     f.seconds_per_tau > 0 || c.si.available;
  std::ostringstream csv;
  csv << "# taifun-boundary " << kVersion << " (" << kGitCommit << "):";
  for (int i = 0; i < q.argc; ++i) csv << ' ' << q.argv[i];
  csv << fmt::format("\n# {} aerodynamics, {} edges, aspect ratio {}, {} modes\n",
                     aero::to_string(c.aero.kind), modes::to_string(c.plate.edges),
                     c.plate.aspect_ratio, c.total_modes());
  csv << fmt::format("# trajectory {}: rows {}; first time {}{} (tau = 0 at the first row)\n",
                     f.file, f.rule, f.start, f.seconds ? " s" : "");
  csv << "# margin_q = lambda_crit / lambda_flight = q_crit / q_flight; margin_speed = U_crit / "
         "U_flight = sqrt(margin_q)\n";
  csv << "# " << minimum_line(b, f, curve) << "\n";
  csv << "row,line," << (f.seconds ? "t_s," : "") << "tau,mach," << (alt ? "altitude_m," : "")
      << "mu,lambda_flight,lambda_crit,margin_q,margin_speed";
  if (pa) csv << ",q_flight_pa,q_crit_pa";
  if (f.has_density) csv << ",velocity_flight_m_s,velocity_crit_m_s";
  csv << ",omega" << (hertz ? ",frequency_hz" : "")
      << ",root_failures,branch,kind,status,certified_roots";
  if (q.options.check_modes > 0) csv << ",check_lambda_crit,check_modes";
  csv << ",reason\n";
  auto num = [](double x, const char* form = "{:.10g}") {
    return std::isnan(x) ? std::string("nan") : fmt::format(fmt::runtime(form), x);
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const st::BoundaryPoint& p = curve[i];
    const bool ok = p.found && !p.failed;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    csv << fmt::format("{},{},", i + 1, f.line[i]);
    if (f.seconds) csv << num(f.time[i]) << ',';
    csv << num(f.tau[i]) << ',' << num(pts.mach[i]) << ',';
    if (alt) csv << num(f.altitude[i]) << ',';
    csv << num(f.mu[i], "{:.12g}") << ',' << num(f.lambda[i]) << ','
        << num(ok ? p.lambda_crit : nan) << ',' << num(b.margin_q[i]) << ','
        << num(b.margin_speed[i]);
    if (pa) csv << ',' << num(b.q_flight[i]) << ',' << num(qc[i]);
    if (f.has_density) csv << ',' << num(b.velocity_flight[i]) << ',' << num(uc[i]);
    csv << ',' << num(ok ? p.frequency : nan);
    if (hertz) csv << ',' << num(hz[i]);
    const char* status = p.failed ? "failed" : p.found ? "found" : "not_found";
    csv << fmt::format(",{},{},{},{},{}", p.root_failures,
                       ok && p.branch >= 0 ? std::to_string(p.branch + 1) : "nan",
                       ok ? st::to_string(p.kind) : "none", status, p.certificate.roots_counted);
    if (q.options.check_modes > 0) csv << ',' << num(p.check_lambda_crit) << ',' << p.check_modes;
    std::string why = p.reason;
    for (const std::string& n : p.notes) why += (why.empty() ? "" : "; ") + n;
    std::string quoted;
    for (char ch : why) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    csv << ",\"" << quoted << "\"\n";
  }
  return csv.str();
}

// The HDF5 boundary file (schemas/boundary.json).
// Along a trajectory (`flight`): the map dimension is the flight time, with the flight's values.
void write_boundary_file(const BoundaryRequest& q, const input::LoadedCase& loaded,
                         const Points& pts, const std::vector<st::BoundaryPoint>& curve,
                         const std::vector<double>& locus, std::pair<int, int> shape_grid,
                         const Flight* flight = nullptr, const io::BoundaryFlight* values = nullptr) {
  const input::Configuration& c = loaded.config;
  io::BoundaryMapData d;
  if (flight) {
    d.axes.push_back({"time",
                      flight->seconds ? "flight time t of the trajectory row, as written"
                                      : "time tau of the trajectory row, as written",
                      flight->time, flight->seconds ? "s" : "1"});
    d.flight = *values;
  } else if (pts.axes.empty()) {
    d.axes.push_back({"mach_number", "Mach number", pts.mach});
  } else {
    // Units from the registry, as a map file's axes ('deg' for a ply angle, '1' for a
    // non-dimensional identifier).
    for (const auto& a : pts.axes)
      d.axes.push_back({a.name, a.identifier, a.values,
                        a.spec->unit == "-" || a.spec->unit.empty() ? "1" : a.spec->unit});
  }
  d.points = curve;
  {
    const input::Configuration* most = &pts.cases.front();
    for (const auto& ci : pts.cases)
      if (ci.total_modes() > most->total_modes()) most = &ci;
    const surface::SurfaceSpec ss = surface::spec_from_config(*most);
    for (int k = 0; k < ss.size(); ++k) {
      d.mode_m.push_back(ss.m_of(k));
      d.mode_n.push_back(ss.n_of(k));
    }
  }
  d.locus_lambda = locus;
  if (flight && flight->d_eff > 0)
    flight_si(*flight, curve, pts, d.q_crit, d.velocity_crit, d.frequency_hz);
  else if (!flight && std::all_of(pts.cases.begin(), pts.cases.end(),
                                  [](const auto& ci) { return ci.si.available; }))
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const input::PhysicalScales& s = pts.cases[i].si;
      const st::BoundaryPoint& b = curve[i];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      d.q_crit.push_back(b.found ? s.dynamic_pressure(b.lambda_crit) : nan);
      d.velocity_crit.push_back(b.found ? s.flow_speed(b.lambda_crit) : nan);
      d.frequency_hz.push_back(b.found ? s.hertz(b.frequency) : nan);
    }
  // Laminates: each point's bending ratios and (ply stack, SI) its D11, the reference of its
  // lambda: a grid over a ply angle changes both.
  if (std::all_of(pts.cases.begin(), pts.cases.end(), [](const auto& ci) {
        return ci.plate.model == structure::ModelKind::Laminate;
      })) {
    const bool stacks = std::all_of(pts.cases.begin(), pts.cases.end(), [](const auto& ci) {
      return ci.si.available && ci.laminate_si.D(0, 0) > 0;
    });
    for (const auto& ci : pts.cases) {
      const structure::PlateStiffness& l = ci.plate.laminate;
      d.bending_ratios.insert(d.bending_ratios.end(), {l.d11, l.d12, l.d22, l.d66, l.d16, l.d26});
      if (stacks) d.reference_bending_stiffness.push_back(ci.laminate_si.D(0, 0));
    }
  }
  d.aerodynamics = aero::to_string(c.aero.kind);
  d.edges = modes::to_string(c.plate.edges);
  // The mode-shape grid in metres when every point is dimensioned with the same edges (a grid
  // over Edge a has no one x_m).
  if (std::all_of(pts.cases.begin(), pts.cases.end(), [&](const auto& ci) {
        return ci.si.available && ci.si.edge_a == pts.cases.front().si.edge_a &&
               ci.si.edge_b == pts.cases.front().si.edge_b;
      })) {
    d.edge_a_m = pts.cases.front().si.edge_a;
    d.edge_b_m = pts.cases.front().si.edge_b;
  }
  if (shape_grid.first > 0) add_mode_shapes(d, pts, curve, shape_grid.first, shape_grid.second);
  io::AtomicOutput out(q.output);
  io::write_provenance(out.file(), "taifun-boundary", q.argc, q.argv,
                       pts.axes.size() > 1 ? "TAIFUN boundary map" : "TAIFUN flutter boundary");
  io::write_case_metadata(out.file(), loaded.provenance, c);
  io::write_boundary_map(out.file(), d);
  out.commit();
}

// The resource rule (core/limits.hpp) for what every point keeps until the file is written:
// its root locus (2 modes branches of growth and frequency per lambda) and its mode shape
// (|W| and arg W on the --mode-grid), held in memory and written.
void check_output_size(std::size_t points, int modes, std::size_t locus,
                       std::pair<int, int> shape_grid) {
  const double per_point = static_cast<double>(locus) * 2.0 * modes * 2 * sizeof(double) +
                           static_cast<double>(shape_grid.first) * shape_grid.second * 2 *
                               sizeof(double) +
                           4.0 * modes * sizeof(double) + 16 * sizeof(double);
  const double total = per_point * static_cast<double>(points);
  const ResourceLimits lim = process_limits();
  const char* what = shape_grid.first > 0 ? "--mode-grid" : locus > 0 ? "--locus" : "--grid";
  if (!(total <= lim.max_memory_bytes))
    throw Error(ErrorKind::Usage, what,
                fmt::format("{} points keep about {} of loci and mode shapes (limit {}, "
                            "--max-memory)",
                            points, format_bytes(total), format_bytes(lim.max_memory_bytes)));
  if (!(total <= lim.max_output_bytes))
    throw Error(ErrorKind::Usage, what,
                fmt::format("{} points write about {} (limit {}, --max-output-bytes)", points,
                            format_bytes(total), format_bytes(lim.max_output_bytes)));
}

}  // namespace

namespace {

// --along-trajectory: every row of the table at its own M and mu, the margins and their minimum.
int run_along(const BoundaryRequest& q, const input::LoadedCase& loaded, bool h5,
              std::pair<int, int> shape_grid, st::BoundaryOptions bo, Log& log) {
  Flight f = read_flight(q, loaded, log);
  const std::vector<double>& machs = f.mach;
  std::vector<std::string> mach_text;
  for (double m : machs) mach_text.push_back(fmt::format("M = {:.6g}", m));
  const Points pts = flight_points(loaded, f, mach_text, machs);
  check_output_size(pts.size(), loaded.config.total_modes(), bo.locus.size(), shape_grid);
  io::CacheOptions cache = q.cache;
  cache.log = &log;
  const std::vector<st::BoundaryPoint> curve = flight_curve(pts, f, bo, q, cache, log);
  log_points(pts, curve, bo, log);
  const io::BoundaryFlight values = flight_values(f, pts, curve);
  log.info(fmt::format("trajectory {}: {}", f.file, minimum_line(values, f, curve)));
  if (h5)
    write_boundary_file(q, loaded, pts, curve, bo.locus, shape_grid, &f, &values);
  else
    io::write_text_output(q.output, flight_csv(q, loaded.config, f, pts, curve, values));
  if (!q.locus_output.empty()) io::write_text_output(q.locus_output, locus_csv(pts, curve));
  std::size_t failed = 0;
  for (const st::BoundaryPoint& b : curve) failed += b.failed ? 1 : 0;
  if (failed > 0) {
    log.error(fmt::format("{} of {} trajectory rows could not be computed (status failed, NaN in "
                          "the output, the reason beside); the others are written",
                          failed, curve.size()));
    return kExitNumeric;
  }
  return kExitOk;
}

// The --set lines that make TABLE the case's trajectory (--along-trajectory TABLE).
input::LoadOptions with_table(const BoundaryRequest& q) {
  input::LoadOptions lo = q.load;
  if (q.trajectory_table.empty()) return lo;
  if (q.trajectory_table.find('\'') != std::string::npos)
    throw Error(ErrorKind::Usage, "--along-trajectory " + q.trajectory_table,
                "a table name with a quote (') cannot be passed on as Trajectory file");
  lo.sets.push_back("Compute trajectory = .true.");
  lo.sets.push_back("Trajectory file = '" + q.trajectory_table + "'");
  return lo;
}

}  // namespace

int run_boundary(const BoundaryRequest& q, Log& log) {
  if (!q.grids.empty() && (!q.machs.empty() || q.from > 0 || q.to > 0 || q.along_trajectory))
    throw Error(ErrorKind::Usage, "--grid",
                "cannot be combined with --mach/--from/--to/--along-trajectory (put the Mach "
                "numbers on a grid axis: --grid 'Mach number=1.2:2:0.1')");
  if (q.along_trajectory && (!q.machs.empty() || q.from > 0 || q.to > 0 || q.points > 0))
    throw Error(ErrorKind::Usage, "--along-trajectory",
                "evaluates every row of the table at its own Mach number and mu; not with "
                "--mach/--from/--to/--points");
  if (q.along_trajectory && q.with_mode && !hdf5_output(q))
    throw Error(ErrorKind::Usage, "--mode",
                "along a trajectory the flutter mode goes into the HDF5 file (mode_real, "
                "mode_imag): use -o FILE.h5");
  io::refuse_output_overwriting_input(q.output, {q.case_file});
  if (!q.trajectory_table.empty()) io::refuse_output_overwriting_input(q.output, {q.trajectory_table});
  const input::LoadedCase loaded = input::load_case(q.case_file, with_table(q), log);
  input::report_input(loaded, q.load, log, false);
  // The options' own checks after the input, whose errors come first.
  const bool h5 = hdf5_output(q);
  const std::pair<int, int> shape_grid = mode_grid(q.mode_grid, h5);
  st::BoundaryOptions bo = q.options;
  bo.locus = locus_grid(q, h5);
  if (q.along_trajectory) return run_along(q, loaded, h5, shape_grid, bo, log);
  const std::vector<double> machs = mach_list(q, loaded.config);
  const Points pts = build_points(q, loaded, machs);
  check_output_size(pts.size(), loaded.config.total_modes(), bo.locus.size(), shape_grid);

  // The compressed kernel transforms (potential flow) from the cache, else built and stored.
  io::CacheOptions cache = q.cache;
  cache.log = &log;
  Progress progress("taifun-boundary", static_cast<double>(pts.size()), q.progress);
  const std::vector<st::BoundaryPoint> curve = st::flutter_map(
      pts.cases, pts.mach, bo, q.jobs, [&](std::size_t done) { progress.update(double(done)); },
      [&](std::size_t i) { return pts.text[i]; }, integrate::transform_store(cache));
  progress.finish();
  log_points(pts, curve, bo, log);

  // Atomic and checked: a full disk or a closed pipe is exit 2, never a silent loss.
  if (h5)
    write_boundary_file(q, loaded, pts, curve, bo.locus, shape_grid);
  else
    io::write_text_output(q.output, boundary_csv(q, loaded.config, pts, curve));
  if (!q.locus_output.empty()) io::write_text_output(q.locus_output, locus_csv(pts, curve));
  // Every finished point is written; a point that could not be computed is exit 6 (its reason
  // is in the output and on stderr).
  std::size_t failed = 0;
  for (const st::BoundaryPoint& b : curve) failed += b.failed ? 1 : 0;
  if (failed > 0) {
    log.error(fmt::format("{} of {} points could not be computed (status failed, NaN in the "
                          "output); the others are written",
                          failed, curve.size()));
    return kExitNumeric;
  }
  return kExitOk;
}

}  // namespace taifun::study
