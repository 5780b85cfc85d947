#include "input/case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "modes/limits.hpp"

namespace taifun::input {

namespace {

std::string num(double v) { return fmt::format("{}", v); }

[[noreturn]] void violate(std::string_view identifier, const std::string& rule) {
  throw Error(ErrorKind::Input, std::string(identifier), rule);
}

void at_least(std::string_view id, double v, double min) {
  if (!(v >= min)) violate(id, fmt::format("must be >= {} (got {})", num(min), num(v)));
}

void greater(std::string_view id, double v, double min) {
  if (!(v > min)) violate(id, fmt::format("must be > {} (got {})", num(min), num(v)));
}

void between(std::string_view id, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    violate(id, fmt::format("must be >= {} and <= {} (got {})", num(lo), num(hi), num(v)));
  }
}

// A study (iteration / adjustment) must vary a parameter that has an effect.
void check_study_parameter(std::string_view id, const std::string& parameter, bool dimensioned,
                           const ParameterSet& p) {
  const ParameterSpec& s = spec(parameter);
  const bool trajectory = p.flag("Compute trajectory");
  const bool si_trajectory = trajectory && p.text("Trajectory units") == "dimensional";
  if (trajectory && (s.identifier == "Lambda" || s.identifier == "Mach number")) {
    violate(id, fmt::format("'{}' follows the trajectory when Compute trajectory = .true.; vary "
                            "'Trajectory a3/D factor' (the shift of thesis 5.4.1) instead",
                            parameter));
  }
  if (s.section == kSectionDimensioned && !dimensioned && !si_trajectory) {
    violate(id, fmt::format("'{}' has no effect unless Dimensioned values = .true.", parameter));
  }
  if (dimensioned && (s.identifier == "Lambda" || s.identifier == "Density ratio" ||
                      s.identifier == "Aspect ratio")) {
    violate(id, fmt::format("'{}' is computed from the dimensioned values when Dimensioned "
                            "values = .true.; vary a dimensioned value instead",
                            parameter));
  }
}

// The value of a Choice identifier's word, by the table its registry words were made from.
// The parser has refused every other word, so a word without a value here is a bug.
template <class E, std::size_t N>
E choice(const ParameterSet& p, std::string_view identifier, const std::array<E, N>& all) {
  const std::string word = p.text(identifier);
  for (E e : all)
    if (to_string(e) == word) return e;
  throw Error(ErrorKind::Internal, std::string(identifier),
              fmt::format("the word '{}' has no value", word));
}

}  // namespace

std::string_view to_string(AeroModelKind aero) {
  switch (aero) {
    case AeroModelKind::None:
      return "none";
    case AeroModelKind::Piston:
      return "piston";
    case AeroModelKind::Potential:
      return "potential";
  }
  return "?";
}

std::string_view to_string(PistonTheory theory) {
  switch (theory) {
    case PistonTheory::Classical:
      return "classical";
    case PistonTheory::Supersonic:
      return "supersonic";
    case PistonTheory::ThirdOrder:
      return "third-order";
  }
  return "?";
}

std::string_view to_string(Interpolation kind) {
  switch (kind) {
    case Interpolation::Linear:
      return "linear";
    case Interpolation::Polynomic:
      return "polynomic";
  }
  return "?";
}

std::string_view to_string(IntegrationMethod method) {
  switch (method) {
    case IntegrationMethod::AdamsBashforth:
      return "adams-bashforth";
    case IntegrationMethod::Exponential:
      return "exponential";
  }
  return "?";
}

bool Case::analysis_extends_run() const {
  return analysis.enabled && analysis.continue_past_max_tau && !trajectory.enabled;
}

double Case::analysis_tau_cap() const {
  // Stop analysis at counts amplitudes, one per cycle, after Skip until tau and the skipped
  // amplitudes. The lowest pinned bending frequency pi^2 (1 + r^2) bounds every panel's lowest
  // frequency from below (clamped edges and tension raise it), so the cap leaves room for the
  // Stop analysis at cycles; only a motion that does not oscillate (or a compressed panel)
  // reaches it.
  constexpr double kPi = 3.14159265358979323846;
  const double period = 2.0 / (kPi * (1.0 + aspect_ratio * aspect_ratio));
  const double cycles = static_cast<double>(analysis.skipped_amplitudes) + analysis.stop_at;
  return std::max({max_tau, analysis.start_tau, analysis.skip_until_tau + cycles * period});
}

