#pragma once
// The typed, validated case built from a ParameterSet. build_case checks every rule before any
// work is done and throws Error(ErrorKind::Input, "<identifier>", "<rule>") on the first
// violation, e.g. "Mach number: must be >= 1 (got 0.8)". With "Dimensioned values = .true." the
// SI inputs are converted to lambda, mu and a/b (thesis eq. 5.2, 5.3).
#include <array>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "input/parameters.hpp"
#include "modes/edge.hpp"

namespace taifun::input {

// The Choice identifiers' values (the edge condition is modes::Edge). Each has its array of
// every value and a to_string written as a switch (-Wswitch names an unhandled new value);
// the registry's words are made from them by the field's binding (registry.cpp), which maps a
// word back by the same array, so a word and its value cannot drift apart (input_choices_test).
enum class AeroModelKind { None, Piston, Potential };           // Aerodynamic model
enum class PistonTheory { Classical, Supersonic, ThirdOrder };  // Piston theory
enum class Interpolation { Linear, Polynomic };                 // Interpolation type
enum class IntegrationMethod { AdamsBashforth, Exponential };   // Integration method
inline constexpr std::array<AeroModelKind, 3> kAeroModelKinds = {
    AeroModelKind::Potential, AeroModelKind::Piston, AeroModelKind::None};
inline constexpr std::array<PistonTheory, 3> kPistonTheories = {
    PistonTheory::Classical, PistonTheory::Supersonic, PistonTheory::ThirdOrder};
inline constexpr std::array<Interpolation, 2> kInterpolations = {Interpolation::Linear,
                                                                 Interpolation::Polynomic};
inline constexpr std::array<IntegrationMethod, 2> kIntegrationMethods = {
    IntegrationMethod::AdamsBashforth, IntegrationMethod::Exponential};

struct AdmittanceOptions {
  bool set_ds = false;       // Set delta s
  bool set_nsteps = false;   // Set nr. of time steps
  double ds = 0.001;         // Delta s
  int nsteps = 1000;         // Number of time steps
  bool interpolate = false;  // Interpolate adm. fcn. (forced on by set_ds / set_nsteps)
  Interpolation interpolation = Interpolation::Polynomic;  // Interpolation type
  int interpolation_degree = 3;                            // Interpolation degree
  bool overwrite = false;                                  // Overwrite adm. fcn.
};

struct DimensionalInput {          // SI units, used only when Case::dimensioned
  double edge_a = 0;               // Edge a [m]
  double edge_b = 0;               // Edge b [m]
  double youngs_modulus = 0;       // Youngs modulus [Pa]
  double thickness = 0;            // Thickness [m]
  double structure_density = 0;    // Structure density [kg/m^3]
  double fluid_density = 0;        // Fluid density [kg/m^3]
  double pressure = 0;             // Pressure [Pa]
  double isentropic_exponent = 0;  // Isentropic exponent [-]
  double gas_constant = 0;         // Gas constant [J/(kg K)]
  double fluid_temperature = 0;    // Fluid temperature [K]
  double delta_t = 0;              // Temperature difference Delta T [K]
  double alpha = 0;                // Thermal expansion alpha [1/K]
};

struct DerivedValues {  // filled only when Case::dimensioned
  bool available = false;
  double bending_stiffness = 0;  // D = E h^3 / (12 (1 - nu^2))  [N m]
  double mass_per_area = 0;      // m = rho_m h                   [kg/m^2]
  double speed_of_sound = 0;     // c = sqrt(kappa R T)           [m/s]
  double velocity = 0;           // U = M c                       [m/s]
  double dynamic_pressure = 0;   // q = rho U^2 / 2               [Pa]
  double time_scale = 0;         // t0 = sqrt(m a^4 / D): seconds per unit tau [s]
  double lambda = 0;             // rho U^2 a^3 / D               [-]
  double lambda_check = 0;       // kappa M^2 p a^3 / D (eq. 5.2) [-]
  double mu = 0;                 // rho a / m                     [-]
  double aspect_ratio = 0;       // a / b                         [-]
};

struct NamedValue {
  std::string name;
  double value;
  std::string unit;
};

struct IterationOptions {
  bool enabled = false;              // Iteration status
  std::string parameter = "Lambda";  // Iteration parameter (canonical identifier)
  double increment = 5;              // Iteration increment
  bool multiply = false;             // Multiplication
  double limit = 550;                // Iteration limit
};

struct AnalysisOptions {
  bool enabled = false;                      // Analyse solution
  int point = 2;                             // Analyse sol. at point (1-based plot point)
  bool compare_slopes = false;               // Compare slopes
  int values_to_compare = 5;                 // No. of values to comp.
  int min_stable_amplitudes = 100;           // Min. stable amplitudes
  double max_deviation = 0.0005;             // Max. allowed deviation
  double max_amplitude_fluctuation = 0.001;  // Max. amp. fluctuation
  double start_tau = 15;                     // Start analyse at tau
  double skip_until_tau = 5;                 // Skip until tau
  int skipped_amplitudes = 0;                // Nr. of skipped amp.
  int start_attempt[3] = {5, 10, 15};        // Start 1st/2nd/3rd attempt at
  int stop_at = 500;                         // Stop analysis at
  int increment = 500;                       // Analysis increment
  // With the analysis on, Max tau does not end an unidentified run (run_end_tau). A study
  // that classifies runs the user did not ask to analyse clears this: they end at Max tau.
  bool continue_past_max_tau = true;
};

struct AdjustmentOptions {
  bool enabled = false;              // Automatic adjustment
  std::string parameter = "Lambda";  // Adjustment parameter (canonical identifier)
  double lower = 485;                // Lower range value
  double upper = 500;                // Upper range value
  double expand_upper_by = 10;       // Expand upper range by
  bool keep_interim = true;          // Keep interim solutions
  double precision = 0.5;            // Range precision
  int max_steps = 50;                // Max. adjustment steps
};

struct TrajectoryOptions {
  bool enabled = false;                  // Compute trajectory
  std::string file;                      // Trajectory file (as given)
  int first_data_line = 6;               // 1st line of data
  bool polynomial_interpolation = true;  // Polyn. interpolation
  bool dimensional = false;              // Trajectory units = 'dimensional'
  bool static_pressure = false;          // Trajectory pressure = 'static' (or 'atmosphere')
  bool atmosphere = false;               // Trajectory pressure = 'atmosphere': t, M, rho, p
  double a3_over_d_factor = 1.0;         // Trajectory a3/D factor
  // Dimensional trajectories: the panel's SI data (from the Dimensioned values section).
  double edge_a = 0, youngs_modulus = 0, thickness = 0, structure_density = 0;
  double isentropic_exponent = 0;
};

struct SurfaceWindow {
  double start = 0;  // Start surface plot(k)
  double end = 0;    // End surface plot(k)
};

struct SurfaceOptions {
  int period = 1;                      // Surface plot period
  double start_tau = 0;                // Start surface solution
  int elements_x = 50;                 // No. of elements in x
  int elements_y = 50;                 // No. of elements in y
  double scaling = 1;                  // Scaling
  std::vector<SurfaceWindow> windows;  // size = No. of plot periods
};

struct Case {
  // Flow and structure (non-dimensional; overwritten by the conversion when dimensioned).
  double mach = 0;
  double aspect_ratio = 0;  // a/b; 0 = exact 2-D panel
  double lambda = 0;
  double mu = 0;  // Density ratio
  double poisson = 0;
  int modes_x = 0;  // Number of modes
  int modes_y = 1;  // Spanwise modes
  double static_pressure = 0;
  double cavity_pressure = 0;
  // In-plane pre-stress N a^2/D actually applied: `Pre-stress Rx/Ry` minus thermal_load.
  double prestress_x = 0;
  double prestress_y = 0;
  // R_T = 12 (1 + nu) alpha Delta T (a/h)^2 (`Thermal load`, or from `Temperature difference`
  // and `Thermal expansion` when dimensioned), already included in prestress_x/y.
  double thermal_load = 0;
  double structural_damping = 0;
  double dtau = 0;
  double max_tau = 0;
  int integration_order = 4;
  IntegrationMethod integration_method = IntegrationMethod::Exponential;
  modes::Edge bc = modes::Edge::Clamped;
  bool nonlinear = true;
  bool zero_edge_displacement = false;
  AeroModelKind aero = AeroModelKind::Potential;
  PistonTheory piston_theory = PistonTheory::Classical;  // Piston theory
  double thickness_ratio = 0;  // h/a (Thickness ratio, or Thickness/Edge a when dimensioned)
  double piston_gamma = 1.4;   // ratio of specific heats of third-order piston theory
  AdmittanceOptions admittance;

