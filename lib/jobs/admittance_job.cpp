#include "jobs/admittance_job.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "aero/potential_flow.hpp"
#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/ticker.hpp"
#include "input/config.hpp"
#include "cache/policy.hpp"
#include "io/admittance_cache.hpp"
#include "io/admittance_file.hpp"
#include "h5/output.hpp"
#include "modes/beam_functions.hpp"
#include "modes/limits.hpp"

namespace taifun::study {

namespace {

// A value and what names it in errors: an option ("--mach"), or an identifier with the place
// its value came from ("case.inp:12" + "Mach number").
template <class T>
struct Param {
  T value{};
  std::string subject;
  SourceLocation where;
  bool set = false;
  void assign(const T& v, std::string s, SourceLocation w = {}) {
    value = v;
    subject = std::move(s);
    where = std::move(w);
    set = true;
  }
  // An option's value is a usage error, a file's value an input error.
  void require(bool ok, const std::string& why) const {
    if (ok) return;
    const bool option = subject.rfind("--", 0) == 0;
    throw Error(option ? ErrorKind::Usage : ErrorKind::Input, subject, why, where);
  }
};

// The value of `identifier` with where it came from (input::value_location: "case.inp:12",
// "case.inp (default value)", ...), named as the registry spells it.
template <class T>
void assign_from(Param<T>& p, const T& v, const input::ParameterSet& params,
                 const std::string& file, const std::string& identifier) {
  const input::Entry* e = params.find(identifier);
  p.assign(v, e ? e->identifier : identifier, input::value_location(params, identifier, file));
}

// The output options, checked before the input file is read.
void check_outputs(const AdmittanceRequest& r, bool use_cache) {
  io::refuse_output_overwriting_input(r.output, {r.case_file});
  if (r.output.empty() && !use_cache && !r.print_key)
    throw Error(ErrorKind::Usage, "-o", "no output: give -o FILE, -o - or --cache (see --help)");
  if (r.print_key && r.output == "-")
    throw Error(ErrorKind::Usage, "--print-key", "stdout carries the HDF5 output with -o -");
  if (r.output == "-" && isatty(STDOUT_FILENO))
    throw Error(ErrorKind::Io, "-", "refusing to write binary HDF5 to a terminal");
}

std::pair<int, int> parse_modes_option(const std::string& text) {
  const auto bad = [&]() -> std::pair<int, int> {
    throw Error(ErrorKind::Usage, "--modes",
                fmt::format("expected NX or NXxNY, e.g. 12x1 (got '{}')", text));
  };
  const auto x = text.find_first_of("xX");
  auto integer = [&](const std::string& s) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) bad();
    return std::stoi(s);
  };
  if (x == std::string::npos) return {integer(text), 1};
  return {integer(text.substr(0, x)), integer(text.substr(x + 1))};
}

// The table's parameters and what names each of them.
struct Values {
  Param<double> mach, aspect, ds;
  Param<int> nx, ny, steps;
  Param<modes::Edge> edges;
  Param<double> stiffness_x, stiffness_y;  // elastic edges only
};

