// The input converted once: the legacy file's case (input/detail/case.hpp) mapped to the
// components' configurations (input/config.hpp), and the configurations' own rules.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "aero/potential_flow.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/detail/case.hpp"
#include "input/registry.hpp"

namespace taifun::input {

namespace {

[[noreturn]] void bad(const char* field, const std::string& rule) {
  throw Error(ErrorKind::Input, field, rule);
}

structure::PlateSpec plate_of(const Case& c) {
  structure::PlateSpec s;
  s.model = c.plate_model;
  s.edges = c.bc;
  s.stiffness_x = c.bc == modes::Edge::Elastic ? c.stiffness_x : 0.0;
  s.stiffness_y = c.bc == modes::Edge::Elastic && c.aspect_ratio > 0.0 ? c.stiffness_y : 0.0;
  s.aspect_ratio = c.aspect_ratio;
  s.modes_x = c.modes_x;
  s.modes_y = c.modes_y;
  s.poisson = c.poisson;
  s.laminate = c.laminate_stiffness;
  s.nonlinear = c.nonlinear;
  s.immovable_edges = c.zero_edge_displacement;
  s.prestress_x = c.prestress_x;
  s.prestress_y = c.prestress_y;
  // Both pressure inputs are uniform loads P = dp a^4/(D h), positive in +w.
  s.pressure = c.static_pressure + c.cavity_pressure;
  s.damping = c.structural_damping;
  s.modal_damping = c.mode_damping;
  return s;
}

aero::AeroSpec aero_of(const Case& c) {
  aero::AeroSpec a;
  a.kind = c.aero;
  a.flow = {c.mach, c.lambda, c.mu};
  a.piston.theory = c.piston_theory;
  a.piston.gamma = c.piston_gamma;
  a.piston.thickness_ratio = c.thickness_ratio;
  a.piston.flow_angle = c.flow_angle;
  a.potential.dtau = c.dtau;
  a.potential.interpolation = c.admittance.interpolation;
  a.potential.interpolation_nodes = c.admittance.interpolation_degree;
  a.table.set_ds = c.admittance.set_ds;
  a.table.ds = c.admittance.ds;
  a.table.set_nsteps = c.admittance.set_nsteps;
  a.table.nsteps = c.admittance.nsteps;
  return a;
}

integrate::IntegratorOptions integrator_of(const Case& c) {
  integrate::IntegratorOptions o;
  o.dtau = c.dtau;
  o.max_tau = c.max_tau;
  o.order = c.integration_order;
  o.method = c.integration_method;
  return o;
}

OutputConfig output_of(const Case& c) {
  OutputConfig o;
  o.output_folder = c.output_folder;
  o.output_to_shell = c.output_to_shell;
  o.output_to_file = c.output_to_file;
  o.plot_points = c.plot_points;
  o.plot_solution = c.plot_solution;
  o.plot_modal_participation = c.plot_modal_participation;
  o.plot_surface = c.plot_surface;
  o.plot_admittance = c.plot_admittance;
  o.plot_b = c.plot_b;
  o.plot_amplitudes = c.plot_amplitudes;
  o.plot_results = c.plot_results;
  o.write_tecplot_header = c.write_tecplot_header;
  o.surface = c.surface;
  return o;
}

// The SI scales of a dimensioned case (input/physical_scales.hpp).
PhysicalScales scales_of(const Case& c) {
  PhysicalScales s;
  if (!c.dimensioned || !c.derived.available) return s;
  s.available = true;
  s.thickness = c.dimensional.thickness;
  s.edge_a = c.dimensional.edge_a;
  s.edge_b = c.aspect_ratio == 0.0 ? 0.0 : c.dimensional.edge_b;
  s.time_scale = c.derived.time_scale;
  s.bending_stiffness = c.derived.bending_stiffness;
  s.mass_per_area = c.derived.mass_per_area;
  s.fluid_density = c.derived.fluid_density;
  s.speed_of_sound = c.derived.speed_of_sound;
  return s;
}

TrajectoryOptions trajectory_of(const Case& c, const structure::PlateSpec& plate) {
  TrajectoryOptions t = c.trajectory;
  if (t.dimensional) {
    structure::PlateMaterial m;
    m.youngs_modulus = t.youngs_modulus;
    m.thickness = t.thickness;
    m.poisson = plate.poisson;
    m.laminate = c.laminate_from_plies ? &c.laminate_si : nullptr;
    t.bending_stiffness = structure::bending_stiffness(plate, m);
  }
  return t;
}

}  // namespace

namespace {

// The input identifier of a component's field, for an error of a component's validate(): the
// registry row whose binding is that field ("n_slopes" -> "No. of values to comp.",
// "iteration.increment" -> "Iteration increment"); the subject itself when none is.
std::string identifier_of(const std::string& subject) {
  if (find_identifier(subject).spec) return subject;
  for (const ParameterSpec& s : registry()) {
    const std::string& f = s.binding.field;
    if (f == subject || (f.size() > subject.size() + 1 && f.ends_with("." + subject)))
      return s.identifier;
  }
  return subject;
}

}  // namespace

Configuration configure(const Case& c) {
  Configuration cfg;
  cfg.plate = plate_of(c);
  if (c.laminate_from_plies) {
    cfg.laminate = c.laminate;
    cfg.laminate_si = c.laminate_si;
  }
  cfg.aero = aero_of(c);
  cfg.integrator = integrator_of(c);
  cfg.dtau_auto = c.dtau_auto;
  cfg.initial = {c.q0, c.qdot0};
  cfg.analysis = c.analysis;
  cfg.output = output_of(c);
  cfg.study = {c.iteration, c.adjustment};
  cfg.trajectory = trajectory_of(c, cfg.plate);
  cfg.derived = c.derived_values();
  cfg.si = scales_of(c);
  try {
    cfg.validate();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Input) throw;
    throw Error(ErrorKind::Input, identifier_of(e.subject()), e.reason(), e.location());
  }
  return cfg;
}

