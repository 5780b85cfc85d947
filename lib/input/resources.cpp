#include "input/resources.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "input/detail/case.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

namespace taifun::input {

namespace {

constexpr double kDouble = 8.0;  // bytes per stored value

std::string num(double v) {
  if (!std::isfinite(v)) return "more than 1e308";
  return fmt::format("{:.6g}", v);
}

// Runs of a parameter iteration, counted without listing them (the study lists at most
// 100000; an increment of 1e-300 would ask for 1e302).
double iteration_runs(double start, const IterationOptions& it) {
  if (!it.enabled) return 1;
  if (it.multiply) {
    if (!(start > 0 && it.limit > 0 && it.increment > 0 && it.increment != 1)) return 1;
    const double n = std::log(it.limit / start) / std::log(it.increment);
    return n >= -1e-9 ? std::floor(n + 1e-9) + 1 : 0;
  }
  if (it.increment == 0) return 1;
  const double n = (it.limit - start) / it.increment;
  return n >= -1e-9 ? std::floor(n + 1e-9) + 1 : 0;
}

// Frames of the surface grid: every `period`-th step in the windows (clipped to the run).
double surface_frames(const Configuration& c, double steps) {
  const SurfaceOptions& s = c.output.surface;
  const double period = std::max(1, s.period);
  const double t0 = std::max(0.0, s.start_tau);
  double span = 0, windows = 1;
  if (s.windows.empty()) {
    span = std::max(0.0, c.run_end_tau() - t0);
  } else {
    windows = static_cast<double>(s.windows.size());
    for (const SurfaceWindow& w : s.windows)
      span += std::max(0.0, std::min(w.end, c.run_end_tau()) - std::max(w.start, t0));
  }
  const double frames = span / c.integrator.dtau / period + windows;
  return std::min(frames, steps / period + 1);
}

struct Located {
  const ParameterSet& p;
  const std::string& file;
  [[noreturn]] void fail(std::string_view identifier, const std::string& rule) const {
    throw Error(ErrorKind::Input, std::string(identifier), rule,
                value_location(p, identifier, file));
  }
};

// Bytes of the membrane force's evaluator (0 for the linear plate).
double membrane_estimate(const Configuration& c) {
  return static_cast<double>(structure::membrane_bytes(c.plate));
}

// Bytes of the cubic tensor (N^2 rows x N(N+1)/2 pairs) when Plot B writes it.
double plot_b_estimate(const Configuration& c) {
  if (!c.plate.nonlinear || !c.output.plot_b) return 0;
  return static_cast<double>(structure::tensor_bytes(structure::membrane_spec(c.plate)));
}

// Bytes of the exponential integrator's set-up (integrate/detail/exponential.cpp): the
// phi-functions are the top block row of exp(X), X of size s = (2 + max(order, 3)) N, and the
// matrix exponential (Eigen's Pade approximant with scaling and squaring) holds about ten
// matrices of that size at its peak (peak resident memory of linear taifun-run processes less
// their 20 MB base: 16 x 6 modes 24 MB = 9 s^2 values, 24 x 8 110 MB = 10.4, 32 x 8 193 MB = 10.2).
double integrator_estimate(const Configuration& c) {
  if (c.integrator.method != integrate::Method::Exponential) return 0;
  const double s = (2.0 + std::max(c.integrator.order, 3)) * static_cast<double>(c.total_modes());
  return 10 * s * s * kDouble;
}

void check_one(const Located& at, const Configuration& c, const ResourceLimits& lim, int output_every,
               const std::string& study) {
  const ResourceEstimate e = estimate_resources(c, output_every);
  // With the analysis on the run may go on past Max tau up to its cap: the cap is estimated.
  const std::string end =
      c.run_end_tau() > c.integrator.max_tau
          ? fmt::format("{} (the analysed run's cap; Max tau = {})", c.run_end_tau(), c.integrator.max_tau)
          : fmt::format("{}", c.integrator.max_tau);
  if (!(e.steps <= lim.max_steps))
    at.fail("Max tau", fmt::format("{} / Delta tau {} = {} time steps{} (limit {}, --max-steps)",
                                   end, c.integrator.dtau, num(e.steps), study, num(lim.max_steps)));
  const double n = static_cast<double>(c.total_modes());
  const double P = c.output.plot_points;
  if (e.table_rows > aero::kMaxAdmittanceRows)
    at.fail(c.aero.table.set_ds ? "Delta s" : "Delta tau",
            fmt::format("the admittance table needs {} steps of ds up to s_max = M/(M-1) (limit "
                        "{:g}, as taifun-admittance){}",
                        num(e.table_rows), aero::kMaxAdmittanceRows, study));
  if (!(e.memory_bytes <= lim.max_memory_bytes)) {
    const double shapes = P * n * kDouble * 3;
    const double membrane = membrane_estimate(c);
    const double tensor = plot_b_estimate(c);
    const double integrator = integrator_estimate(c);
    const std::string what =
        fmt::format("a run needs about {} of memory{} (limit {}, --max-memory)",
                    format_bytes(e.memory_bytes), study, format_bytes(lim.max_memory_bytes));
    if (e.memory_states > 0 && shapes < e.memory_bytes / 2 && membrane < e.memory_bytes / 2 &&
        tensor < e.memory_bytes / 2 && integrator < e.memory_bytes / 2)
      at.fail("Delta tau",
              fmt::format("{} memory states s_max/ds (ds = Delta tau sqrt(Lambda / Density ratio) "
                          "= {} sqrt({} / {}) = {:.3g}) and a table of {} rows: {}",
                          num(e.memory_states), c.integrator.dtau, c.aero.flow.lambda, c.aero.flow.mu,
                          c.integrator.dtau * std::sqrt(c.aero.flow.lambda / c.aero.flow.mu), num(e.table_rows), what));
    if (integrator >= shapes && integrator >= membrane && integrator >= tensor)
      at.fail("Number of modes",
              fmt::format("{} modes: the exponential integrator's matrix exponential (size {}) "
                          "needs {} (Integration method = 'adams-bashforth' needs none): {}",
                          n, num((2.0 + std::max(c.integrator.order, 3)) * n),
                          format_bytes(integrator), what));
    if (tensor >= shapes && tensor >= membrane)
      at.fail("Plot B", fmt::format("the membrane tensor of {} modes that Plot B writes has {} "
                                    "values: {}",
                                    n, num(tensor / kDouble), what));
    if (membrane >= shapes)
      at.fail("Number of modes",
              fmt::format("{} modes: the plate's matrices need {} and its membrane force {}: {}", n,
                          format_bytes(8 * n * n * kDouble), format_bytes(membrane), what));
    at.fail("Plot points", fmt::format("{} plot points x {} modes: {}", c.output.plot_points, n, what));
  }
  if (!(e.output_bytes <= lim.max_output_bytes)) {
    const std::string what =
        fmt::format("about {} of output{} (limit {}, --max-output-bytes)",
                    format_bytes(e.output_bytes), study, format_bytes(lim.max_output_bytes));
    if (e.surface_bytes > e.history_bytes)
      at.fail("Plot surface solution",
              fmt::format("{} x {} grid points in {} frames: {}", c.output.surface.elements_x,
                          c.output.surface.elements_y,
                          num(e.surface_bytes /
                              (c.output.surface.elements_x * c.output.surface.elements_y * kDouble + kDouble)),
                          what));
    if (2 * P > 2 * n + 1)
      at.fail("Plot points", fmt::format("{} plot points in each of {} stored steps: {}",
                                         c.output.plot_points, num(e.steps / output_every + 1), what));
    at.fail("Max tau", fmt::format("{} stored steps of {} modes: {}",
                                   num(e.steps / output_every + 1), n, what));
  }
}

}  // namespace

ResourceEstimate estimate_resources(const Configuration& c, int output_every) {
  ResourceEstimate e;
  const double n = static_cast<double>(c.total_modes());
  const double P = c.output.plot_points;
  e.steps = c.run_end_tau() / c.integrator.dtau;  // with the analysis on, the run's hard cap
  const double every = std::max(1, output_every);
  const double rows = std::floor(e.steps / every) + 2;
  const double row_bytes = kDouble * (1 + 2 * n + 2 * P + (c.output.plot_modal_participation ? n : 0) +
                                      (c.trajectory.enabled ? 3 : 0));
  e.history_bytes = c.output.plot_solution ? rows * row_bytes : 0;
  if (c.output.plot_surface)
    e.surface_bytes =
        surface_frames(c, e.steps) *
        (static_cast<double>(c.output.surface.elements_x) * c.output.surface.elements_y * kDouble + kDouble);

  // Plate: mass, stiffness and damping matrices, eigen-decomposition work; the membrane force's
  // evaluator (structure/membrane.hpp: the grid's O(N^2), or the cubic tensor for few modes) and
  // the tensor that Plot B writes; the plot-point shapes and their two work vectors; the
  // exponential integrator's phi-functions.
  e.memory_bytes = 8 * n * n * kDouble + P * n * kDouble + 3 * P * kDouble;
  e.memory_bytes += membrane_estimate(c) + plot_b_estimate(c) + integrator_estimate(c);
  if (aero::descriptor(c.aero.kind).tables == aero::TablesNeeded::Admittance &&
      c.aero.flow.mach > 1 && c.aero.flow.lambda > 0 && c.aero.flow.mu > 0 &&
      !c.trajectory.enabled) {
    const double ds_run = c.integrator.dtau * std::sqrt(c.aero.flow.lambda / c.aero.flow.mu);
    const double ds_table = c.aero.table.set_ds ? c.aero.table.ds : ds_run;
    aero::AdmittanceSpec spec;  // the table's memory length (longer in a yawed flow)
    static_cast<modes::Basis&>(spec) = c.plate.basis();
    spec.mach = c.aero.flow.mach;
    spec.flow_angle = c.aero.piston.flow_angle;
    spec.ds = ds_table;
    spec.nsteps = c.aero.table.set_nsteps ? c.aero.table.nsteps : 0;
    e.table_rows = aero::admittance_rows(spec);
    e.memory_states = aero::admittance_memory_length(spec) / ds_run;
    // Table H, I (n x n per row); the convolution weights (n x 2n per state); the ring buffer
    // of past states, written twice (2 x 2n per state).
    e.memory_bytes +=
        (e.table_rows + 1) * 2 * n * n * kDouble + e.memory_states * (2 * n * n + 4 * n) * kDouble;
  }
  e.output_bytes = e.history_bytes + e.surface_bytes;
  return e;
}

void check_resources(const ParameterSet& p, const Configuration& c_in, const ResourceLimits& lim,
                     const std::string& file, int output_every, const StepChooser& choose_step) {
  const Located at{p, file};
  // Delta tau = 'auto': the step of each configuration checked (false: not known here).
  auto with_step = [&](Configuration& cv) {
    if (!cv.dtau_auto || cv.dtau_resolved()) return true;
    if (!choose_step) return false;
    choose_step(cv);
    return true;
  };
  Configuration c = c_in;
  const bool stepped = with_step(c);
  if (c.study.iteration.enabled) {
    const double start = p.get(c.study.iteration.parameter).number();
    const double runs = iteration_runs(start, c.study.iteration);
    if (!(runs <= lim.max_runs))
      at.fail("Iteration increment",
              fmt::format("the iteration of {} from {} by {} to {} has {} runs (limit {}, "
                          "--max-runs)",
                          c.study.iteration.parameter, start, c.study.iteration.increment, c.study.iteration.limit,
                          num(runs), num(lim.max_runs)));
  }
  // A study: each run at both ends of the parameter range (the cost is monotonic in every
  // study parameter that changes it: Lambda, Density ratio, Mach number, Delta tau, ...).
  std::string parameter;
  std::vector<double> ends;
  double runs = 1;
  if (c.study.iteration.enabled) {
    parameter = c.study.iteration.parameter;
    const double start = p.get(parameter).number();
    runs = iteration_runs(start, c.study.iteration);
    ends = {start, c.study.iteration.limit};
  } else if (c.study.adjustment.enabled && c.analysis.enabled) {
    parameter = c.study.adjustment.parameter;
    runs = c.study.adjustment.max_steps;
    ends = {c.study.adjustment.lower, c.study.adjustment.upper};
  }
  if (parameter.empty()) {
    if (stepped) check_one(at, c, lim, output_every, "");
    return;
  }
  const bool kept = c.study.adjustment.keep_interim;  // Keep interim solutions: a history per run
  for (double v : ends) {
    ParameterSet q = p;
    Configuration cv;
    try {
      q.set_number(parameter, v);
      cv = configure(q);
    } catch (const Error&) {
      continue;  // the study reports its own invalid values
    }
    if (!with_step(cv)) continue;
    cv.output.plot_solution = kept;  // as the study runs it (study::evaluate)
    cv.output.plot_surface = cv.output.plot_surface && kept;
    const std::string study = fmt::format(" (a run at {} = {})", parameter, v);
    check_one(at, cv, lim, output_every, study);
    const ResourceEstimate est = estimate_resources(cv, output_every);
    if (!(est.output_bytes * runs <= lim.max_output_bytes))
      at.fail(
          "Keep interim solutions",
          fmt::format("{} runs of the study keep about {} each{}, {} in all (limit {}, "
                      "--max-output-bytes)",
                      num(runs), format_bytes(est.output_bytes), study,
                      format_bytes(est.output_bytes * runs), format_bytes(lim.max_output_bytes)));
  }
}

}  // namespace taifun::input
