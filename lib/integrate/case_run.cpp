#include "integrate/case_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "core/error.hpp"
#include "core/signals.hpp"
#include "integrate/simulation.hpp"
#include "io/admittance_file.hpp"
#include "io/analysis_file.hpp"
#include "io/history.hpp"
#include "io/output.hpp"
#include "stability/linear.hpp"
#include "surface/surface.hpp"

namespace taifun::integrate {

std::string default_output_path(const input::Case& c) {
  const std::string folder = c.output_folder.empty() ? "." : c.output_folder;
  return (std::filesystem::path(folder) / "history.h5").string();
}

namespace {

void write_model(const io::Group& root, const Simulation& sim) {
  const structure::PlateModel& p = *sim.plate;
  io::Group g = root.require_group("model");
  g.set_string_attr("long_name", "Galerkin model of the run (non-dimensional)");
  g.set_string_attr("edges", std::string(modes::to_string(sim.config.bc)));
  g.set_string_attr("aerodynamic_model", sim.aero->name());
  g.set_int_attr("adams_bashforth_order", sim.options.order);
  g.set_string_attr("integration_method", to_string(sim.options.method));
  g.set_double_attr("divergence_bound", sim.options.divergence_bound);
  if (!sim.mach_nodes.empty()) {
    g.set_doubles_attr("trajectory_mach_nodes", sim.mach_nodes);
    g.set_double_attr("trajectory_grid_ds", sim.trajectory_grid_ds);
    g.set_int_attr("trajectory_moment_order", sim.trajectory_moment_order);
  }
  const Eigen::VectorXd w = stability::natural_frequencies(p);
  io::Dataset mode = root.open_dataset("mode");
  io::Dataset nf =
      g.write_vector("natural_frequency", std::span<const double>(w.data(), w.size()), "1",
                     "natural circular frequencies omega (per unit tau), ascending");
  nf.attach_scale(mode, 0);
  if (sim.config.plot_b && p.has_nonlinear()) {
    // The cubic membrane tensor ("Plot B"): f_j = sum_{m, pair} T[j*N+m, pair] q_m q_k q_l.
    const Eigen::MatrixXd& T = p.nonlinear_tensor();
    io::Dataset rows = g.create_index_scale("tensor_row", static_cast<std::uint64_t>(T.rows()),
                                            "row j*N + m (0-based) of the membrane tensor");
    io::Dataset pairs = g.create_index_scale("mode_pair", static_cast<std::uint64_t>(T.cols()),
                                             "mode pair (k <= l), 0-based");
    io::Dataset t = g.write_matrix("membrane_tensor", io::RowMatrix(T), "1",
                                   "cubic membrane force tensor T: f_j = sum T q_m q_k q_l");
    t.attach_scale(rows, 0);
    t.attach_scale(pairs, 1);
    std::vector<std::int64_t> pk, pl;
    for (const auto& [k, l] : p.pairs()) pk.push_back(k + 1), pl.push_back(l + 1);
    g.write_vector("pair_k", std::span<const std::int64_t>(pk), "1", "first mode k of the pair")
        .attach_scale(pairs, 0);
    g.write_vector("pair_l", std::span<const std::int64_t>(pl), "1", "second mode l of the pair")
        .attach_scale(pairs, 0);
  }
}

// Locks the HDF5 mutex of a study, or nothing.
struct MaybeLock {
  explicit MaybeLock(std::mutex* m) : m_(m) {
    if (m_) m_->lock();
  }
  ~MaybeLock() {
    if (m_) m_->unlock();
  }
  std::mutex* m_;
};

}  // namespace

std::shared_ptr<const aero::AdmittanceTable> admittance_for(
    const input::Case& c, const std::shared_ptr<const aero::AdmittanceTable>& given,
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
      io::load_or_compute(want, aero::AccuracyOptions{}, cache, &origin));
  if (verbose)
    log.info(fmt::format(
        "admittance table: M = {}, {}x{} modes, ds = {:.6g}, {} steps, s_max = "
        "{:.4g} ({}, {:.2f} s)",
        want.mach, want.nx, want.ny, table->spec.ds, table->n_steps(), table->s_max, origin,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  return table;
}

aero::MachNodeTables trajectory_tables(const input::Case& c, const trajectory::Trajectory& t,
                                       const CaseRunOptions& options, Log& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<aero::AdmittanceSpec> specs = trajectory_admittance_specs(c, t);
  aero::MachNodeTables nodes;
  int computed = 0;
  for (const aero::AdmittanceSpec& s : specs) {
    std::string origin;
    MaybeLock lock(options.hdf5_lock);
    nodes.mach.push_back(s.mach);
    nodes.tables.push_back(std::make_shared<const aero::AdmittanceTable>(
        io::load_or_compute(s, aero::AccuracyOptions{}, options.cache, &origin)));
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

std::string analysed_end_rule(const input::Case& c) {
  if (!c.analysis_extends_run()) return fmt::format("the run ends at Max tau = {}", c.max_tau);
  return fmt::format(
      "the analysed run goes on past Max tau until the analysis identifies the motion or gives "
      "up (Stop analysis at = {} amplitudes), at most to tau = {:.6g}",
      c.analysis.stop_at, c.analysis_tau_cap());
}

analysis::Options analysis_options(const input::Case& c) {
  const input::AnalysisOptions& a = c.analysis;
  analysis::Options o;
  o.compare_slopes = a.compare_slopes;
  o.n_slopes = a.values_to_compare;
  o.min_stable_amplitudes = a.min_stable_amplitudes;
  o.max_allowed_deviation = a.max_deviation;
  o.max_amp_fluctuation = a.max_amplitude_fluctuation;
  o.start_analyse_at_tau = a.start_tau;
  o.skip_until_tau = a.skip_until_tau;
  o.n_skipped_amplitudes = a.skipped_amplitudes;
  o.start_attempt1 = a.start_attempt[0];
  o.start_attempt2 = a.start_attempt[1];
  o.start_attempt3 = a.start_attempt[2];
  o.stop_analysis_at = a.stop_at;
  return o;
}

CaseRunResult run_case(const input::ParameterSet& parameters, const input::Case& c,
                       const std::string& raw_input, Log& log, const CaseRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  AeroResources res;
  if (c.trajectory.enabled) {
    res.trajectory = load_trajectory(c, parameters.file());
    const trajectory::Trajectory& t = *res.trajectory;
    log.info(fmt::format("trajectory {}: {} rows, tau {} .. {}, M {} .. {}, lambda {} .. {} ({})",
                         t.file, t.tau.size(), t.tau.front(), t.tau.back(), t.mach.front(),
                         t.mach.back(), t.lambda.front(), t.lambda.back(),
                         c.trajectory.polynomial_interpolation ? "Lagrange, 4 nodes" : "linear"));
    if (t.seconds_per_tau > 0)
      log.info(
          fmt::format("trajectory converted from SI rows (eq. 5.2/5.3): {:.6g} s per unit "
                      "tau, {} pressure, a^3/D factor {}",
                      t.seconds_per_tau, c.trajectory.static_pressure ? "static" : "dynamic",
                      c.trajectory.a3_over_d_factor));
    else if (c.trajectory.a3_over_d_factor != 1.0)
      log.info(fmt::format("trajectory shifted: a^3/D factor {} (lambda x {}, tau x {:.6g})",
                           c.trajectory.a3_over_d_factor, c.trajectory.a3_over_d_factor,
                           1.0 / std::sqrt(c.trajectory.a3_over_d_factor)));
  }
  if (c.aero == input::AeroModelKind::Potential && c.trajectory.enabled) {
    if (options.admittance)
      throw Error(ErrorKind::Input, "--admittance",
                  "a potential-flow trajectory run needs tables at several Mach numbers; they "
                  "come from the cache (drop --admittance)");
    res.mach_nodes = trajectory_tables(c, *res.trajectory, options, log);
  } else if (c.aero == input::AeroModelKind::Potential) {
    MaybeLock lock(options.hdf5_lock);  // the cache reads and writes HDF5
    res.table = admittance_for(c, options.admittance, options.cache, log, options.verbose);
  }
  Simulation sim = assemble(c, res);
  sim.options.divergence_bound = options.divergence_bound;
  // With the analysis on, the run ends when the analysis has identified the motion (or gave
  // up after Stop analysis at amplitudes), not at Max tau: Max tau is extended to the cap
  // (docs/analysis.md, "When an analysed run ends"). Said once in the log, recorded in the file.
  const std::string end_rule = analysed_end_rule(c);
  if (c.analysis_extends_run()) {
    sim.options.max_tau = c.run_end_tau();
    // A study says it once for all its runs (study::announce_end_rule).
    if (options.verbose && c.max_tau < c.analysis.start_tau)
      log.alert(fmt::format("Max tau: {} is before Start analyse at tau = {}: {}", c.max_tau,
                            c.analysis.start_tau, end_rule));
    else if (options.verbose)
      log.info(fmt::format("analysis: {}", end_rule));
  }
  for (const input::NamedValue& v : c.derived_values())
    log.info(fmt::format("derived from SI input: {} = {:.6g} {}", v.name, v.value, v.unit));
  for (const std::string& w : sim.warnings) log.warning(w);
  if (options.verbose)
    log.info(
        fmt::format("model: {} modes ({} x {}), {} edges, aspect ratio {}, {} aerodynamics, "
                    "{} membrane forces",
                    sim.plate->size(), c.modes_x, c.modes_y, modes::to_string(c.bc), c.aspect_ratio,
                    sim.aero->name(), sim.plate->has_nonlinear() ? "nonlinear" : "no"));
  if (options.verbose)
    log.info(fmt::format(
        "flow: M = {}, lambda = {}, mu = {}{}; Delta tau = {}, Max tau = {} ({}{} steps, "
        "{} order {})",
        sim.flow.mach, sim.flow.lambda, sim.flow.mu, sim.schedule ? " at tau = 0 (trajectory)" : "",
        c.dtau, c.max_tau, sim.options.max_tau > c.max_tau ? "at most " : "",
        step_count(sim.options),
        sim.options.method == Method::Exponential ? "exponential Adams-Bashforth"
                                                  : "Adams-Bashforth",
        sim.options.order));

  CaseRunResult result;
  result.warnings = sim.warnings;
  result.linear_growth = sim.linear_growth;
  {
    const Eigen::VectorXd omega = stability::natural_frequencies(*sim.plate);
    const double w1 = omega.size() > 0 ? omega.minCoeff() : 0.0;
    result.lowest_period = w1 > 0 && std::isfinite(w1) ? 2.0 * 3.14159265358979323846 / w1 : 0.0;
  }
  std::optional<io::AtomicOutput> out;
  std::optional<io::HistoryWriter> writer;
  if (c.plot_solution) {
    MaybeLock lock(options.hdf5_lock);
    result.output_path = options.output.empty() ? default_output_path(c) : options.output;
    io::create_parent_directories(result.output_path);
    out.emplace(result.output_path);
    io::File& f = out->file();
    io::write_provenance(f, options.tool, options.argc, options.argv,
                         "TAIFUN panel flutter time history");
    io::HistoryLayout layout;
    layout.x = sim.xi;
    for (const auto& mi : sim.plate->index()) {
      layout.mode_m.push_back(mi.m);
      layout.mode_n.push_back(mi.n);
    }
    layout.participation = c.plot_modal_participation;
    layout.flow = static_cast<bool>(sim.schedule);
    layout.flow_mu = sim.trajectory && !sim.trajectory->mu.empty();
    writer.emplace(f, layout);
    io::write_case_metadata(f, parameters, c, raw_input);
    write_model(f, sim);
    if (c.plot_admittance && res.table)  // "Plot adm. fcn.": the table used, in /admittance
      io::write_admittance(f.require_group("admittance"), *res.table, aero::AccuracyOptions{});
    io::write_run_status(f, "running", "", 0, 0.0);
  } else if (options.verbose) {
    log.info("Plot solution = .false.: no time history is written");
  }

  // Surface grid (Plot surface solution): written beside the history, the same layout as
  // taifun-surface.
  std::optional<io::AtomicOutput> sout;
  std::optional<surface::SurfaceRecorder> srec;
  if (c.plot_surface) {
    MaybeLock lock(options.hdf5_lock);
    // Named after the history, unless that is a device or FIFO (-o /dev/null): then as for -o -.
    const std::string sp = surface::surface_output_path(
        c, io::is_special_target(options.output) ? std::string("-") : options.output);
    io::create_parent_directories(sp);
    sout.emplace(sp);
    io::write_provenance(sout->file(), options.tool, options.argc, options.argv,
                         "TAIFUN panel surface deflection");
    srec.emplace(sout->file(), surface::spec_from_case(c));
    result.surface_path = sp;
  }

  // In-run oscillation analysis: identifies the motion and stops the run once it is known.
  std::optional<analysis::Analyzer> analyzer;
  int apoint = 0;
  if (c.analysis.enabled) {
    analyzer.emplace(analysis_options(c));
    apoint = c.analysis.point - 1;
    result.analysed = true;
  }
  const std::size_t check_every = static_cast<std::size_t>(std::max(1, c.analysis.increment));

  const std::size_t nsteps = step_count(sim.options);
  Progress progress("taifun-run", static_cast<double>(nsteps), options.progress);
  Eigen::VectorXd w(sim.xi.size()), wd(sim.xi.size()), part(sim.plate->size());
  const std::size_t every = static_cast<std::size_t>(std::max(1, options.output_every));
  auto write_state = [&](double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    w.noalias() = sim.shapes * q;
    wd.noalias() = sim.shapes * v;
    const Eigen::VectorXd* pp = nullptr;
    if (c.plot_modal_participation) {
      const double n2 = q.squaredNorm();
      part = n2 > 0 ? Eigen::VectorXd(q.cwiseAbs2() / n2) : Eigen::VectorXd::Zero(q.size());
      pp = &part;
    }
    MaybeLock lock(options.hdf5_lock);
    const aero::FlowState fs = sim.schedule ? sim.schedule(tau) : sim.flow;
    writer->append(tau, q, v, w, wd, pp, fs.mach, fs.lambda, fs.mu);
  };
  // The last state is always written, also when the run ends early (divergence).
  std::size_t last_written = static_cast<std::size_t>(-1), last_seen = 0;
  double last_tau = 0;
  Eigen::VectorXd last_q, last_v;
  auto observer = [&](std::size_t n, double tau, const Eigen::VectorXd& q,
                      const Eigen::VectorXd& v) {
    if (interrupted()) {  // SIGINT/SIGTERM/SIGHUP: stop here, the history is kept (below)
      last_q = q;
      last_v = v;
      last_tau = tau;
      return false;
    }
    if (writer && (n % every == 0 || n == nsteps)) {
      write_state(tau, q, v);
      last_written = n;
    } else if (writer) {
      last_q = q;
      last_v = v;
      last_tau = tau;
    }
    last_seen = n;
    if (srec) {
      MaybeLock lock(options.hdf5_lock);
      srec->record(tau, q);
    }
    if ((n & 255) == 0) progress.update(static_cast<double>(n));
    if (analyzer) {
      if (!std::isfinite(q(0))) return true;  // divergence is reported by the integrator
      analyzer->push(tau, sim.shapes.row(apoint).dot(q));
      if (n > 0 && n % check_every == 0) {
        result.analysis = analyzer->check();
        if (result.analysis.done()) return false;  // identified: no need to reach Max tau
      }
    }
    return true;
  };
  result.summary = integrate(*sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
                             observer, sim.schedule);
  progress.finish();
  // A signal stops the run like a divergence: the states so far are kept, the file closed
  // as a valid history with status "interrupted", then the tool exits 128 + signal.
  const int signal_received = interrupted();
  const bool stopped_by_signal = signal_received != 0 && result.summary.status == Status::Stopped;
  if (stopped_by_signal) {
    result.summary.message = "interrupted by " + signal_name(signal_received);
    last_seen = result.summary.steps;
  }
  if (writer && last_written != last_seen && last_q.size() > 0)
    write_state(last_tau, last_q, last_v);
  if (analyzer) result.analysis = analyzer->check();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (writer) {
    MaybeLock lock(options.hdf5_lock);
    result.rows = writer->rows();
    writer->close();
    writer.reset();
    if (analyzer) {
      const io::Group g = out->file().require_group("analysis");
      io::write_analysis(g, result.analysis, c.analysis.point, sim.xi[apoint], c.plot_amplitudes);
      // The end rule applied and its numbers (the actual end is the root's tau_end).
      g.set_double_attr("max_tau", c.max_tau);
      g.set_double_attr("tau_limit", sim.options.max_tau);
      g.set_string_attr("end_rule", c.analysis_extends_run() ? end_rule : "Max tau");
    }
    io::write_run_status(out->file(),
                         stopped_by_signal ? "interrupted" : to_string(result.summary.status),
                         result.summary.message, result.summary.steps, result.summary.tau_end);
    out->commit(io::Commit::EvenIfInterrupted);
  }
  if (srec) {
    MaybeLock lock(options.hdf5_lock);
    srec->close();
    srec.reset();
    sout->commit(io::Commit::EvenIfInterrupted);
    log.info("surface: " + result.surface_path);
  }
  if (signal_received) {
    if (!result.output_path.empty() && result.output_path != "-")
      log.info(fmt::format("{} after {} steps, tau = {}; history kept: {}",
                           result.summary.message.empty() ? "interrupted" : result.summary.message,
                           result.summary.steps, result.summary.tau_end, result.output_path));
    throw Interrupted(signal_received);
  }
  if (analyzer)
    log.info(fmt::format("analysis at xi = {}: {}: {}", sim.xi[apoint],
                         analysis::brief(result.analysis), result.analysis.reason));
  if (options.verbose && !sim.aero->summary().empty()) log.info(sim.aero->summary());
  if (options.verbose && sim.options.method == Method::Exponential)
    log.info(fmt::format("exponential integration: exp(h A) and the phi-functions built {} times",
                         result.summary.linear_updates));
  if (analyzer && c.analysis_extends_run() && result.summary.status == Status::Completed &&
      result.summary.tau_end > c.max_tau)
    log.warning(
        fmt::format("analysis: the run reached its cap tau = {:.6g} (Max tau = {}) without "
                    "the analysis identifying the motion",
                    result.summary.tau_end, c.max_tau));
  log.info(fmt::format("{}: {} steps, tau = {}, {:.2f} s{}", to_string(result.summary.status),
                       result.summary.steps, result.summary.tau_end, result.wall_seconds,
                       result.output_path.empty() ? "" : ", history: " + result.output_path));
  return result;
}

}  // namespace taifun::integrate
