#include "study/map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "analysis/lyapunov.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "run/auto_step.hpp"
#include "run/case_run.hpp"
#include "run/simulation.hpp"

namespace taifun::study {

std::string case_text(const input::ParameterSet& parameters) {
  static const input::ParameterSet defaults;
  std::string text;
  for (const input::Entry* e : parameters.entries()) {
    if (input::output_only(*e->spec)) continue;
    const std::string v = e->value_text();
    if (v == defaults.get(e->identifier).value_text()) continue;
    text += e->identifier + " = " + v + "\n";
  }
  return text;
}

std::string point_key(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto feed = [&](std::string_view s) {
    for (unsigned char ch : s) {
      h ^= ch;
      h *= 1099511628211ull;
    }
  };
  feed(fmt::format("taifun-map result v{}\n", kMapResultVersion));
  feed(text);
  return fmt::format("{:016x}", h);
}

MapPoint load_point(const MapSpec& spec, std::size_t flat, Log& log) {
  MapPoint p;
  p.index = flat;
  p.set_lines = point_set_lines(spec.axes, flat);
  const auto idx = point_index(spec.axes, flat);
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    p.values.push_back(spec.axes[k].values[idx[k]]);
    if (k) p.label += ";";
    p.label += spec.axes[k].identifier + "=" + spec.axes[k].texts[idx[k]];
  }
  const input::LoadOptions lo = with_point_lines(spec.load, p.set_lines);
  const std::string where = fmt::format("point {} ({})", flat, p.label);
  try {
    p.loaded = input::load_case_text(spec.raw, spec.case_file, lo, log);
  } catch (const Error& e) {
    throw point_error(e, spec.axes, where);
  }
  const input::Configuration& c = p.loaded.config;
  if (c.study.iteration.enabled || c.study.adjustment.enabled)
    throw Error(ErrorKind::Input, spec.case_file,
                std::string(c.study.iteration.enabled ? "Iteration status" : "Automatic adjustment") +
                    " is on: taifun-map runs single cases at every point (the map is the "
                    "study); switch it off");
  if (c.analysis.point < 1 || c.analysis.point > c.output.plot_points)
    throw Error(ErrorKind::Input, where,
                fmt::format("Analyse sol. at point: must be 1..Plot points = {} (got {})",
                            c.output.plot_points, c.analysis.point));
  // The motion is classified from Skip until tau to Max tau: an empty window has none.
  const double skip = c.analysis.options.skip_until_tau, max_tau = c.integrator.max_tau;
  if (!(skip < max_tau))
    throw Error(ErrorKind::Input, where,
                fmt::format("Skip until tau = {} >= Max tau = {}: the analysis window is empty "
                            "(nothing after the transient to classify); lower Skip until tau or "
                            "raise Max tau",
                            skip, max_tau));
  // Delta tau = 'auto': the step of the point's own case (run/auto_step.hpp), chosen as
  // taifun-run chooses it, before the resource check and the run need it (a trajectory case is
  // refused by compute_point: a map needs constant flow).
  if (p.loaded.config.dtau_auto && !p.loaded.config.trajectory.enabled)
    p.step_note = integrate::resolve_auto_step(p.loaded.config);
  try {
    check_point_resources(p.loaded, spec.limits);
  } catch (const Error& e) {
    throw point_error(e, spec.axes, where);
  }
  p.case_text = case_text(p.loaded.provenance.parameters);
  p.key = point_key(p.case_text);
  return p;
}

void check_point_resources(const input::LoadedCase& loaded, const ResourceLimits& limits) {
  input::Configuration c = loaded.config;
  c.output.plot_solution = false;  // a point writes no history
  c.output.plot_surface = false;   // nor a surface
  c.analysis.enabled = false;      // nor goes on past Max tau (compute_point: a fixed window)
  const input::ParameterSet& p = loaded.provenance.parameters;
  input::check_resources(p, c, limits, loaded.file);
  const double skip = c.analysis.options.skip_until_tau, max_tau = c.integrator.max_tau;
  const double window = std::max(0.0, (max_tau - skip) / c.integrator.dtau) + 2;
  const double need = input::estimate_resources(c).memory_bytes + window * 2 * sizeof(double);
  if (!(need <= limits.max_memory_bytes))
    throw Error(ErrorKind::Input, "Max tau",
                fmt::format("the analysis window (Skip until tau = {} to Max tau = {}) records "
                            "{:.6g} steps: a point needs about {} of memory (limit {}, "
                            "--max-memory)",
                            skip, max_tau, window, format_bytes(need),
                            format_bytes(limits.max_memory_bytes)),
                input::value_location(p, "Max tau", loaded.file));
}

std::vector<MapPoint> plan(const MapSpec& spec, Log& log) {
  const std::size_t n = point_count(spec.axes);
  std::vector<MapPoint> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) points.push_back(load_point(spec, i, log));
  return points;
}

