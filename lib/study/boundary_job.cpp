#include "study/boundary_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <complex>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "input/case.hpp"
#include "integrate/simulation.hpp"
#include "io/boundary_file.hpp"
#include "io/history.hpp"
#include "io/output.hpp"
#include "study/grid.hpp"
#include "surface/surface.hpp"
#include "taifun/version.hpp"

namespace taifun::study {

int run_boundary(const BoundaryRequest& request, Log& log) {
  const BoundaryRequest& q = request;
  // The body of the tool's main as it was (names as its options).
  const std::string& input = q.case_file;
  const std::string& output = q.output;
  const taifun::input::LoadOptions& load = q.load;
  const std::string& format = q.format;
  std::vector<double> machs = q.machs;
  double from = q.from, to = q.to;
  const int points = q.points;
  const bool along = q.along_trajectory, with_mode = q.with_mode, quiet = !q.progress;
  const std::string& locus_range = q.locus_range;
  const std::string& locus_output = q.locus_output;
  const std::vector<std::string>& grids = q.grids;
  const int jobs = q.jobs;
  const std::string& mode_grid = q.mode_grid;
  stability::BoundaryOptions bo = q.options;
  const int argc = q.argc;
  const char* const* argv = q.argv;
  namespace io = taifun::io;
  namespace st = taifun::stability;
  if (!grids.empty() && (!machs.empty() || from > 0 || to > 0 || along))
    throw taifun::Error(taifun::ErrorKind::Usage, "--grid",
                        "cannot be combined with --mach/--from/--to/--along-trajectory (put "
                        "the Mach numbers on a grid axis: --grid 'Mach number=1.2:2:0.1')");
  io::refuse_output_overwriting_input(output, {input});
  const taifun::input::LoadedCase loaded = taifun::input::load_case(input, load, log);
  taifun::input::report_input(loaded, load, log, false);
  const taifun::input::Case& c = loaded.c;
  // The format (after the input, whose errors come first): --format, else the extension of -o
  // ('-' and no extension: CSV as always).
  bool h5 = false;
  if (!format.empty()) {
    if (format != "h5" && format != "csv")
      throw taifun::Error(taifun::ErrorKind::Usage, "--format",
                          fmt::format("must be h5 or csv (got '{}')", format));
    h5 = format == "h5";
  } else if (output != "-") {
    std::string ext = std::filesystem::path(output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".h5" || ext == ".hdf5" || ext == ".nc")
      h5 = true;
    else if (!ext.empty() && ext != ".csv")
      throw taifun::Error(taifun::ErrorKind::Usage, "-o " + output,
                          fmt::format("unknown extension '{}' (.csv for CSV; .h5, .hdf5 or .nc "
                                      "for HDF5; or --format h5|csv)",
                                      ext));
  }
  int mode_nx = 0, mode_ny = 0;
  if (!mode_grid.empty()) {
    char comma = 0;
    std::istringstream ms(mode_grid);
    if (!(ms >> mode_nx) || mode_nx < 2) mode_nx = -1;
    if (mode_nx > 0 && !ms.eof() && (!(ms >> comma >> mode_ny) || comma != ',' || mode_ny < 2))
      mode_nx = -1;
    if (mode_nx > 0 && !ms.eof()) mode_nx = -1;
    if (mode_nx > 0 && mode_ny == 0) mode_ny = mode_nx;
    if (mode_nx < 0 || mode_nx > 10000 || mode_ny > 10000)
      throw taifun::Error(
          taifun::ErrorKind::Usage, "--mode-grid",
          fmt::format("need NX or NX,NY with 2 <= NX, NY <= 10000 (got '{}')", mode_grid));
    if (!h5)
      throw taifun::Error(taifun::ErrorKind::Usage, "--mode-grid",
                          "the mode shape goes into the HDF5 file: use -o FILE.h5");
  }
  const int n = points > 0 ? points : 21;
  if (along) {
    if (!c.trajectory.enabled)
      throw taifun::Error(taifun::ErrorKind::Usage, "--along-trajectory",
                          "the case has Compute trajectory = .false.");
    const auto t = taifun::integrate::load_trajectory(c, input);
    const taifun::integrate::TrajectoryRange r = taifun::integrate::trajectory_range(c, *t);
    from = r.mach_min;
    to = r.mach_max;
  }
  if (along || from > 0 || to > 0) {
    if (!(to > from) || n < 2)
      throw taifun::Error(
          taifun::ErrorKind::Usage, "--from/--to/--points",
          fmt::format("need from < to and points >= 2 (got {}, {}, {})", from, to, n));
    for (int i = 0; i < n; ++i) machs.push_back(from + (to - from) * i / (n - 1));
  }
  if (grids.empty() && machs.empty()) machs.push_back(c.mach);
  // CSV output keeps the locus in its own file; the HDF5 file holds it.
  if (locus_range.empty() ? !locus_output.empty() : (!h5 && locus_output.empty()))
    throw taifun::Error(taifun::ErrorKind::Usage, "--locus",
                        "--locus and --locus-output go together (with CSV output)");
  if (!locus_range.empty()) {
    double a = 0, b = 0;
    int nl = 0;
    char c1 = 0, c2 = 0;
    std::istringstream ls(locus_range);
    if (!(ls >> a >> c1 >> b >> c2 >> nl) || c1 != ':' || c2 != ':' || !ls.eof() || !(a > 0) ||
        !(b > a) || nl < 2)
      throw taifun::Error(
          taifun::ErrorKind::Usage, "--locus",
          fmt::format("need FROM:TO:N with 0 < FROM < TO and N >= 2 (got '{}')", locus_range));
    for (int i = 0; i < nl; ++i) bo.locus.push_back(a + (b - a) * i / (nl - 1));
    if (!locus_output.empty()) io::refuse_output_overwriting_input(locus_output, {input});
  }

  // The points: a grid's cases are built from the input file with the point's lines applied
  // after the --set lines (exactly as --set: every input rule holds, errors name the point),
  // all before any work; a Mach list is the case at each Mach number.
  std::vector<taifun::study::Axis> axes;
  std::vector<taifun::input::Case> cases;
  std::vector<double> point_mach;
  std::vector<std::string> point_text;  // "Mach number = 1.2, Aspect ratio = 1" per point
  if (!grids.empty()) {
    axes = taifun::study::parse_axes(grids, "--grid");
    const std::size_t np = taifun::study::point_count(axes);
    taifun::Log silent("taifun-boundary", false);
    for (std::size_t i = 0; i < np; ++i) {
      const std::vector<std::string> lines = taifun::study::point_set_lines(axes, i);
      std::string text;
      for (const std::string& l : lines) text += (text.empty() ? "" : ", ") + l;
      try {
        cases.push_back(taifun::input::load_case_text(
                            loaded.raw, input, taifun::study::with_point_lines(load, lines), silent)
                            .c);
      } catch (const taifun::Error& e) {
        throw e.within(fmt::format("--grid point '{}'", text));
      }
      point_mach.push_back(cases.back().mach);
      point_text.push_back(text);
    }
  } else {
    for (double m : machs) {
      cases.push_back(c);
      point_mach.push_back(m);
      point_text.push_back(fmt::format("M = {:.6g}", m));
    }
  }
  const std::size_t np = cases.size();

  taifun::Progress progress("taifun-boundary", static_cast<double>(np), !quiet);
  const std::vector<st::BoundaryPoint> curve = st::flutter_map(
      cases, point_mach, bo, jobs, [&](std::size_t done) { progress.update(double(done)); },
      [&](std::size_t i) { return point_text[i]; });
  progress.finish();
  for (std::size_t i = 0; i < np; ++i) {
    const st::BoundaryPoint& b = curve[i];
    if (b.root_failures > 0)
      log.warning(fmt::format(
          "{}: {} continuation steps were accepted without passing the branch-safety checks; "
          "treat lambda_crit there with care",
          point_text[i], b.root_failures));
    log.info(fmt::format("{}: lambda_crit = {}", point_text[i],
                         b.found ? fmt::format("{:.6g}", b.lambda_crit)
                                 : fmt::format("none below {}", bo.lambda_limit)));
  }

  // Axis columns of a grid's CSV rows (the dimension names).
  auto axis_cells = [&](std::size_t i) {
    std::string s;
    if (axes.empty()) return s;  // a Mach list: the columns of today
    const auto idx = taifun::study::point_index(axes, i);
    for (std::size_t k = 0; k < axes.size(); ++k)
      s += fmt::format("{:.10g},", axes[k].values[idx[k]]);
    return s;
  };
  std::string axis_header;
  for (const auto& a : axes) axis_header += a.name + ",";
  int nmodes = 0;  // the most of any point (a grid over Number of modes: NaN beyond)
  for (const auto& ci : cases) nmodes = std::max(nmodes, ci.modes_x * ci.modes_y);

  if (!h5) {
    std::ostringstream loc;
    loc << axis_header << "mach,lambda,branch,growth,frequency\n";
    std::ostringstream csv;
    csv << "# taifun-boundary " << taifun::kVersion << " (" << taifun::kGitCommit << "):";
    for (int i = 0; i < argc; ++i) csv << ' ' << argv[i];
    csv << fmt::format("\n# {} aerodynamics, {} edges, aspect ratio {}, {} modes, mu = {}\n",
                       taifun::input::to_string(c.aero), taifun::modes::to_string(c.bc),
                       c.aspect_ratio, c.modes_x * c.modes_y, c.mu);
    // branch: the natural mode (1 = lowest frequency) whose root crosses into instability.
    csv << axis_header << "mach,lambda_crit,frequency,root_failures,branch";
    if (with_mode)
      for (int k = 1; k <= nmodes; ++k) csv << ",mode_real_" << k << ",mode_imag_" << k;
    csv << "\n";
    for (std::size_t i = 0; i < np; ++i) {
      const st::BoundaryPoint& b = curve[i];
      const double m = point_mach[i];
      const std::string ax = axis_cells(i);
      for (std::size_t l = 0; !bo.locus.empty() && l < b.locus.lambda.size(); ++l)
        for (std::size_t k = 0; k < b.locus.p[l].size(); ++k)
          loc << ax
              << fmt::format("{:.10g},{:.10g},{},{:.8g},{:.8g}\n", m, b.locus.lambda[l], k + 1,
                             b.locus.p[l][k].real(), b.locus.p[l][k].imag());
      csv << ax
          << fmt::format("{:.10g},{},{},{},{}", m,
                         b.found ? fmt::format("{:.8g}", b.lambda_crit) : "nan",
                         b.found ? fmt::format("{:.8g}", b.frequency) : "nan", b.root_failures,
                         b.branch >= 0 ? std::to_string(b.branch + 1) : "nan");
      if (with_mode)
        for (int k = 0; k < nmodes; ++k) {
          const bool has = k < b.mode.size();
          csv << ',' << (has ? fmt::format("{:.8g}", b.mode(k).real()) : "nan") << ','
              << (has ? fmt::format("{:.8g}", b.mode(k).imag()) : "nan");
        }
      csv << '\n';
    }
    // Atomic and checked: a full disk or a closed pipe is exit 2, never a silent loss.
    io::write_text_output(output, csv.str());
    if (!locus_output.empty()) io::write_text_output(locus_output, loc.str());
    return 0;
  }

  // The HDF5 boundary file (schemas/boundary.json).
  io::BoundaryMapData d;
  if (axes.empty()) {
    d.axes.push_back({"mach_number", "Mach number", point_mach});
  } else {
    for (const auto& a : axes) d.axes.push_back({a.name, a.identifier, a.values});
  }
  d.points = curve;
  {
    const taifun::input::Case* most = &cases.front();
    for (const auto& ci : cases)
      if (ci.modes_x * ci.modes_y > most->modes_x * most->modes_y) most = &ci;
    const taifun::surface::SurfaceSpec ss = taifun::surface::spec_from_case(*most);
    d.mode_m = ss.mode_m;
    d.mode_n = ss.mode_n;
  }
  d.locus_lambda = bo.locus;
  d.aerodynamics = taifun::input::to_string(c.aero);
  d.edges = taifun::modes::to_string(c.bc);
  if (mode_nx > 0) {
    d.two_d = std::all_of(cases.begin(), cases.end(),
                          [](const auto& ci) { return ci.aspect_ratio == 0.0; });
    const int ny = d.two_d ? 1 : mode_ny;
    for (std::size_t i = 0; i < np; ++i) {
      const st::ModeShape s = st::flutter_mode_shape(cases[i], curve[i].mode, mode_nx, ny);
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
    if (!d.two_d && d.y.size() != static_cast<std::size_t>(ny)) d.y = taifun::surface::grid(ny);
  }
  io::AtomicOutput out(output);
  io::write_provenance(out.file(), "taifun-boundary", argc, argv,
                       axes.size() > 1 ? "TAIFUN boundary map" : "TAIFUN flutter boundary");
  io::write_case_metadata(out.file(), loaded.parameters, c, loaded.raw);
  io::write_boundary_map(out.file(), d);
  out.commit();
  if (!locus_output.empty()) {
    std::ostringstream loc;
    loc << axis_header << "mach,lambda,branch,growth,frequency\n";
    for (std::size_t i = 0; i < np; ++i)
      for (std::size_t l = 0; l < curve[i].locus.lambda.size(); ++l)
        for (std::size_t k = 0; k < curve[i].locus.p[l].size(); ++k)
          loc << axis_cells(i)
              << fmt::format("{:.10g},{:.10g},{},{:.8g},{:.8g}\n", point_mach[i],
                             curve[i].locus.lambda[l], k + 1, curve[i].locus.p[l][k].real(),
                             curve[i].locus.p[l][k].imag());
    io::write_text_output(locus_output, loc.str());
  }
  return 0;
}

}  // namespace taifun::study