double Case::run_end_tau() const { return analysis_extends_run() ? analysis_tau_cap() : max_tau; }

std::vector<NamedValue> Case::derived_values() const {
  if (!derived.available) return {};
  const DerivedValues& d = derived;
  return {
      {"bending_stiffness", d.bending_stiffness, "N m"},
      {"mass_per_area", d.mass_per_area, "kg/m^2"},
      {"speed_of_sound", d.speed_of_sound, "m/s"},
      {"velocity", d.velocity, "m/s"},
      {"dynamic_pressure", d.dynamic_pressure, "Pa"},
      {"time_scale", d.time_scale, "s"},
      {"lambda", d.lambda, "-"},
      {"lambda_check", d.lambda_check, "-"},
      {"mu", d.mu, "-"},
      {"aspect_ratio", d.aspect_ratio, "-"},
  };
}

Case build_case(const ParameterSet& p) {
  Case c;

  // ---- Output settings
  c.output_folder = p.text("Output folder");
  c.output_to_shell = p.flag("Output to shell");
  c.output_to_file = p.flag("Output to file");
  if (c.output_folder.empty()) violate("Output folder", "must not be empty");

  // ---- Non-dimensional parameters
  c.mach = p.real("Mach number");
  c.aspect_ratio = p.real("Aspect ratio");
  c.lambda = p.real("Lambda");
  c.mu = p.real("Density ratio");
  c.poisson = p.real("Poisson ratio");
  c.modes_x = p.integer("Number of modes");
  c.modes_y = p.integer("Spanwise modes");
  c.static_pressure = p.real("Stat. pressure diff");
  c.cavity_pressure = p.real("Cavity pressure diff");
  c.prestress_x = p.real("Pre-stress Rx");
  c.prestress_y = p.real("Pre-stress Ry");
  c.structural_damping = p.real("Structural Damping");
  c.dtau = p.real("Delta tau");
  c.max_tau = p.real("Max tau");
  c.integration_order = p.integer("Integration order");
  c.integration_method = choice(p, "Integration method", kIntegrationMethods);
  c.bc = choice(p, "Boundary constraints", modes::kEdges);
  c.nonlinear = p.flag("Nonlinear");
  c.zero_edge_displacement = p.flag("Zero edge displacement");
  c.aero = choice(p, "Aerodynamic model", kAeroModelKinds);
  const bool potential = c.aero == AeroModelKind::Potential;
  c.piston_theory = choice(p, "Piston theory", kPistonTheories);
  c.thickness_ratio = p.real("Thickness ratio");

  AdmittanceOptions& adm = c.admittance;
  adm.set_ds = p.flag("Set delta s");
  adm.set_nsteps = p.flag("Set nr. of time steps");
  adm.ds = p.real("Delta s");
  adm.nsteps = p.integer("Number of time steps");
  // "If 'Set delta s' or 'Set nr. of time steps' is set to true this will automatically be done."
  adm.interpolate = p.flag("Interpolate adm. fcn.") || adm.set_ds || adm.set_nsteps;
  adm.interpolation = choice(p, "Interpolation type", kInterpolations);
  adm.interpolation_degree = p.integer("Interpolation degree");
  adm.overwrite = p.flag("Overwrite adm. fcn.");

  at_least("Mach number", c.mach, 1);
  if (c.aero == AeroModelKind::Piston && c.piston_theory != PistonTheory::Classical &&
      !(c.mach > 1)) {
    violate("Piston theory", fmt::format("'{}' needs Mach number > 1 (got {})",
                                         to_string(c.piston_theory), num(c.mach)));
  }
  if (!(c.thickness_ratio >= 0))
    violate("Thickness ratio", fmt::format("must be >= 0 (got {})", num(c.thickness_ratio)));
  if (potential && !(c.mach > 1)) {
    violate("Mach number",
            fmt::format("must be > 1 with Aerodynamic model = 'potential' (got {})", num(c.mach)));
  }
  if (!(c.poisson > -1 && c.poisson < 0.5)) {
    violate("Poisson ratio", fmt::format("must be > -1 and < 0.5 (got {})", num(c.poisson)));
  }
  between("Number of modes", c.modes_x, 1, modes::kMaxStreamwiseModes);
  between("Spanwise modes", c.modes_y, 1, modes::kMaxSpanwiseModes);
  greater("Delta tau", c.dtau, 0);
  if (!(c.max_tau >= c.dtau)) {
    violate("Max tau",
            fmt::format("must be >= Delta tau ({}) (got {})", num(c.dtau), num(c.max_tau)));
  }
  between("Integration order", c.integration_order, 1, 4);
  if (adm.set_ds) greater("Delta s", adm.ds, 0);
  if (adm.set_nsteps) at_least("Number of time steps", adm.nsteps, 1);
  at_least("Interpolation degree", adm.interpolation_degree, 1);

  // ---- Dimensioned values (eq. 5.2, 5.3)
  c.dimensioned = p.flag("Dimensioned values");
  DimensionalInput& d = c.dimensional;
  d.edge_a = p.real("Edge a");
  d.edge_b = p.real("Edge b");
  d.youngs_modulus = p.real("Youngs modulus");
  d.thickness = p.real("Thickness");
  d.structure_density = p.real("Structure density");
  d.fluid_density = p.real("Fluid density");
  d.pressure = p.real("Pressure");
  d.isentropic_exponent = p.real("Isentropic exponent");
  d.gas_constant = p.real("Gas constant");
  d.fluid_temperature = p.real("Fluid temperature");
  d.delta_t = p.real("Temperature difference");
  d.alpha = p.real("Thermal expansion");
  if (c.dimensioned) {
    const std::pair<const char*, double> inputs[] = {
        {"Edge a", d.edge_a},
        {"Edge b", d.edge_b},
        {"Youngs modulus", d.youngs_modulus},
        {"Thickness", d.thickness},
        {"Structure density", d.structure_density},
        {"Fluid density", d.fluid_density},
        {"Pressure", d.pressure},
        {"Isentropic exponent", d.isentropic_exponent},
        {"Gas constant", d.gas_constant},
        {"Fluid temperature", d.fluid_temperature},
    };
    for (const auto& [id, v] : inputs) {
      if (!(v > 0)) {
        violate(id, fmt::format("must be > 0 with Dimensioned values = .true. (got {})", num(v)));
      }
    }
    DerivedValues& x = c.derived;
    const double h = d.thickness, a = d.edge_a;
    x.bending_stiffness = d.youngs_modulus * h * h * h / (12.0 * (1.0 - c.poisson * c.poisson));
    x.mass_per_area = d.structure_density * h;
    x.speed_of_sound = std::sqrt(d.isentropic_exponent * d.gas_constant * d.fluid_temperature);
    x.velocity = c.mach * x.speed_of_sound;
    x.dynamic_pressure = 0.5 * d.fluid_density * x.velocity * x.velocity;
    x.time_scale = std::sqrt(x.mass_per_area * a * a * a * a / x.bending_stiffness);
    x.lambda = d.fluid_density * x.velocity * x.velocity * a * a * a / x.bending_stiffness;
    x.lambda_check =
        d.isentropic_exponent * c.mach * c.mach * d.pressure * a * a * a / x.bending_stiffness;
    x.mu = d.fluid_density * a / x.mass_per_area;
    x.aspect_ratio = a / d.edge_b;
    x.available = true;
    c.lambda = x.lambda;
    c.mu = x.mu;
    c.aspect_ratio = x.aspect_ratio;
    if (std::abs(x.lambda_check - x.lambda) > 0.01 * std::abs(x.lambda)) {
      const Entry e = p.get("Pressure");
      c.diagnostics.push_back(
          {Level::Warning, e.source == Source::File ? e.file : p.file(), e.line, "Pressure",
           fmt::format("kappa M^2 p a^3/D = {:.6g} differs from rho U^2 a^3/D = {:.6g} by "
                       "{:.3g}% (is p = rho R T?); lambda = rho U^2 a^3/D is used",
                       x.lambda_check, x.lambda,
                       100.0 * std::abs(x.lambda_check - x.lambda) / std::abs(x.lambda))});
    }
  }

  // ---- Thermal load (docs/input.md, "Thermal loads"): a uniform temperature rise of a panel
  // whose edges are restrained in-plane is the biaxial compression N = -E h alpha Delta T /
  // (1 - nu), i.e. N a^2/D = -R_T, added to the given pre-stress. A Delta T that would have no
  // effect, or two thermal inputs, are errors: a given value is never dropped. (By value, not by
  // source: a stored case read back from a history has every identifier set.)
  {
    c.thermal_load = p.real("Thermal load");
    const double dT = d.delta_t, alpha = d.alpha;
    if (dT != 0.0) {
      if (!c.dimensioned) {
        violate("Temperature difference",
                fmt::format("needs Dimensioned values = .true. (otherwise give the "
                            "non-dimensional Thermal load) (got {})",
                            num(dT)));
      } else if (c.thermal_load != 0.0) {
        violate("Thermal load",
                fmt::format("give either Thermal load or Temperature difference with Thermal "
                            "expansion, not both (got {} and {} K)",
                            num(c.thermal_load), num(dT)));
      } else if (!(alpha > 0.0)) {
        violate("Thermal expansion",
                fmt::format("must be > 0 with a Temperature difference (got {})", num(alpha)));
      } else {
        const double aoh = d.edge_a / d.thickness;
        c.thermal_load = 12.0 * (1.0 + c.poisson) * alpha * dT * aoh * aoh;
      }
    } else if (alpha < 0.0) {
      violate("Thermal expansion", fmt::format("must be >= 0 (got {})", num(alpha)));
    }
    c.prestress_x -= c.thermal_load;
    c.prestress_y -= c.thermal_load;
  }

  at_least("Aspect ratio", c.aspect_ratio, 0);
  if (c.aspect_ratio == 0 && c.modes_y != 1) {
    violate("Spanwise modes",
            fmt::format("must be 1 for the 2-D panel (Aspect ratio = 0) (got {})", c.modes_y));
  }
  at_least("Lambda", c.lambda, 0);
  at_least("Density ratio", c.mu, 0);
  if (potential && !(c.mu > 0)) {
    violate("Density ratio",
            fmt::format("must be > 0 with Aerodynamic model = 'potential' (got {})", num(c.mu)));
  }

  // ---- Third-order piston theory: h/a (its nonlinear terms scale with w/a = (h/a) W) and the
  // ratio of specific heats (`Isentropic exponent`, default 1.4)
  c.piston_gamma = d.isentropic_exponent;
  if (c.aero == AeroModelKind::Piston && c.piston_theory == PistonTheory::ThirdOrder) {
    if (c.thickness_ratio == 0 && c.dimensioned && d.edge_a > 0)
      c.thickness_ratio = d.thickness / d.edge_a;
    if (!(c.thickness_ratio > 0))
      violate("Thickness ratio",
              "must be > 0 with Piston theory = 'third-order' (or Dimensioned values = .true. "
              "with Thickness and Edge a)");
    if (!(c.piston_gamma > 1))
      violate("Isentropic exponent",
              fmt::format("must be > 1 with Piston theory = 'third-order' (got {})",
                          num(c.piston_gamma)));
  }

  // ---- Initial conditions
  const int total = c.total_modes();
  c.q0.assign(static_cast<std::size_t>(total), 0.0);
  c.qdot0.assign(static_cast<std::size_t>(total), 0.0);
  const std::pair<const char*, std::vector<double>*> initial[] = {
      {"Initial displ. (k)", &c.q0}, {"Initial velocity (k)", &c.qdot0}};
  for (const auto& [id, target] : initial) {
    for (const Entry* e : p.indexed(id)) {
      if (e->index <= total) {
        (*target)[static_cast<std::size_t>(e->index - 1)] = std::get<double>(e->value);
      } else {
        c.diagnostics.push_back(
            {Level::Warning, e->file, e->line, e->identifier,
             fmt::format("mode {} does not exist (Number of modes x Spanwise modes = {}); ignored",
                         e->index, total)});
      }
    }
  }

  // ---- Iteration
  IterationOptions& it = c.iteration;
  it.enabled = p.flag("Iteration status");
  it.parameter = p.text("Iteration parameter");
  it.increment = p.real("Iteration increment");
  it.multiply = p.flag("Multiplication");
  it.limit = p.real("Iteration limit");
  if (it.enabled) {
    check_study_parameter("Iteration parameter", it.parameter, c.dimensioned, p);
    if (it.increment == 0) violate("Iteration increment", "must be != 0 (got 0)");
    if (it.multiply && !(it.increment > 0)) {
      violate("Iteration increment",
              fmt::format("must be > 0 with Multiplication = .true. (got {})", num(it.increment)));
    }
    if (it.multiply && it.increment == 1) {
      violate("Iteration increment", "must be != 1 with Multiplication = .true. (got 1)");
    }
  }

  // ---- Solution analysis
  AnalysisOptions& an = c.analysis;
  an.enabled = p.flag("Analyse solution");
  an.point = p.integer("Analyse sol. at point");
  an.compare_slopes = p.flag("Compare slopes");
  an.values_to_compare = p.integer("No. of values to comp.");
  an.min_stable_amplitudes = p.integer("Min. stable amplitudes");
  an.max_deviation = p.real("Max. allowed deviation");
  an.max_amplitude_fluctuation = p.real("Max. amp. fluctuation");
  an.start_tau = p.real("Start analyse at tau");
  an.skip_until_tau = p.real("Skip until tau");
  an.skipped_amplitudes = p.integer("Nr. of skipped amp.");
  an.start_attempt[0] = p.integer("Start 1st attempt at");
  an.start_attempt[1] = p.integer("Start 2nd attempt at");
  an.start_attempt[2] = p.integer("Start 3rd attempt at");
  an.stop_at = p.integer("Stop analysis at");
  an.increment = p.integer("Analysis increment");

  // ---- Plot options
  c.plot_solution = p.flag("Plot solution");
  c.plot_surface = p.flag("Plot surface solution");
  c.plot_admittance = p.flag("Plot adm. fcn.");
  c.plot_b = p.flag("Plot B");
  c.plot_amplitudes = p.flag("Plot amplitudes");
  c.plot_results = p.flag("Plot results");
  c.write_tecplot_header = p.flag("Write tecplot header");
  c.plot_points = p.integer("Plot points");
  c.plot_modal_participation = p.flag("Plot modal particip.");
  at_least("Plot points", c.plot_points, 1);
  if (an.enabled) {
    if (!(an.point >= 1 && an.point <= c.plot_points)) {
      violate("Analyse sol. at point",
              fmt::format("must be >= 1 and <= Plot points ({}) with Analyse solution = .true. "
                          "(got {})",
                          c.plot_points, an.point));
    }
    at_least("No. of values to comp.", an.values_to_compare, 1);
    at_least("Min. stable amplitudes", an.min_stable_amplitudes, 1);
    greater("Max. allowed deviation", an.max_deviation, 0);
    greater("Max. amp. fluctuation", an.max_amplitude_fluctuation, 0);
    at_least("Skip until tau", an.skip_until_tau, 0);
    at_least("Nr. of skipped amp.", an.skipped_amplitudes, 0);
    at_least("Analysis increment", an.increment, 1);
  }

  // ---- Automatic identification of the critical value
  AdjustmentOptions& adj = c.adjustment;
  adj.enabled = p.flag("Automatic adjustment");
  adj.parameter = p.text("Adjustment parameter");
  adj.lower = p.real("Lower range value");
  adj.upper = p.real("Upper range value");
  adj.expand_upper_by = p.real("Expand upper range by");
  adj.keep_interim = p.flag("Keep interim solutions");
  adj.precision = p.real("Range precision");
  adj.max_steps = p.integer("Max. adjustment steps");
  if (adj.enabled) {
    check_study_parameter("Adjustment parameter", adj.parameter, c.dimensioned, p);
    if (!(adj.lower < adj.upper)) {
      violate("Lower range value", fmt::format("must be < Upper range value ({}) (got {})",
                                               num(adj.upper), num(adj.lower)));
    }
    greater("Range precision", adj.precision, 0);
    at_least("Max. adjustment steps", adj.max_steps, 1);
    at_least("Expand upper range by", adj.expand_upper_by, 0);
  }

  // ---- Trajectory
  TrajectoryOptions& tr = c.trajectory;
  tr.enabled = p.flag("Compute trajectory");
  tr.file = p.text("Trajectory file");
  tr.first_data_line = p.integer("1st line of data");
  tr.polynomial_interpolation = p.flag("Polyn. interpolation");
  tr.dimensional = p.text("Trajectory units") == "dimensional";
  tr.atmosphere = p.text("Trajectory pressure") == "atmosphere";
  tr.static_pressure = tr.atmosphere || p.text("Trajectory pressure") == "static";
  tr.a3_over_d_factor = p.real("Trajectory a3/D factor");
  tr.edge_a = d.edge_a;
  tr.youngs_modulus = d.youngs_modulus;
  tr.thickness = d.thickness;
  tr.structure_density = d.structure_density;
  tr.isentropic_exponent = d.isentropic_exponent;
  if (tr.enabled) {
    if (tr.file.empty())
      violate("Trajectory file", "must not be empty with Compute trajectory = .true.");
    at_least("1st line of data", tr.first_data_line, 1);
    greater("Trajectory a3/D factor", tr.a3_over_d_factor, 0);
    if (tr.dimensional) {
      const std::pair<const char*, double> need[] = {{"Edge a", d.edge_a},
                                                     {"Youngs modulus", d.youngs_modulus},
                                                     {"Thickness", d.thickness},
                                                     {"Structure density", d.structure_density}};
      for (const auto& [id, v] : need)
        if (!(v > 0))
          violate(id, fmt::format("must be > 0 with Trajectory units = 'dimensional' (got {})",
                                  num(v)));
      if (tr.static_pressure && !(d.isentropic_exponent > 0))
        violate("Isentropic exponent",
                fmt::format("must be > 0 with Trajectory pressure = '{}' (got {})",
                            tr.atmosphere ? "atmosphere" : "static", num(d.isentropic_exponent)));
    } else if (tr.atmosphere) {
      violate("Trajectory pressure",
              "'atmosphere' needs Trajectory units = 'dimensional' (rows t, M, rho, p)");
    }
  }

  // ---- Surface deformations
  SurfaceOptions& sf = c.surface;
  sf.period = p.integer("Surface plot period");
  sf.start_tau = p.real("Start surface solution");
  sf.elements_x = p.integer("No. of elements in x");
  sf.elements_y = p.integer("No. of elements in y");
  sf.scaling = p.real("Scaling");
  const int periods = p.integer("No. of plot periods");
  at_least("No. of elements in x", sf.elements_x, 1);
  at_least("No. of elements in y", sf.elements_y, 1);
  between("No. of plot periods", periods, 0, kMaxPlotPeriods);
  for (int k = 1; k <= periods; ++k) {
    const std::string start_id = fmt::format("Start surface plot({})", k);
    const std::string end_id = fmt::format("End surface plot({})", k);
    sf.windows.push_back({p.real(start_id), p.real(end_id)});
  }
  if (c.plot_surface) {
    at_least("Surface plot period", sf.period, 1);
    for (int k = 1; k <= periods; ++k) {
      const SurfaceWindow& w = sf.windows[static_cast<std::size_t>(k - 1)];
      if (!(w.end >= w.start)) {
        violate(fmt::format("End surface plot({})", k),
                fmt::format("must be >= Start surface plot({}) ({}) (got {})", k, num(w.start),
                            num(w.end)));
      }
    }
  }
  return c;
}

std::string value_location(const ParameterSet& p, std::string_view identifier,
                           const std::string& file) {
  const Entry* entry = p.find(identifier);
  if (entry && entry->source == Source::File && entry->line > 0)
    return fmt::format("{}:{}", entry->file, entry->line);
  if (entry && entry->source == Source::Override) return "--set";
  if (entry && entry->source == Source::Default) return file + " (default value)";
  return file;
}

Case build_case_located(const ParameterSet& p, const std::string& file) {
  try {
    return build_case(p);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Input) throw;
    // The rule names its identifier as the subject: the location is where that value came from
    // (its file and line; else "--set" or "<file> (default value)").
    const Entry* entry = e.subject().empty() ? nullptr : p.find(e.subject());
    if (entry && entry->source == Source::File && entry->line > 0)
      throw e.located({entry->file, entry->line});
    throw e.located({entry ? value_location(p, e.subject(), file) : file});
  }
}

}  // namespace taifun::input
