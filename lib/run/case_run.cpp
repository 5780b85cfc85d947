#include "run/case_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "core/signals.hpp"
#include "cache/policy.hpp"
#include "run/auto_step.hpp"
#include "run/memory_check.hpp"
#include "run/simulation.hpp"
#include "io/admittance_file.hpp"
#include "io/analysis_file.hpp"
#include "io/history.hpp"
#include "io/run_checks.hpp"
#include "input/physical_scales.hpp"
#include "h5/output.hpp"
#include "stability/linear.hpp"
#include "structure/models.hpp"
#include "surface/surface.hpp"

namespace taifun::integrate {

std::string default_output_path(const input::Configuration& c) {
  const std::string folder = c.output.output_folder.empty() ? "." : c.output.output_folder;
  return (std::filesystem::path(folder) / "history.h5").string();
}

namespace {

// What /model records of a run (io::write_model).
io::ModelRecord model_record(const Simulation& sim) {
  const structure::PlateModel& p = *sim.plate;
  io::ModelRecord m;
  m.edges = std::string(modes::to_string(sim.config.plate.edges));
  m.stiffness_x = sim.config.plate.stiffness_x;
  m.stiffness_y = sim.config.plate.stiffness_y;
  m.aerodynamic_model = sim.aero->name();
  const structure::PlateSpec& spec = p.spec();
  m.structural_model = std::string(structure::to_string(spec.model));
  for (const structure::ModelParameter& q : structure::descriptor(spec.model).parameters(spec))
    m.structural_parameters.emplace_back(std::string(q.name), q.value);
  m.adams_bashforth_order = sim.options.order;
  m.integration_method = to_string(sim.options.method);
  m.divergence_bound = sim.options.divergence_bound;
  m.dtau = sim.options.dtau;
  m.trajectory_mach_nodes = sim.mach_nodes;
  m.trajectory_grid_ds = sim.trajectory_grid_ds;
  m.trajectory_moment_order = sim.trajectory_moment_order;
  if (sim.trajectory && sim.trajectory->start != 0) {
    m.has_trajectory_start = true;
    m.trajectory_start = sim.trajectory->start;
    m.trajectory_start_in_seconds = sim.trajectory->seconds_per_tau > 0;
  }
  const Eigen::VectorXd w = stability::natural_frequencies(p);
  m.natural_frequency.assign(w.data(), w.data() + w.size());
  const structure::PlateSpec& ps = sim.config.plate;
  if (ps.model == structure::ModelKind::Laminate) {
    const structure::PlateStiffness& l = ps.laminate;
    m.bending_ratios = {l.d11, l.d12, l.d22, l.d66, l.d16, l.d26};
    if (l.has_inplane()) m.inplane_ratios = {l.a11, l.a12, l.a22, l.a66, l.a16, l.a26};
    const structure::Laminate& lam = sim.config.laminate;
    if (!lam.plies.empty()) {
      const structure::LaminateStiffness& si = sim.config.laminate_si;
      auto rows = [](const Eigen::Matrix3d& x) {
        std::vector<double> v;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) v.push_back(x(i, j));
        return v;
      };
      m.laminate_a = rows(si.A);
      m.laminate_b = rows(si.B);
      m.laminate_d = rows(si.D);
      m.laminate_thickness = si.thickness;
      m.laminate_mass_per_area = si.mass_per_area;
      for (const structure::Ply& ply : lam.plies) {
        m.ply_material.push_back(ply.material + 1);
        m.ply_angle.push_back(ply.angle_deg);
        m.ply_thickness.push_back(ply.thickness);
      }
      for (const structure::PlyMaterial& mt : lam.materials)
        m.material_table.insert(m.material_table.end(), {mt.e1, mt.e2, mt.g12, mt.nu12,
                                                         mt.density, mt.alpha1, mt.alpha2});
    }
  }
  if (sim.config.output.plot_b && p.has_nonlinear()) {
    m.membrane_tensor = io::RowMatrix(p.nonlinear_tensor());
    for (const auto& [k, l] : p.pairs()) m.pair_k.push_back(k + 1), m.pair_l.push_back(l + 1);
  }
  return m;
}

}  // namespace