// The values of the input file (loaded and reported as every tool does).
void from_case_file(Values& v, const AdmittanceRequest& r, Log& log) {
  const input::LoadedCase loaded = input::load_case(r.case_file, r.load, log);
  input::report_input(loaded, r.load, log, false);
  const input::ParameterSet& p = loaded.provenance.parameters;
  const input::Configuration& c = loaded.config;
  const std::string& f = r.case_file;
  assign_from(v.mach, c.aero.flow.mach, p, f, "Mach number");
  assign_from(v.aspect, c.plate.aspect_ratio, p, f, "Aspect ratio");
  assign_from(v.nx, c.plate.modes_x, p, f, "Number of modes");
  assign_from(v.ny, c.plate.modes_y, p, f, "Spanwise modes");
  assign_from(v.edges, c.plate.edges, p, f, "Boundary constraints");
  if (c.plate.edges == modes::Edge::Elastic) {
    assign_from(v.stiffness_x, c.plate.stiffness_x, p, f, "Rotational stiffness x");
    assign_from(v.stiffness_y, c.plate.stiffness_y, p, f, "Rotational stiffness y");
  }
  if (c.aero.table.set_ds) {
    assign_from(v.ds, c.aero.table.ds, p, f, "Delta s");
  } else {
    // Thesis eq. (4.1): the run's step in s is ds = dtau sqrt(lambda / mu).
    const double natural =
        c.aero.flow.mu > 0 ? aero::aerodynamic_step(c.integrator.dtau, c.aero.flow) : 0.0;
    v.ds.assign(natural,
                fmt::format("Delta s (Set delta s = .false.: natural ds = Delta tau "
                            "sqrt(Lambda / Density ratio) = {} sqrt({} / {}), eq. 4.1)",
                            c.integrator.dtau, c.aero.flow.lambda, c.aero.flow.mu),
                {f});
  }
  if (c.aero.table.set_nsteps)
    assign_from(v.steps, c.aero.table.nsteps, p, f, "Number of time steps");
}