Configuration configure(const ParameterSet& parameters) {
  return configure(build_case(parameters));
}

Configuration configure_located(const ParameterSet& parameters, const std::string& file) {
  const Case c = build_case_located(parameters, file);
  try {
    return configure(c);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Input) throw;
    throw e.located(value_location(parameters, e.subject(), file));
  }
}

aero::AdmittanceSpec admittance_spec(const Configuration& c) {
  aero::AdmittanceSpec s;
  static_cast<modes::Basis&>(s) = c.plate.basis();
  s.mach = c.aero.flow.mach;
  s.flow_angle = c.aero.piston.flow_angle;  // Flow angle: one direction for every model
  // Delta tau = 'auto' before the run chose it: no grid (NaN; a table of it is refused, "ds must
  // be > 0"); the kernels' users (the p-method) set their own.
  s.ds = c.aero.table.set_ds      ? c.aero.table.ds
         : !c.dtau_resolved()     ? std::numeric_limits<double>::quiet_NaN()
                                  : aero::aerodynamic_step(c.integrator.dtau, c.aero.flow);
  s.nsteps = c.aero.table.set_nsteps ? c.aero.table.nsteps : 0;
  return s;
}

// ---- The configurations' own rules (the input's identifiers already checked them; these
// hold for a configuration made in code too).

void AnalysisConfig::validate() const {
  if (!enabled) return;
  if (increment < 1) bad("analysis.increment", fmt::format("must be >= 1 (got {})", increment));
  if (point < 1) bad("analysis.point", fmt::format("must be >= 1 (got {})", point));
  options.validate();
}

void StudyConfig::validate() const {
  if (iteration.enabled) {
    if (iteration.increment == 0) bad("iteration.increment", "must be != 0 (got 0)");
    if (iteration.multiply && !(iteration.increment > 0 && iteration.increment != 1))
      bad("iteration.increment",
          fmt::format("must be > 0 and != 1 when multiplying (got {})", iteration.increment));
  }
  if (adjustment.enabled) {
    if (!(adjustment.lower < adjustment.upper))
      bad("adjustment.lower", fmt::format("must be < upper = {} (got {})", adjustment.upper,
                                          adjustment.lower));
    if (!(adjustment.precision > 0))
      bad("adjustment.precision", fmt::format("must be > 0 (got {})", adjustment.precision));
    if (adjustment.max_steps < 1)
      bad("adjustment.max_steps", fmt::format("must be >= 1 (got {})", adjustment.max_steps));
  }
}

void TrajectoryOptions::validate() const {
  if (!enabled) return;
  if (file.empty()) bad("file", "must not be empty");
  if (first_data_line < 1)
    bad("first_data_line", fmt::format("must be >= 1 (got {})", first_data_line));
  if (!(a3_over_d_factor > 0))
    bad("a3_over_d_factor", fmt::format("must be > 0 (got {})", a3_over_d_factor));
  if (dimensional && !(bending_stiffness > 0))
    bad("bending_stiffness",
        fmt::format("must be > 0 for dimensional trajectories (got {})", bending_stiffness));
}

void OutputConfig::validate() const {
  if (plot_points < 1) bad("plot_points", fmt::format("must be >= 1 (got {})", plot_points));
  if (surface.elements_x < 1 || surface.elements_y < 1)
    bad("surface.elements_x", fmt::format("the grid must be at least 1 x 1 (got {} x {})",
                                          surface.elements_x, surface.elements_y));
  if (plot_surface && surface.period < 1)
    bad("surface.period", fmt::format("must be >= 1 (got {})", surface.period));
}

void Configuration::validate() const {
  plate.validate();
  {
    // Delta tau = 'auto' before the run chose it: the other rules of the two options.
    aero::AeroSpec a = aero;
    integrate::IntegratorOptions i = integrator;
    if (dtau_auto && !dtau_resolved()) a.potential.dtau = i.dtau = std::max(i.max_tau, 1.0);
    a.validate();
    i.validate();
  }
  analysis.validate();
  output.validate();
  study.validate();
  trajectory.validate();
  if (analysis.enabled && analysis.point > output.plot_points)
    bad("analysis.point", fmt::format("must be <= plot points ({}) (got {})", output.plot_points,
                                      analysis.point));
  const std::size_t n = static_cast<std::size_t>(plate.size());
  if (initial.q0.size() != n || initial.qdot0.size() != n)
    bad("initial", fmt::format("needs {} displacements and velocities (got {} and {})", n,
                               initial.q0.size(), initial.qdot0.size()));
}

bool Configuration::analysis_extends_run() const {
  return analysis.enabled && analysis.continue_past_max_tau && !trajectory.enabled;
}

double Configuration::analysis_tau_cap() const {
  // Stop analysis at counts amplitudes, one per cycle, after Skip until tau and the skipped
  // amplitudes. The plate model's bound of its longest period (its lowest frequency without
  // pre-stress; clamped edges and tension raise the frequency) leaves room for the Stop
  // analysis at cycles; only a motion that does not oscillate (or a compressed panel) reaches
  // the cap.
  const analysis::Options& o = analysis.options;
  const double period = structure::longest_period_bound(plate);
  const double cycles = static_cast<double>(o.n_skipped_amplitudes) + o.stop_analysis_at;
  return std::max(
      {integrator.max_tau, o.start_analyse_at_tau, o.skip_until_tau + cycles * period});
}

double Configuration::run_end_tau() const {
  return analysis_extends_run() ? analysis_tau_cap() : integrator.max_tau;
}

}  // namespace taifun::input