std::shared_ptr<const aero::AdmittanceTable> admittance_for(
    const input::Configuration& c, const std::shared_ptr<const aero::AdmittanceTable>& given,
    const io::CacheOptions& cache, Log& log, bool verbose) {
  const aero::AdmittanceSpec want = admittance_spec(c);
  if (given) {
    const std::string diff = io::describe_mismatch(want, given->spec);
    if (!diff.empty())
      throw Error(ErrorKind::Input, "--admittance", "the table does not match the case: " + diff);
    return given;
  }
  std::string origin;
  const auto t0 = std::chrono::steady_clock::now();
  auto table = std::make_shared<const aero::AdmittanceTable>(
      load_or_compute(want, aero::AccuracyOptions{}, cache, &origin));
  if (verbose)
    log.info(fmt::format(
        "admittance table: M = {}, {}x{} modes, ds = {:.6g}, {} steps, s_max = "
        "{:.4g} ({}, {:.2f} s)",
        want.mach, want.modes_x, want.modes_y, table->spec.ds, table->n_steps(), table->s_max, origin,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  return table;
}

aero::MachNodeTables trajectory_tables(const input::Configuration& c, const trajectory::Trajectory& t,
                                       const CaseRunOptions& options, Log& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<aero::AdmittanceSpec> specs = trajectory_admittance_specs(c, t);
  aero::MachNodeTables nodes;
  int computed = 0;
  for (const aero::AdmittanceSpec& s : specs) {
    std::string origin;
    nodes.mach.push_back(s.mach);
    nodes.tables.push_back(std::make_shared<const aero::AdmittanceTable>(
        load_or_compute(s, aero::AccuracyOptions{}, options.cache, &origin)));
    computed += origin == "computed";
  }
  if (options.verbose)
    log.info(fmt::format(
        "admittance tables along the trajectory: {} Mach nodes {:.4g} .. {:.4g}, ds = {:.6g} "
        "({} computed, {} from the cache, {:.2f} s)",
        specs.size(), specs.front().mach, specs.back().mach, specs.front().ds, computed,
        static_cast<int>(specs.size()) - computed,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  return nodes;
}

std::string analysed_end_rule(const input::Configuration& c) {
  if (!c.analysis_extends_run())
    return fmt::format("the run ends at Max tau = {}", c.integrator.max_tau);
  return fmt::format(
      "the analysed run goes on past Max tau until the analysis identifies the motion or gives "
      "up (Stop analysis at = {} amplitudes), at most to tau = {:.6g}",
      c.analysis.options.stop_analysis_at, c.analysis_tau_cap());
}

namespace {

// One run of a case, step by step (run_case): each member function is one step, in the order
// run_case calls them.
class CaseRun {
 public:
  CaseRun(const input::Configuration& c, const input::Provenance& provenance, Log& log,
          const CaseRunOptions& options)
      : c_(c), provenance_(provenance), log_(log), options_(options) {}

  // The trajectory (Compute trajectory) and the admittance tables of potential flow.
  void load_resources();
  // The models of the run, with the run's divergence bound and end rule.
  void assemble_models();
  // Potential flow: the memory quadrature against every natural mode (run/memory_check.hpp);
  // a step that could mislead is refused with the step that would do.
  void check_memory_quadrature();
  // The model, flow and warnings lines of the log.
  void log_setup() const;
  // The history file (Plot solution): opened, with provenance, case, /model and /admittance.
  void open_history();
  // The surface grid file (Plot surface solution), beside the history.
  void open_surface();
  // March from tau = 0, writing the states and feeding the in-run analysis.
  void march();
  // Close the history and the surface file (both kept when interrupted).
  void close_history();
  void close_surface();
  // The convergence checks of the motion (spurious high modes, truncation, amplitude) and
  // whether a divergence was numerical.
  void check_motion();
  // The closing log lines; rethrows a signal as Interrupted.
  void report();

  CaseRunResult take_result() { return std::move(result_); }

 private:
  void write_state(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  bool observe(std::size_t n, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v);

  input::Configuration c_;  // a copy: Delta tau = 'auto' is chosen in load_resources
  const input::Provenance& provenance_;
  Log& log_;
  const CaseRunOptions& options_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();

  AeroResources res_;
  std::optional<Simulation> sim_;
  std::string end_rule_;
  CaseRunResult result_;
  std::optional<io::AtomicOutput> out_;
  std::optional<io::HistoryWriter> writer_;
  std::optional<io::AtomicOutput> sout_;
  std::optional<surface::SurfaceRecorder> srec_;

  // Marching state: the in-run analysis, what was written, the last state seen.
  std::optional<analysis::Analyzer> analyzer_;
  std::optional<analysis::ModalContentMonitor> content_;
  std::size_t content_every_ = 1;
  bool memory_refused_ = false;  // the memory check failed and --no-memory-check ran it anyway
  int apoint_ = 0;
  std::size_t check_every_ = 1, every_ = 1, nsteps_ = 0;
  Eigen::VectorXd w_, wd_, part_;
  std::size_t last_written_ = static_cast<std::size_t>(-1), last_seen_ = 0;
  double last_tau_ = 0;
  Eigen::VectorXd last_q_, last_v_;
  int signal_received_ = 0;
  bool stopped_by_signal_ = false;
};

void CaseRun::load_resources() {
  if (c_.trajectory.enabled) {
    res_.trajectory = load_trajectory(c_, provenance_.parameters.file());
    const trajectory::Trajectory& t = *res_.trajectory;
    log_.info(fmt::format("trajectory {}: {} rows, tau {} .. {}, M {} .. {}, lambda {} .. {} ({})",
                          t.file, t.tau.size(), t.tau.front(), t.tau.back(), t.mach.front(),
                          t.mach.back(), t.lambda.front(), t.lambda.back(),
                          c_.trajectory.polynomial_interpolation ? "Lagrange, 4 nodes" : "linear"));
    if (t.start != 0)
      log_.alert(fmt::format(
          "trajectory {}: the table starts at {} = {}, not 0: the run starts there (tau = 0 is "
          "its first row; the table is shifted by {} {})",
          t.file, t.seconds_per_tau > 0 ? "t" : "tau", t.start, -t.start,
          t.seconds_per_tau > 0 ? "s" : "in tau"));
    if (t.seconds_per_tau > 0)
      log_.info(
          fmt::format("trajectory converted from SI rows (eq. 5.2/5.3): {:.6g} s per unit "
                      "tau, {} pressure, a^3/D factor {}",
                      t.seconds_per_tau, c_.trajectory.static_pressure ? "static" : "dynamic",
                      c_.trajectory.a3_over_d_factor));
    else if (c_.trajectory.a3_over_d_factor != 1.0)
      log_.info(fmt::format("trajectory shifted: a^3/D factor {} (lambda x {}, tau x {:.6g})",
                            c_.trajectory.a3_over_d_factor, c_.trajectory.a3_over_d_factor,
                            1.0 / std::sqrt(c_.trajectory.a3_over_d_factor)));
  }
  // Delta tau = 'auto': chosen for this run (its flow, or every flow state of its trajectory).
  if (c_.dtau_auto && !c_.dtau_resolved()) log_.info(resolve_auto_step(c_, res_.trajectory));
  const bool tables = aero::descriptor(c_.aero.kind).tables == aero::TablesNeeded::Admittance;
  if (tables && c_.trajectory.enabled) {
    if (options_.admittance)
      throw Error(ErrorKind::Input, "--admittance",
                  "a potential-flow trajectory run needs tables at several Mach numbers; they "
                  "come from the cache (drop --admittance)");
    res_.mach_nodes = trajectory_tables(c_, *res_.trajectory, options_, log_);
  } else if (tables) {
    res_.table = admittance_for(c_, options_.admittance, options_.cache, log_, options_.verbose);
  }
}

void CaseRun::assemble_models() {
  sim_.emplace(assemble(c_, res_));
  Simulation& sim = *sim_;
  sim.options.divergence_bound = options_.divergence_bound;
  // With the analysis on, the run ends when the analysis has identified the motion (or gave
  // up after Stop analysis at amplitudes), not at Max tau: Max tau is extended to the cap
  // (docs/analysis.md, "When an analysed run ends"). Said once in the log, recorded in the file.
  end_rule_ = analysed_end_rule(c_);
  if (c_.analysis_extends_run()) {
    sim.options.max_tau = c_.run_end_tau();
    // A study says it once for all its runs (study::announce_end_rule).
    if (options_.verbose && c_.integrator.max_tau < c_.analysis.options.start_analyse_at_tau)
      log_.alert(fmt::format("Max tau: {} is before Start analyse at tau = {}: {}", c_.integrator.max_tau,
                             c_.analysis.options.start_analyse_at_tau, end_rule_));
    else if (options_.verbose)
      log_.info(fmt::format("analysis: {}", end_rule_));
  }
  result_.warnings = sim.warnings;
  result_.linear_growth = sim.linear_growth;
  const Eigen::VectorXd omega = stability::natural_frequencies(*sim.plate);
  const double w1 = omega.size() > 0 ? omega.minCoeff() : 0.0;
  result_.lowest_period = w1 > 0 && std::isfinite(w1) ? 2.0 * 3.14159265358979323846 / w1 : 0.0;
}

void CaseRun::check_memory_quadrature() {
  if (c_.aero.kind != aero::ModelKind::Potential) return;
  const Simulation& sim = *sim_;
  const aero::AdmittanceSpec spec = admittance_spec(c_);
  const aero::KernelInterpolation kind = c_.aero.potential.interpolation;
  // The flow states to check with their memory grid and tables: the constant flow with the
  // run's ds; along a trajectory each Mach node with the largest lambda/mu met near it, on the
  // run's s-grid h (the trajectory model's memory spacing).
  struct Point {
    aero::FlowState flow;
    double ds;
    std::shared_ptr<const aero::AdmittanceTable> table;
  };
  std::vector<Point> points;
  if (!sim.schedule) {
    points.push_back({sim.flow, aero::aerodynamic_step(c_.integrator.dtau, sim.flow), res_.table});
  } else {
    const std::vector<double>& nodes = res_.mach_nodes.mach;
    std::vector<std::optional<aero::FlowState>> worst(nodes.size());
    const std::size_t n = step_count(sim.options);
    const std::size_t every = std::max<std::size_t>(1, n / 2000);
    for (std::size_t k = 0; k <= n; k += every) {
      const aero::FlowState f = sim.schedule(static_cast<double>(k) * c_.integrator.dtau);
      std::size_t j = 0;
      for (std::size_t i = 1; i < nodes.size(); ++i)
        if (std::abs(nodes[i] - f.mach) < std::abs(nodes[j] - f.mach)) j = i;
      if (!worst[j] || f.lambda / f.mu > worst[j]->lambda / worst[j]->mu) worst[j] = f;
    }
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (worst[j])
        points.push_back({{nodes[j], worst[j]->lambda, worst[j]->mu}, sim.trajectory_grid_ds,
                          res_.mach_nodes.tables[j]});
  }
  for (const Point& pt : points) {
    aero::AdmittanceSpec s = spec;
    s.mach = pt.flow.mach;
    const double dtau = pt.ds / std::sqrt(pt.flow.lambda / pt.flow.mu);
    const MemoryCheck mc = check_memory(*sim.plate, s, pt.flow, dtau,
                                        samples_from_table(*pt.table, pt.ds, kind,
                                                           c_.aero.potential.interpolation_nodes));
    if (mc.acceptable()) continue;
    // The step that would do: the largest meeting the accuracy of Delta tau = 'auto', scaled
    // from this flow state's ds to the run's (a trajectory's grid follows its largest lambda/mu).
    const double ok = memory_step(*sim.plate, s, pt.flow) * (c_.integrator.dtau / dtau);
    const std::string where =
        sim.schedule ? fmt::format(" at M = {:.4g}, lambda = {:.4g}, mu = {:.4g} (trajectory)",
                                   pt.flow.mach, pt.flow.lambda, pt.flow.mu)
                     : std::string();
    const std::string what = fmt::format(
        "the memory quadrature of potential flow could mislead{}: {}; use Delta tau <= {:.3g}",
        where, mc.describe(), ok);
    if (!options_.memory_check) {
      log_.warning(what + " (--no-memory-check: running as given)");
      result_.warnings.push_back(what);
      memory_refused_ = true;
      continue;
    }
    throw Error(ErrorKind::Input, "Delta tau", fmt::format("{} (got {})", what, c_.integrator.dtau));
  }
}

void CaseRun::log_setup() const {
  const Simulation& sim = *sim_;
  for (const input::NamedValue& v : c_.derived)
    log_.info(fmt::format("derived from SI input: {} = {:.6g} {}", v.name, v.value, v.unit));
  for (const std::string& w : sim.warnings) log_.warning(w);
  if (!options_.verbose) return;
  log_.info(fmt::format(
      "model: {} modes ({} x {}), {} edges, aspect ratio {}, {} aerodynamics, "
      "{} membrane forces",
      sim.plate->size(), c_.plate.modes_x, c_.plate.modes_y, modes::to_string(c_.plate.edges), c_.plate.aspect_ratio,
      sim.aero->name(), sim.plate->has_nonlinear() ? "nonlinear" : "no"));
  log_.info(fmt::format(
      "flow: M = {}, lambda = {}, mu = {}{}; Delta tau = {}, Max tau = {} ({}{} steps, "
      "{} order {})",
      sim.flow.mach, sim.flow.lambda, sim.flow.mu, sim.schedule ? " at tau = 0 (trajectory)" : "",
      c_.integrator.dtau, c_.integrator.max_tau, sim.options.max_tau > c_.integrator.max_tau ? "at most " : "",
      step_count(sim.options),
      sim.options.method == Method::Exponential ? "exponential Adams-Bashforth" : "Adams-Bashforth",
      sim.options.order));
}

void CaseRun::open_history() {
  const Simulation& sim = *sim_;
  if (!c_.output.plot_solution) {
    if (options_.verbose) log_.info("Plot solution = .false.: no time history is written");
    return;
  }
  result_.output_path = options_.output.empty() ? default_output_path(c_) : options_.output;
  io::create_parent_directories(result_.output_path);
  out_.emplace(result_.output_path);
  io::File& f = out_->file();
  io::write_provenance(f, options_.tool, options_.argc, options_.argv,
                       "TAIFUN panel flutter time history");
  io::HistoryLayout layout;
  layout.x = sim.xi;
  for (const auto& mi : sim.plate->index()) {
    layout.mode_m.push_back(mi.m);
    layout.mode_n.push_back(mi.n);
  }
  layout.participation = c_.output.plot_modal_participation;
  layout.flow = static_cast<bool>(sim.schedule);
  layout.flow_mu = sim.trajectory && !sim.trajectory->mu.empty();
  // SI series: a dimensioned case's scales, or a dimensional trajectory's time (from its own t).
  const input::PhysicalScales& si = c_.si;
  layout.thickness = si.available ? si.thickness : 0.0;
  layout.time_scale = si.available ? si.time_scale : 0.0;
  if (sim.trajectory && sim.trajectory->seconds_per_tau > 0) {
    layout.time_scale = sim.trajectory->seconds_per_tau;
    layout.time_offset = sim.trajectory->start;
  }
  writer_.emplace(f, layout);
  io::write_case_metadata(f, provenance_, c_);
  io::write_model(f, model_record(sim));
  if (c_.output.plot_admittance && res_.table)  // "Plot adm. fcn.": the table used, in /admittance
    io::write_used_admittance(f, *res_.table, aero::AccuracyOptions{});
  io::write_run_status(f, "running", "", 0, 0.0);
}

void CaseRun::open_surface() {
  if (!c_.output.plot_surface) return;
  // Named after the history, unless that is a device or FIFO (-o /dev/null): then as for -o -.
  const std::string sp = surface::surface_output_path(
      c_, io::is_special_target(options_.output) ? std::string("-") : options_.output);
  io::create_parent_directories(sp);
  sout_.emplace(sp);
  io::write_provenance(sout_->file(), options_.tool, options_.argc, options_.argv,
                       "TAIFUN panel surface deflection");
  srec_.emplace(sout_->file(), surface::spec_from_config(c_));
  result_.surface_path = sp;
}

void CaseRun::write_state(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const Simulation& sim = *sim_;
  w_.noalias() = sim.shapes * q;
  wd_.noalias() = sim.shapes * v;
  const Eigen::VectorXd* pp = nullptr;
  if (c_.output.plot_modal_participation) {
    const double n2 = q.squaredNorm();
    part_ = n2 > 0 ? Eigen::VectorXd(q.cwiseAbs2() / n2) : Eigen::VectorXd::Zero(q.size());
    pp = &part_;
  }
  const aero::FlowState fs = sim.schedule ? sim.schedule(tau) : sim.flow;
  writer_->append(tau, q, v, w_, wd_, pp, fs.mach, fs.lambda, fs.mu);
}

// The observer of the integrator: false stops the run.
bool CaseRun::observe(std::size_t n, double tau, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& v) {
  if (interrupted()) {  // SIGINT/SIGTERM/SIGHUP: stop here, the history is kept (close_history)
    last_q_ = q;
    last_v_ = v;
    last_tau_ = tau;
    return false;
  }
  if (writer_ && (n % every_ == 0 || n == nsteps_)) {
    write_state(tau, q, v);
    last_written_ = n;
  } else if (writer_) {
    last_q_ = q;
    last_v_ = v;
    last_tau_ = tau;
  }
  last_seen_ = n;
  if (srec_) srec_->record(tau, q);
  return true;
}

void CaseRun::march() {
  const Simulation& sim = *sim_;
  // In-run oscillation analysis: identifies the motion and stops the run once it is known.
  if (c_.analysis.enabled) {
    analyzer_.emplace(c_.analysis.options);
    apoint_ = c_.analysis.point - 1;
    result_.analysed = true;
  }
  check_every_ = static_cast<std::size_t>(std::max(1, c_.analysis.increment));
  nsteps_ = step_count(sim.options);
  every_ = static_cast<std::size_t>(std::max(1, options_.output_every));
  w_.resize(static_cast<Eigen::Index>(sim.xi.size()));
  wd_.resize(static_cast<Eigen::Index>(sim.xi.size()));
  part_.resize(static_cast<Eigen::Index>(sim.plate->size()));
  {
    // The convergence checks watch the natural modes' energy in windows of two periods of the
    // lowest mode, and |w/h| on a grid of the panel (7 x 3 points, 7 for the 2-D panel).
    Eigen::MatrixXd grid(c_.plate.aspect_ratio == 0.0 ? 7 : 21, sim.plate->size());
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < (c_.plate.aspect_ratio == 0.0 ? 1 : 3); ++j)
        grid.row(i * (c_.plate.aspect_ratio == 0.0 ? 1 : 3) + j) =
            sim.plate->shape_row((i + 1) / 8.0, c_.plate.aspect_ratio == 0.0 ? 0.5 : (j + 1) / 4.0);
    const double window =
        result_.lowest_period > 0 ? 2.0 * result_.lowest_period : std::max(c_.integrator.max_tau, c_.integrator.dtau) / 20;
    content_.emplace(sim.plate->stiffness(), sim.plate->mass(), std::move(grid), window);
    content_every_ = static_cast<std::size_t>(std::max(1, sim.plate->size() / 16));
  }
  Progress progress("taifun-run", static_cast<double>(nsteps_), options_.progress);
  // The last state is always written, also when the run ends early (divergence).
  auto observer = [&](std::size_t n, double tau, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& v) {
    if (!observe(n, tau, q, v)) return false;
    if ((n & 255) == 0) progress.update(static_cast<double>(n));
    if (n % content_every_ == 0) content_->push(tau, q, v);
    if (analyzer_) {
      if (!std::isfinite(q(0))) return true;  // divergence is reported by the integrator
      analyzer_->push(tau, sim.shapes.row(apoint_).dot(q));
      if (n > 0 && n % check_every_ == 0) {
        result_.analysis = analyzer_->check();
        if (result_.analysis.done()) return false;  // identified: no need to reach Max tau
      }
    }
    return true;
  };
  result_.summary = integrate(*sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
                              observer, sim.schedule);
  progress.finish();
  // A signal stops the run like a divergence: the states so far are kept, the file closed
  // as a valid history with status "interrupted", then the tool exits 128 + signal.
  signal_received_ = interrupted();
  stopped_by_signal_ = signal_received_ != 0 && result_.summary.status == Status::Stopped;
  if (stopped_by_signal_) {
    result_.summary.message = "interrupted by " + signal_name(signal_received_);
    last_seen_ = result_.summary.steps;
  }
  if (writer_ && last_written_ != last_seen_ && last_q_.size() > 0)
    write_state(last_tau_, last_q_, last_v_);
  if (analyzer_) result_.analysis = analyzer_->check();
  result_.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void CaseRun::close_history() {
  if (!writer_) return;
  result_.rows = writer_->rows();
  writer_->close();
  writer_.reset();
  if (analyzer_) {
    // The end rule applied and its numbers (the actual end is the root's tau_end).
    const io::AnalysisEnd end{c_.integrator.max_tau, sim_->options.max_tau,
                              c_.analysis_extends_run() ? end_rule_ : "Max tau"};
    io::write_history_analysis(out_->file(), result_.analysis, c_.analysis.point, sim_->xi[apoint_],
                               c_.output.plot_amplitudes, end);
  }
  io::write_run_status(out_->file(),
                       stopped_by_signal_ ? "interrupted" : to_string(result_.summary.status),
                       result_.summary.message +
                           (result_.numerical_divergence
                                ? "; numerical, not flutter: " + result_.divergence_reason
                                : std::string()),
                       result_.summary.steps, result_.summary.tau_end);
  io::write_run_checks(out_->file(), {result_.content.max_deflection,
                                      result_.content.high_share_max,
                                      result_.numerical_divergence, result_.warnings});
  out_->commit(io::Commit::EvenIfInterrupted);
}

void CaseRun::close_surface() {
  if (!srec_) return;
  srec_->close();
  srec_.reset();
  sout_->commit(io::Commit::EvenIfInterrupted);
  log_.info("surface: " + result_.surface_path);
}

void CaseRun::check_motion() {
  if (!content_) return;
  result_.content = content_->result();
  for (const std::string& w : result_.content.warnings) {
    log_.warning(w);
    result_.warnings.push_back(w);
  }
  if (options_.verbose)
    log_.info(fmt::format(
        "convergence checks: max |w/h| = {:.4g} (bound {:g}), the highest {} of the {} natural "
        "modes carry up to {:.3g}% of the energy (bound {:g}%)",
        result_.content.max_deflection, analysis::kDeflectionBound, result_.content.high_modes,
        sim_->plate->size(),
        100 * result_.content.high_share_max, 100 * analysis::kHighShareWarn));
  if (result_.summary.status != Status::Diverged) return;
  // A divergence is physics only when the model can diverge and as fast as its linearized
  // physics allows; otherwise it is the time step's (docs/analysis.md, "Convergence checks").
  const Simulation& sim = *sim_;
  const double tau = result_.summary.tau_end;
  const double w1 = result_.lowest_period > 0 ? 2.0 * 3.14159265358979323846 / result_.lowest_period
                                              : 0.0;
  // Membrane stiffening bounds the motion of a von Karman panel (the cubic membrane force):
  // all but the 2-D panel with sliding edges, whose model is linear.
  // (A bound set below that range, --divergence-bound 0.3, can be crossed by a physical limit
  // cycle: then the crossing counts.)
  const bool stiffened = sim.plate->has_nonlinear() &&
                         !(c_.plate.aspect_ratio == 0.0 && !c_.plate.immovable_edges) &&
                         !(sim.options.divergence_bound <= analysis::kDeflectionBound);
  // Piston theory and 'none': the linearized system is the model's linear part exactly.
  const bool exact_linear = c_.aero.kind != aero::ModelKind::Potential;
  const double g = result_.content.end_growth;
  const bool early = result_.lowest_period > 0 && tau < result_.lowest_period &&
                     !(result_.linear_growth * tau >= 1.0);
  const bool too_fast = exact_linear && std::isfinite(g) &&
                        g > 2.0 * std::max(result_.linear_growth, 0.0) + 0.05 * w1;
  if (early)
    result_.divergence_reason = fmt::format(
        "it diverged at tau = {:.4g}, before one period of the lowest mode ({:.4g}) and faster "
        "than the linearized system can grow (max Re s = {:.4g})",
        tau, result_.lowest_period, result_.linear_growth);
  else if (result_.content.spurious)
    result_.divergence_reason = "a spurious high-frequency component led the divergence";
  else if (memory_refused_)
    result_.divergence_reason =
        "the memory check refused this step (--no-memory-check ran it anyway)";
  else if (stiffened)
    result_.divergence_reason =
        "the membrane stiffening of the von Karman panel bounds its motion, so it cannot grow "
        "without bound: the time step broke down";
  else if (too_fast)
    result_.divergence_reason = fmt::format(
        "it grew at {:.4g} per unit tau before the divergence, faster than the linearized "
        "system can (max Re s = {:.4g})",
        g, result_.linear_growth);
  result_.numerical_divergence =
      early || result_.content.spurious || memory_refused_ || stiffened || too_fast;
}

void CaseRun::report() {
  const Simulation& sim = *sim_;
  const CaseRunResult& r = result_;
  if (signal_received_) {
    if (!r.output_path.empty() && r.output_path != "-")
      log_.info(fmt::format("{} after {} steps, tau = {}; history kept: {}",
                            r.summary.message.empty() ? "interrupted" : r.summary.message,
                            r.summary.steps, r.summary.tau_end, r.output_path));
    throw Interrupted(signal_received_);
  }
  if (analyzer_)
    log_.info(fmt::format("analysis at xi = {}: {}: {}", sim.xi[apoint_],
                          analysis::brief(r.analysis), r.analysis.reason));
  if (options_.verbose && !sim.aero->summary().empty()) log_.info(sim.aero->summary());
  if (options_.verbose && sim.options.method == Method::Exponential)
    log_.info(fmt::format("exponential integration: exp(h A) and the phi-functions built {} times",
                          r.summary.linear_updates));
  if (analyzer_ && c_.analysis_extends_run() && r.summary.status == Status::Completed &&
      r.summary.tau_end > c_.integrator.max_tau)
    log_.warning(
        fmt::format("analysis: the run reached its cap tau = {:.6g} (Max tau = {}) without "
                    "the analysis identifying the motion",
                    r.summary.tau_end, c_.integrator.max_tau));
  log_.info(fmt::format("{}: {} steps, tau = {}, {:.2f} s{}", to_string(r.summary.status),
                        r.summary.steps, r.summary.tau_end, r.wall_seconds,
                        r.output_path.empty() ? "" : ", history: " + r.output_path));
}

}  // namespace

// Every n-th step is written (n >= 1); divergence is |w/h| above a positive bound; the
// provenance attributes read argc entries of argv. The subjects are taifun-run's options.
void CaseRunOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (output_every < 1) bad("--output-every", fmt::format("must be >= 1 (got {})", output_every));
  if (!(std::isfinite(divergence_bound) && divergence_bound > 0))
    bad("--divergence-bound", fmt::format("must be finite and > 0 (got {})", divergence_bound));
  if (argc < 0 || (argc > 0 && argv == nullptr))
    bad("argc", fmt::format("must be >= 0, with argv given when > 0 (got {}, argv {})", argc,
                            argv ? "given" : "null"));
}

CaseRunResult run_case(const input::Configuration& c, const input::Provenance& provenance, Log& log,
                       const CaseRunOptions& options) {
  options.validate();
  CaseRun run(c, provenance, log, options);
  run.load_resources();
  run.assemble_models();
  run.check_memory_quadrature();
  run.log_setup();
  run.open_history();
  run.open_surface();
  run.march();
  run.check_motion();
  run.close_history();
  run.close_surface();
  run.report();
  return run.take_result();
}

}  // namespace taifun::integrate