// The options override the file.
void from_options(Values& v, const AdmittanceRequest& r) {
  if (r.mach) v.mach.assign(*r.mach, "--mach");
  if (r.aspect_ratio) v.aspect.assign(*r.aspect_ratio, "--aspect-ratio");
  if (!r.modes.empty()) {
    const auto [x, y] = parse_modes_option(r.modes);
    v.nx.assign(x, "--modes");
    v.ny.assign(y, "--modes");
  }
  if (!r.edges.empty()) {
    if (const auto e = modes::parse_edge(r.edges))
      v.edges.assign(*e, "--bc");
    else
      throw Error(ErrorKind::Usage, "--bc",
                  fmt::format("must be {} (got '{}')", modes::edge_words(), r.edges));
  }
  if (!r.stiffness.empty()) {
    const std::size_t comma = r.stiffness.find(',');
    auto number = [&](const std::string& t) {
      std::size_t used = 0;
      double x = std::nan("");
      try {
        x = std::stod(t, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != t.size() || !std::isfinite(x) || x < 0)
        throw Error(ErrorKind::Usage, "--stiffness",
                    fmt::format("must be KX or KX,KY, finite numbers >= 0 (got '{}')", r.stiffness));
      return x;
    };
    v.stiffness_x.assign(number(r.stiffness.substr(0, comma)), "--stiffness");
    if (comma != std::string::npos)
      v.stiffness_y.assign(number(r.stiffness.substr(comma + 1)), "--stiffness");
  }
  if (r.ds) v.ds.assign(*r.ds, "--ds");
  if (r.steps) v.steps.assign(*r.steps, "--steps");
}

// Every rule of the table's parameters; s_max and the row count into `job`.
void check_values(const Values& v, AdmittanceJob& job) {
  if (!v.mach.set) throw Error(ErrorKind::Usage, "--mach", "required without an input file");
  if (!v.aspect.set)
    throw Error(ErrorKind::Usage, "--aspect-ratio", "required without an input file");
  if (!v.nx.set) throw Error(ErrorKind::Usage, "--modes", "required without an input file");

  v.mach.require(std::isfinite(v.mach.value) && v.mach.value > 1,
                 fmt::format("must be > 1 for the potential-flow kernels (got {})", v.mach.value));
  v.aspect.require(std::isfinite(v.aspect.value) && v.aspect.value >= 0,
                   fmt::format("must be >= 0 (got {})", v.aspect.value));
  // The one limit of lib/modes/limits.hpp, as the input layer enforces it.
  v.nx.require(v.nx.value >= 1 && v.nx.value <= modes::kMaxStreamwiseModes,
               fmt::format("streamwise modes must be 1..{} (got {})", modes::kMaxStreamwiseModes,
                           v.nx.value));
  v.ny.require(
      v.ny.value >= 1 && v.ny.value <= modes::kMaxSpanwiseModes,
      fmt::format("spanwise modes must be 1..{} (got {})", modes::kMaxSpanwiseModes, v.ny.value));
  v.ny.require(
      v.aspect.value > 0 || v.ny.value == 1,
      fmt::format("the 2-D panel (aspect ratio 0) has 1 spanwise mode (got {})", v.ny.value));
  const bool elastic = v.edges.value == modes::Edge::Elastic;
  if (elastic && !v.stiffness_x.set)
    throw Error(ErrorKind::Usage, "--stiffness",
                "required with --bc elastic (KX, or KX,KY for a panel with a/b > 0)");
  if (!elastic && v.stiffness_x.set)
    v.stiffness_x.require(false, fmt::format("is the stiffness of elastic edges (the edges are {})",
                                             modes::to_string(v.edges.value)));
  if (elastic) {
    v.stiffness_y.require(v.aspect.value > 0 || v.stiffness_y.value == 0,
                          "the 2-D panel (aspect ratio 0) has no side edges: give KX only");
    if (v.aspect.value > 0 && !v.stiffness_y.set)
      throw Error(ErrorKind::Usage, "--stiffness",
                  fmt::format("KX,KY required with --bc elastic and aspect ratio {} > 0 (the side "
                              "edges' K_r b / D)",
                              v.aspect.value));
    v.nx.require(v.nx.value <= modes::kMaxElasticModes,
                 fmt::format("elastic edges have at most {} functions per direction (got {})",
                             modes::kMaxElasticModes, v.nx.value));
    v.ny.require(v.ny.value <= modes::kMaxElasticModes,
                 fmt::format("elastic edges have at most {} functions per direction (got {})",
                             modes::kMaxElasticModes, v.ny.value));
  }
  v.ds.require(std::isfinite(v.ds.value) && v.ds.value > 0,
               fmt::format("must be > 0 (got {})", v.ds.value));
  job.s_max = aero::admittance_memory_length(v.mach.value);
  v.steps.require(v.steps.value >= 0, fmt::format("must be >= 0 (got {})", v.steps.value));
  v.steps.require(
      v.steps.value == 0 || v.steps.value * v.ds.value >= job.s_max * (1.0 - 1e-12),
      fmt::format("{} steps of ds = {} reach s = {:.6g}, short of s_max = M/(M-1) = {:.6g} (the "
                  "memory would be truncated; 0 = up to s_max)",
                  v.steps.value, v.ds.value, v.steps.value * v.ds.value, job.s_max));
  job.rows = aero::admittance_rows(v.mach.value, v.ds.value, v.steps.value);
  v.ds.require(job.rows <= aero::kMaxAdmittanceRows,
               fmt::format("ds = {} needs {:.0f} steps up to s_max = {:.6g} (limit {:g})",
                           v.ds.value, job.rows, job.s_max, aero::kMaxAdmittanceRows));
  // The resource rule (core/limits.hpp): the table (H and I, n x n per row) is held in memory
  // and written whole.
  const double n = static_cast<double>(v.nx.value) * v.ny.value;
  const double bytes = (job.rows + 1) * 2 * n * n * sizeof(double);
  const ResourceLimits lim = process_limits();
  v.ds.require(bytes <= lim.max_memory_bytes,
               fmt::format("ds = {}: {:.0f} rows of {} x {} modes need about {} of memory (limit "
                           "{}, --max-memory)",
                           v.ds.value, job.rows, v.nx.value, v.ny.value, format_bytes(bytes),
                           format_bytes(lim.max_memory_bytes)));
  v.ds.require(bytes <= lim.max_output_bytes,
               fmt::format("ds = {}: the table of {:.0f} rows is about {} (limit {}, "
                           "--max-output-bytes)",
                           v.ds.value, job.rows, format_bytes(bytes),
                           format_bytes(lim.max_output_bytes)));
}

}  // namespace