  // Initial conditions, size modes_x * modes_y, index k-1 for "(k)".
  std::vector<double> q0, qdot0;

  // Dimensioned input and what was derived from it.
  bool dimensioned = false;
  DimensionalInput dimensional;
  DerivedValues derived;

  // Studies.
  IterationOptions iteration;
  AnalysisOptions analysis;
  AdjustmentOptions adjustment;
  TrajectoryOptions trajectory;

  // Output.
  int plot_points = 3;
  bool plot_solution = true, plot_modal_participation = false, plot_surface = false,
       plot_admittance = false, plot_b = false, plot_amplitudes = false, plot_results = false,
       write_tecplot_header = true, output_to_shell = true, output_to_file = true;
  std::string output_folder;
  SurfaceOptions surface;

  // Warnings found while building (ignored initial conditions, lambda check, ...).
  std::vector<Diagnostic> diagnostics;

  int total_modes() const { return modes_x * modes_y; }
  // The latest tau a run of this case can reach (docs/analysis.md, "When an analysed run
  // ends"): Max tau; with Analyse solution (constant flow) the run goes on past Max tau until
  // the analysis identifies the motion or gives up, at most to analysis_tau_cap().
  double run_end_tau() const;
  // max(Max tau, Start analyse at tau, Skip until tau + (Nr. of skipped amp. + Stop analysis
  // at) T_ref), T_ref = 2 pi / (pi^2 (1 + r^2)) the period of the lowest pinned bending mode
  // (a lower bound of every panel's lowest natural frequency without pre-stress).
  double analysis_tau_cap() const;
  // The extension applies: Analyse solution on, constant flow, continue_past_max_tau.
  bool analysis_extends_run() const;
  // The derived values as name/value/unit triples for the log and the output file; empty
  // unless dimensioned.
  std::vector<NamedValue> derived_values() const;
};

// Validates and converts. Throws Error(ErrorKind::Input, identifier, rule) on a violation.
Case build_case(const ParameterSet& parameters);

// As build_case, but the error also names where the offending value came from:
// "<file>:<line>: <identifier>: <rule>", "--set: ...", or "<file> (default value): ...".
Case build_case_located(const ParameterSet& parameters, const std::string& file);

// Where the value of an identifier came from, for error messages: {case.inp, 12}, "--set",
// "case.inp (default value)", or `file` when the identifier is not known (or empty).
SourceLocation value_location(const ParameterSet& parameters, std::string_view identifier,
                              const std::string& file);

// Largest "No. of plot periods" (surface windows): each is two look-ups and a window.
inline constexpr int kMaxPlotPeriods = 10000;

std::string_view to_string(AeroModelKind aero);        // "none", "piston", "potential"
std::string_view to_string(PistonTheory theory);       // "classical", "supersonic", "third-order"
std::string_view to_string(Interpolation kind);        // "linear", "polynomic"
std::string_view to_string(IntegrationMethod method);  // "adams-bashforth", "exponential"

// The words of every value of a Choice enumeration, in the array's order (the registry's
// choices of its identifier).
template <class E, std::size_t N>
std::vector<std::string> choice_words(const std::array<E, N>& all) {
  std::vector<std::string> words;
  for (E e : all) words.emplace_back(to_string(e));
  return words;
}

}  // namespace taifun::input