std::vector<io::MapAxis> map_axes(const std::vector<Axis>& axes) {
  std::vector<io::MapAxis> out;
  for (const Axis& a : axes)
    out.push_back({a.identifier, a.name, a.given,
                   a.spec->unit == "-" || a.spec->unit.empty() ? "1" : a.spec->unit, a.values});
  return out;
}

// Benettin's interval and the divergence bound are lengths: finite and > 0 (an interval
// shorter than a step is one step, map.cpp; a given non-positive one is refused, not rounded).
void PointOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (!(std::isfinite(lyapunov_interval) && lyapunov_interval > 0))
    bad("--lyapunov-interval", fmt::format("must be finite and > 0 (got {})", lyapunov_interval));
  if (!(std::isfinite(divergence_bound) && divergence_bound > 0))
    bad("divergence_bound", fmt::format("must be finite and > 0 (got {})", divergence_bound));
}

PointResult compute_point(const MapPoint& point, const PointOptions& options, Log& log) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const input::Configuration& c = point.loaded.config;
  PointResult r;
  r.key = point.key;
  r.case_text = point.case_text;
  r.label = point.label;
  r.axis_values = point.values;

  integrate::AeroResources res;
  if (c.trajectory.enabled)
    throw Error(ErrorKind::Input, point.loaded.file,
                "Compute trajectory is on: a map needs constant flow (a motion after the "
                "transient)");
  if (aero::descriptor(c.aero.kind).tables == aero::TablesNeeded::Admittance) {
    res.table = integrate::admittance_for(c, nullptr, options.cache, log, false);
  }
  integrate::Simulation sim = integrate::assemble(c, res);
  sim.options.divergence_bound = options.divergence_bound;
  sim.options.max_tau = c.integrator.max_tau;  // no extension by the in-run analysis: a fixed window
  const int apoint = c.analysis.point - 1;
  r.xi = sim.xi[static_cast<std::size_t>(apoint)];
  const Eigen::RowVectorXd shape = sim.shapes.row(apoint);
  const double skip = c.analysis.options.skip_until_tau;

  // Only the window is recorded (the classification reads nothing before it; a divergence in
  // the transient is the integrator's status).
  std::vector<double> tau, w;
  const std::size_t window_steps =
      static_cast<std::size_t>(std::max(0.0, (c.integrator.max_tau - skip) / c.integrator.dtau)) + 2;
  tau.reserve(std::min<std::size_t>(window_steps, std::size_t{1} << 22));
  w.reserve(tau.capacity());
  bool record = true;  // the reference (Lyapunov: not the perturbed trajectory)
  bool first_sample_of_segment = false;
  auto observer = [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
    if (interrupted()) return false;
    if (!record) return true;
    if (first_sample_of_segment) {  // the state the segment starts from is already recorded
      first_sample_of_segment = false;
      return true;
    }
    if (t < skip - 0.5 * c.integrator.dtau) return true;
    tau.push_back(t);
    w.push_back(shape.dot(q));
    return true;
  };
  const std::size_t nq = static_cast<std::size_t>(sim.q0.size());
  integrate::RunSummary total;
  auto march = [&](Eigen::VectorXd& q, Eigen::VectorXd& v, double from, double to) {
    integrate::IntegratorOptions o = sim.options;
    o.tau0 = from;
    o.max_tau = to;
    Eigen::VectorXd qe = q, ve = v;
    auto keep = [&](std::size_t n, double t, const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
      qe = qq;
      ve = vv;
      return observer(n, t, qq, vv);
    };
    const integrate::RunSummary s =
        integrate::integrate(*sim.plate, *sim.aero, sim.flow, o, q, v, keep);
    q = qe;
    v = ve;
    return s;
  };

  // Part 1: the transient, one continuous run to the start of the window (or to Max tau).
  const bool lyapunov_possible = aero::descriptor(c.aero.kind).lyapunov == aero::Capability::Yes;
  const bool with_lyapunov = options.lyapunov && lyapunov_possible && skip < c.integrator.max_tau;
  Eigen::VectorXd q = sim.q0, v = sim.qdot0;
  const double steps_per_interval = std::max(1.0, std::round(options.lyapunov_interval / c.integrator.dtau));
  const double interval = steps_per_interval * c.integrator.dtau;
  double lyap_from = std::max(0.0, std::round(skip / c.integrator.dtau) * c.integrator.dtau);
  if (!with_lyapunov) {
    total = march(q, v, 0.0, c.integrator.max_tau);
    r.lyapunov_reason = !options.lyapunov ? "not asked for (--no-lyapunov)"
                        : !lyapunov_possible
                            ? "potential flow: its aerodynamic memory is not part of the modal "
                              "state (not perturbed)"
                            : "no window: Skip until tau >= Max tau";
  } else {
    if (lyap_from > 0) total = march(q, v, 0.0, lyap_from);
    if (total.status == integrate::Status::Completed) {
      // Part 2: the window, reference and perturbed trajectory side by side (Benettin), the
      // reference's signal recorded for the classification. Each interval restarts the
      // integrator from the reference state (the multistep history is rebuilt by its start-up
      // steps); both trajectories are advanced identically, so their difference is the
      // perturbation alone.
      Eigen::VectorXd x(2 * nq);
      x << q, v;
      analysis::LyapunovOptions lo;
      lo.interval = interval;
      std::size_t steps_before = total.steps;
      integrate::RunSummary last;
      analysis::Advance advance = [&](Eigen::VectorXd& state, double from, double len, bool ref) {
        Eigen::VectorXd qq = state.head(nq), vv = state.tail(nq);
        record = ref;
        first_sample_of_segment = ref;
        const integrate::RunSummary s = march(qq, vv, from, from + len);
        record = true;
        state << qq, vv;
        if (ref) {
          last = s;
          steps_before += s.steps;
        }
        return s.status == integrate::Status::Completed;
      };
      const double end =
          lyap_from + std::floor((c.integrator.max_tau - lyap_from) / interval + 1e-9) * interval;
      const analysis::LyapunovResult lr =
          analysis::largest_lyapunov(advance, x, lyap_from, end, lo);
      r.lyapunov = lr.exponent;
      r.lyapunov_reason = lr.reason;
      total.steps = steps_before;
      if (last.status != integrate::Status::Completed || interrupted()) {
        total.status = last.status;
        total.message = last.message;
        total.tau_end = last.tau_end;
      } else {
        total.tau_end = end;
        q = lr.x_end.head(nq);
        v = lr.x_end.tail(nq);
        if (end < c.integrator.max_tau - 0.5 * c.integrator.dtau) {  // the rest of the window (part of an interval)
          // Its first sample is the state at `end`, the last one recorded: not again (the
          // window's tau must increase strictly).
          first_sample_of_segment = true;
          const integrate::RunSummary s = march(q, v, end, c.integrator.max_tau);
          total.steps += s.steps;
          total.status = s.status;
          total.message = s.message;
          total.tau_end = s.tau_end;
        }
      }
    }
  }
  if (interrupted()) throw_if_interrupted();
  r.steps = total.steps;
  r.tau_end = tau.empty() ? 0.0 : tau.back();
  r.status = total.status == integrate::Status::Diverged ? "diverged" : "completed";
  r.status_message = total.message;

  analysis::MotionOptions mo;
  mo.skip_until_tau = skip;
  mo.divergence_bound = options.divergence_bound;
  mo.damping = c.analysis.options;
  analysis::MotionResult m = analysis::classify_motion(tau, w, mo);
  if (r.status == "diverged" && m.motion != analysis::Motion::Diverged) {
    m.motion = analysis::Motion::Diverged;
    m.reason = "the run diverged (" + total.message + "); " + m.reason;
  }
  if (m.motion == analysis::Motion::Diverged) r.lyapunov = PointResult::kNaN;
  r.motion = m.motion;
  r.motion_reason = m.reason;
  r.amplitude = m.amplitude;
  r.frequency = m.frequency;
  r.peaks_per_period = m.peaks_per_period;
  r.static_deflection = m.static_deflection;
  r.mean = m.mean;
  r.chaos_k = m.k01;
  r.from_tau = m.from_tau;
  // max |w| over the window, for every motion (the classifier reports it for lco only).
  double mx = 0;
  bool any = false;
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (tau[i] >= skip && std::isfinite(w[i])) mx = std::max(mx, std::abs(w[i])), any = true;
  r.max_deflection = any ? mx : PointResult::kNaN;
  r.runtime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void run_points(const std::vector<const MapPoint*>& points, const PointOptions& options,
                int threads, Log& log,
                const std::function<void(const MapPoint&, const PointResult&)>& done,
                const std::function<bool(const MapPoint&)>& claim) {
  options.validate();
  if (threads < 0)
    throw Error(ErrorKind::Input, "threads", fmt::format("must be >= 0 (got {})", threads));
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::max(1, std::min<int>(n, static_cast<int>(points.size())));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex m;
  std::exception_ptr first_error;
  auto worker = [&] {
    for (;;) {
      if (stop || interrupted()) return;
      const std::size_t i = next++;
      if (i >= points.size()) return;
      try {
        if (claim && !claim(*points[i])) continue;
        PointResult r = compute_point(*points[i], options, log);
        std::lock_guard<std::mutex> g(m);
        if (!first_error) done(*points[i], r);
      } catch (const Interrupted&) {
        return;  // the point is left missing; the pool ends after the running points
      } catch (...) {
        std::lock_guard<std::mutex> g(m);
        if (!first_error) first_error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  if (n == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < n; ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);
  throw_if_interrupted();
}

}  // namespace taifun::study