AdmittanceJob resolve_admittance(const AdmittanceRequest& r, Log& log) {
  Values v;
  v.edges.assign(modes::Edge::Clamped, "--bc");
  v.steps.assign(0, "--steps");
  v.ds.assign(0.01, "--ds");
  if (!r.case_file.empty()) from_case_file(v, r, log);
  from_options(v, r);
  AdmittanceJob job;
  check_values(v, job);
  aero::AccuracyOptions& acc = job.accuracy;
  if (r.min_points) acc.min_points = *r.min_points;
  if (r.points_per_radian) acc.points_per_radian = *r.points_per_radian;
  if (r.max_points) acc.max_points = *r.max_points;
  if (r.threads) acc.threads = *r.threads;
  acc.validate();

  aero::AdmittanceSpec& spec = job.spec;
  spec.mach = v.mach.value;
  spec.aspect_ratio = v.aspect.value;
  spec.edges = v.edges.value;
  if (spec.edges == modes::Edge::Elastic) {
    spec.stiffness_x = v.stiffness_x.value;
    spec.stiffness_y = v.aspect.value > 0 ? v.stiffness_y.value : 0.0;
  }
  spec.modes_x = v.nx.value;
  spec.modes_y = v.ny.value;
  spec.ds = v.ds.value;
  spec.nsteps = v.steps.value;
  return job;
}

int run_admittance(const AdmittanceRequest& r, Log& log) {
  const bool use_cache = r.use_cache || !r.cache_dir.empty();
  check_outputs(r, use_cache);
  const AdmittanceJob job = resolve_admittance(r, log);
  const aero::AdmittanceSpec& spec = job.spec;
  const aero::AccuracyOptions& acc = job.accuracy;
  const std::string key = io::cache_key(spec, acc);
  if (r.print_key) io::write_text_output("-", key + "\n");  // checked
  if (r.output.empty() && !use_cache) return kExitOk;

  io::CacheOptions co;
  co.dir = r.cache_dir;
  co.log = &log;
  const auto t0 = std::chrono::steady_clock::now();
  aero::AdmittanceTable table;
  std::string origin = "computed";
  {
    Ticker ticker(
        fmt::format("taifun-admittance: computing {}x{} {}, M = {}, {} steps", spec.modes_x, spec.modes_y,
                    modes::to_string(spec.edges), spec.mach, static_cast<long>(job.rows)),
        r.ticker);
    table = use_cache ? integrate::load_or_compute(spec, acc, co, &origin)
                      : aero::compute_admittance(spec, acc);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string what =
      fmt::format("{}x{} {} modes, M = {}, a/b = {}, ds = {}, {} steps (s_max = {:.6g})", spec.modes_x,
                  spec.modes_y, modes::to_string(spec.edges), spec.mach, spec.aspect_ratio, spec.ds,
                  static_cast<long>(table.spec.nsteps), job.s_max);
  if (use_cache) {
    const std::string path = io::cache_path(spec, acc, co);
    log.info(origin == "cache"
                 ? fmt::format("{}: from the cache {} ({:.3g} s)", what, path, secs)
                 : fmt::format("{}: computed in {:.3g} s, cached as {}", what, secs, path));
  } else {
    log.info(fmt::format("{}: computed in {:.3g} s (key {})", what, secs, key));
  }
  if (!r.output.empty()) {
    io::AtomicOutput out(r.output);
    io::write_provenance(out.file(), "taifun-admittance", r.argc, r.argv,
                         "TAIFUN admittance functions");
    io::write_admittance_file(out.file(), table, acc, r.case_file);
    out.commit();
    if (r.output != "-") log.info(fmt::format("written to {}", r.output));
  }
  return kExitOk;
}

}  // namespace taifun::study
