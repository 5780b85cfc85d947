#pragma once
// The input file's own shape (internal to input): the typed case built from a ParameterSet by
// the registry's bindings, before it is converted into the components' configurations
// (input/config.hpp, configure). build_case checks every rule before any work is done and
// throws Error(ErrorKind::Input, "<identifier>", "<rule>") on the first violation, e.g.
// "Mach number: must be >= 1 (got 0.8)". With "Dimensioned values = .true." the SI inputs are
// converted to lambda, mu and a/b (thesis eq. 5.2, 5.3). No file outside lib/input includes
// this header (the include checker refuses input/detail/ elsewhere; tests may).
//
// The Choice identifiers bind the components' own enumerations (aero::ModelKind,
// aero::PistonTheory, aero::KernelInterpolation, integrate::Method, modes::Edge): each has its
// array of every value and a to_string written as a switch, and the registry's words are made
// from them (registry.cpp), so a word and its value cannot drift apart (input_choices_test).
#include <array>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/kinds.hpp"
#include "aero/potential_flow.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "modes/edge.hpp"
#include "structure/plate.hpp"

namespace taifun::input {

// Every member of Case is set by the registry's rows (build_case); the registry states each
// default, or takes it from the component that owns the value (Poisson ratio: PlateSpec, the
// analysis options: analysis::Options, Interpolation degree: aero::PotentialFlowOptions); the
// other initial values below are not defaults.
struct AdmittanceOptions {
  bool set_ds = false;      // Set delta s
  bool set_nsteps = false;  // Set nr. of time steps
  double ds = 0;            // Delta s
  int nsteps = 0;           // Number of time steps
  bool interpolate = false;  // Interpolate adm. fcn. (forced on by set_ds / set_nsteps)
  aero::KernelInterpolation interpolation{};  // Interpolation type
  // Interpolation degree; its default: aero::PotentialFlowOptions' (registry)
  int interpolation_degree = aero::PotentialFlowOptions{}.interpolation_nodes;
  bool overwrite = false;                     // Overwrite adm. fcn.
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
  // Flight condition: 'temperature' (Fluid density, Pressure, Fluid temperature: c =
  // sqrt(kappa R T)), 'speed of sound' (Fluid density, Pressure, Speed of sound) or 'altitude'
  // (rho, p, T and c of the 1976 U.S. Standard Atmosphere at Altitude).
  std::string flight_condition;
  double speed_of_sound = 0;       // Speed of sound c [m/s] ('speed of sound')
  double altitude = 0;             // Altitude Z [m], geometric ('altitude')
  double dynamic_pressure = 0;     // Dynamic pressure q [Pa] (0: rho (M c)^2 / 2)
  double flow_speed = 0;           // Flow speed U [m/s] (0: M c)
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
  double fluid_density = 0;      // rho of the flight condition   [kg/m^3]
  double pressure = 0;           // p of the flight condition     [Pa]
  double temperature = 0;        // T of the flight condition     [K]
};

struct Case {
  // Flow and structure (non-dimensional; overwritten by the conversion when dimensioned).
  double mach = 0;
  double aspect_ratio = 0;  // a/b; 0 = exact 2-D panel
  double lambda = 0;
  double mu = 0;  // Density ratio
  double poisson = structure::PlateSpec{}.poisson;  // its default: the plate's (registry)
  // The structural model (Plate model; structure/models.hpp).
  structure::ModelKind plate_model = structure::ModelKind::Isotropic;
  // Plate model = 'laminate' (docs/input.md "Laminated plates"): the material table and ply
  // stack in SI (Material E1 (k) ..., Ply material/angle/thickness (k); read_laminate), or the
  // non-dimensional stiffnesses over D11 (Laminate D12 ..., Laminate A11 ...).
  structure::Laminate laminate;
  structure::PlateStiffness laminate_given;  // Laminate D12 ... A26 as given (defaults 0)
  bool laminate_from_plies = false;          // a ply stack was given
  structure::LaminateStiffness laminate_si;  // its A, B, D, N_T, M_T (laminate_from_plies)
  structure::PlateStiffness laminate_stiffness;  // d_ij = D_ij/D11, a_ij = A_ij h^2/D11 used
  int modes_x = 0;  // Number of modes
  int modes_y = 0;  // Spanwise modes
  double static_pressure = 0;
  double cavity_pressure = 0;
  // In-plane pre-stress N a^2/D actually applied: `Pre-stress Rx/Ry` minus thermal_load.
  double prestress_x = 0;
  double prestress_y = 0;
  // R_T = 12 (1 + nu) alpha Delta T (a/h)^2 (`Thermal load`, or from `Temperature difference`
  // and `Thermal expansion` when dimensioned), already included in prestress_x/y.
  double thermal_load = 0;
  // The spanwise thermal load as applied (a laminate's R_Ty = N_Ty Delta T a^2/D11; the
  // isotropic plate's equals thermal_load).
  double thermal_load_y = 0;
  double structural_damping = 0;
  double modal_damping_ratio = 0;      // Modal damping ratio: zeta of every natural mode
  std::vector<double> mode_damping;    // Damping ratio of mode (k): zeta_k (overrides), k-1
  double dtau = 0;
  bool dtau_auto = false;  // Delta tau = 'auto' (the run chooses dtau: run/auto_step.hpp)
  double max_tau = 0;
  int integration_order = 0;
  integrate::Method integration_method{};
  modes::Edge bc{};
  double stiffness_x = 0;  // Rotational stiffness x: K_r a / D of the edges xi = 0, 1 (elastic)
  double stiffness_y = 0;  // Rotational stiffness y: K_r b / D of the edges eta = 0, 1 (elastic)
  bool nonlinear = false;
  bool zero_edge_displacement = false;
  aero::ModelKind aero{};
  aero::PistonTheory piston_theory{};  // Piston theory
  double thickness_ratio = 0;  // h/a (Thickness ratio, or Thickness/Edge a when dimensioned)
  double piston_gamma = 0;     // ratio of specific heats (Isentropic exponent)
  double flow_angle = 0;       // degrees from the x edge towards y, [-90, 90] (Flow angle)
  AdmittanceOptions admittance;

  // Initial conditions, size modes_x * modes_y, index k-1 for "(k)".
  std::vector<double> q0, qdot0;

  // Dimensioned input and what was derived from it.
  bool dimensioned = false;
  DimensionalInput dimensional;
  DerivedValues derived;

  // Studies.
  IterationOptions iteration;
  AnalysisConfig analysis;  // its options' defaults: analysis::Options (registry)
  AdjustmentOptions adjustment;
  TrajectoryOptions trajectory;

  // Output.
  int plot_points = 0;
  bool plot_solution = false, plot_modal_participation = false, plot_surface = false,
       plot_admittance = false, plot_b = false, plot_amplitudes = false, plot_results = false,
       write_tecplot_header = false, output_to_shell = false, output_to_file = false;
  std::string output_folder;
  SurfaceOptions surface;

  // Warnings found while building (ignored initial conditions, lambda check, ...).
  std::vector<Diagnostic> diagnostics;

  int total_modes() const { return modes_x * modes_y; }
  // The derived values as name/value/unit triples for the log and the output file; empty
  // unless dimensioned.
  std::vector<NamedValue> derived_values() const;
};

// Validates and converts. Throws Error(ErrorKind::Input, identifier, rule) on a violation.
Case build_case(const ParameterSet& parameters);

// As build_case, but the error also names where the offending value came from:
// "<file>:<line>: <identifier>: <rule>", "--set: ...", or "<file> (default value): ...".
Case build_case_located(const ParameterSet& parameters, const std::string& file);

// Largest "No. of plot periods" (surface windows): each is two look-ups and a window.
inline constexpr int kMaxPlotPeriods = 10000;

// The components' configurations of a validated case (input/config.hpp): the one mapping of
// the file's fields to them, then Configuration::validate().
Configuration configure(const Case& c);

// The words of every value of a Choice enumeration, in the array's order (the registry's
// choices of its identifier).
template <class E, std::size_t N>
std::vector<std::string> choice_words(const std::array<E, N>& all) {
  std::vector<std::string> words;
  for (E e : all) words.emplace_back(to_string(e));
  return words;
}

}  // namespace taifun::input
