#include "input/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "core/error.hpp"
#include "input/detail/case.hpp"
#include "input/parameters.hpp"
#include "modes/limits.hpp"

namespace taifun::input {

namespace {

using VT = ValueType;

// ---- Bindings: how a value reaches its Case field.

// The enumeration of a Choice field and its array of every value (the registry's words are
// made from the array, and a word is mapped back by the same array).
constexpr const auto& all_values(aero::ModelKind) { return aero::kModelKinds; }
constexpr const auto& all_values(aero::PistonTheory) { return aero::kPistonTheories; }
constexpr const auto& all_values(aero::KernelInterpolation) { return aero::kKernelInterpolations; }
constexpr const auto& all_values(integrate::Method) { return integrate::kMethods; }
constexpr const auto& all_values(modes::Edge) { return modes::kEdges; }
constexpr const auto& all_values(structure::ModelKind) { return structure::kModelKinds; }

template <class T>
void assign(T& target, const Entry& e) {
  target = std::get<T>(e.value);
}
template <class E>
requires std::is_enum_v<E>
void assign(E& target, const Entry& e) {
  // The parser has refused every other word, so a word without a value here is a bug.
  const std::string& word = std::get<std::string>(e.value);
  for (E v : all_values(E{})) {
    if (to_string(v) == word) {
      target = v;
      return;
    }
  }
  throw Error(ErrorKind::Internal, e.identifier, fmt::format("the word '{}' has no value", word));
}

template <class T>
Value as_value(const T& v) {
  if constexpr (std::is_enum_v<T>)
    return std::string(to_string(v));
  else
    return v;
}

// The binding of the field that the captureless lambda `Access` (Case& -> T&) returns.
template <class Access>
Binding field(const char* name, Access) {
  Binding b;
  b.field = name;
  b.set = [](Case& c, const Entry& e) { assign(Access{}(c), e); };
  b.get = [](const Case& c) { return as_value(Access{}(const_cast<Case&>(c))); };
  using T = std::remove_reference_t<decltype(Access{}(std::declval<Case&>()))>;
  if constexpr (std::is_enum_v<T>) {
    for (T v : all_values(T{})) b.choices.emplace_back(to_string(v));
  }
  return b;
}

// F(path): the Case field c.path.
// clang-format off
#define F(path) field(#path, [](Case& c) -> auto& { return c.path; })
// clang-format on

// A value that the build_case step `step` reads (with others) into the Case field `field`.
Binding read_by(const char* field, const char* step) { return {field, nullptr, nullptr, step, {}}; }

// Delta tau = <number> | 'auto' (the word: Case::dtau_auto, the step chosen by the run).
Binding delta_tau() {
  Binding b;
  b.field = "dtau, dtau_auto";
  b.set = [](Case& c, const Entry& e) {
    c.dtau_auto = std::holds_alternative<std::string>(e.value);
    c.dtau = c.dtau_auto ? 0.0 : std::get<double>(e.value);
  };
  b.get = [](const Case& c) -> Value {
    return c.dtau_auto ? Value(std::string("auto")) : Value(c.dtau);
  };
  return b;
}

// Trajectory units = 'nondimensional' | 'dimensional'.
Binding trajectory_units() {
  Binding b;
  b.field = "trajectory.dimensional";
  b.set = [](Case& c, const Entry& e) {
    c.trajectory.dimensional = std::get<std::string>(e.value) == "dimensional";
  };
  b.get = [](const Case& c) -> Value {
    return std::string(c.trajectory.dimensional ? "dimensional" : "nondimensional");
  };
  return b;
}

// Trajectory pressure = 'dynamic' | 'static' | 'atmosphere' | 'altitude' (atmosphere is static
// too; altitude rows carry no pressure).
Binding trajectory_pressure() {
  Binding b;
  b.field = "trajectory.static_pressure, trajectory.atmosphere, trajectory.altitude";
  b.set = [](Case& c, const Entry& e) {
    const std::string& word = std::get<std::string>(e.value);
    c.trajectory.atmosphere = word == "atmosphere";
    c.trajectory.altitude = word == "altitude";
    c.trajectory.static_pressure = c.trajectory.atmosphere || word == "static";
  };
  b.get = [](const Case& c) -> Value {
    return std::string(c.trajectory.atmosphere        ? "atmosphere"
                       : c.trajectory.altitude        ? "altitude"
                       : c.trajectory.static_pressure ? "static"
                                                      : "dynamic");
  };
  return b;
}

// ---- The identifiers' own rules.
constexpr Rule not_empty() { return {Rule::NotEmpty, 0, 0}; }
constexpr Rule at_least(double lo) { return {Rule::AtLeast, lo, 0}; }
constexpr Rule greater(double lo) { return {Rule::Greater, lo, 0}; }
constexpr Rule between(double lo, double hi) { return {Rule::Between, lo, hi}; }
constexpr Rule open(double lo, double hi) { return {Rule::Open, lo, hi}; }

// A row's default taken from the component that owns the value (its bound field in a
// default-constructed Case, which holds the component's own default: analysis::Options,
// structure::PlateSpec's Poisson ratio), so that the default is stated once.
constexpr const char* kFromComponent = nullptr;

// A value in input-file syntax: 0.0005, 12, .true., 'classical'.
std::string input_text(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          return x ? ".true." : ".false.";
        else if constexpr (std::is_same_v<T, std::string>)
          return "'" + x + "'";
        else
          return fmt::format("{}", x);
      },
      v);
}

struct Row {
  const char* identifier;
  ValueType type;
  const char* default_value;
  const char* unit;
  const char* description;
  Binding binding;
  const char* honoured_by = "";  // the part of the program that honours the field
  Rule rule = {};
  std::vector<std::string> choices = {};  // Choice rows whose field is not an enumeration
  const char* word = "";                  // Real rows: a word accepted instead of a number
};

std::vector<ParameterSpec> build_registry() {
  struct Block {
    std::string_view section;
    std::vector<Row> rows;
  };
  const std::vector<Block> blocks = {
      {kSectionOutput,
       {
           {"Output folder", VT::String, "'output'", "-",
            "Folder for the solution files and the log file", F(output_folder), "tools, lib/io",
            not_empty()},
           {"Output to shell", VT::Bool, ".true.", "-",
            "Write the parsing log and the progress to the terminal", F(output_to_shell), "tools"},
           {"Output to file", VT::Bool, ".true.", "-",
            "Write the parsing log and the progress to a log file", F(output_to_file), "tools"},
       }},
      {kSectionNonDimensional,
       {
           {"Mach number", VT::Real, "1.35", "-", "Free-stream Mach number M (>= 1)", F(mach), "",
            at_least(1)},
           {"Aspect ratio", VT::Real, "1", "-", "Length-to-width ratio a/b (0: 2-D panel)",
            F(aspect_ratio)},
           {"Lambda", VT::Real, "250", "-", "Non-dimensional dynamic pressure lambda", F(lambda)},
           {"Density ratio", VT::Real, "0.1", "-", "Mass ratio mu = rho a / (rho_m h)", F(mu)},
           {"Poisson ratio", VT::Real, kFromComponent, "-", "Poisson ratio nu of the plate", F(poisson), "",
            open(-1, 0.5)},
           {"Plate model", VT::Choice, "'isotropic'", "-",
            "Material law of the plate: 'isotropic' (Poisson ratio, Youngs modulus) or "
            "'laminate' (classical lamination theory: a ply stack, or Laminate D12 ... over "
            "D11; docs/input.md \"Laminated plates\") (TAIFUN extension)",
            F(plate_model), "lib/structure/laminate.cpp, read_laminate"},
           {"Laminate D12", VT::Real, "0", "-",
            "Laminate without a ply stack: bending stiffness D12/D11 (D11 is the reference of "
            "lambda, mu and tau) (TAIFUN extension)",
            F(laminate_given.d12), "read_laminate"},
           {"Laminate D22", VT::Real, "0", "-", "Laminate without a ply stack: D22/D11 (TAIFUN extension)",
            F(laminate_given.d22), "read_laminate"},
           {"Laminate D66", VT::Real, "0", "-", "Laminate without a ply stack: D66/D11 (TAIFUN extension)",
            F(laminate_given.d66), "read_laminate"},
           {"Laminate D16", VT::Real, "0", "-",
            "Laminate without a ply stack: D16/D11 (bending-twisting coupling) (TAIFUN extension)",
            F(laminate_given.d16), "read_laminate"},
           {"Laminate D26", VT::Real, "0", "-",
            "Laminate without a ply stack: D26/D11 (bending-twisting coupling) (TAIFUN extension)",
            F(laminate_given.d26), "read_laminate"},
           {"Laminate A11", VT::Real, "0", "-",
            "Laminate without a ply stack: in-plane stiffness A11 h^2/D11 (12 for an isotropic "
            "plate; the von Karman membrane force; all A zero: linear plate only) (TAIFUN extension)",
            F(laminate_given.a11), "read_laminate"},
           {"Laminate A12", VT::Real, "0", "-", "Laminate without a ply stack: A12 h^2/D11 (TAIFUN extension)",
            F(laminate_given.a12), "read_laminate"},
           {"Laminate A22", VT::Real, "0", "-", "Laminate without a ply stack: A22 h^2/D11 (TAIFUN extension)",
            F(laminate_given.a22), "read_laminate"},
           {"Laminate A66", VT::Real, "0", "-", "Laminate without a ply stack: A66 h^2/D11 (TAIFUN extension)",
            F(laminate_given.a66), "read_laminate"},
           {"Laminate A16", VT::Real, "0", "-", "Laminate without a ply stack: A16 h^2/D11 (TAIFUN extension)",
            F(laminate_given.a16), "read_laminate"},
           {"Laminate A26", VT::Real, "0", "-", "Laminate without a ply stack: A26 h^2/D11 (TAIFUN extension)",
            F(laminate_given.a26), "read_laminate"},
           {"Number of modes", VT::Int, "12", "-", "Number of streamwise modes", F(modes_x), "",
            between(1, modes::kMaxStreamwiseModes)},
           {"Spanwise modes", VT::Int, "1", "-",
            "Number of spanwise modes (TAIFUN extension, not in appendix D)", F(modes_y), "",
            between(1, modes::kMaxSpanwiseModes)},
           {"Stat. pressure diff", VT::Real, "0", "-", "Non-dimensional static pressure difference",
            F(static_pressure)},
           {"Cavity pressure diff", VT::Real, "0", "-",
            "Non-dimensional pressure difference between panel top and cavity", F(cavity_pressure)},
           {"Pre-stress Rx", VT::Real, "0", "-", "Non-dimensional in-plane pre-stress in x",
            F(prestress_x)},
           {"Pre-stress Ry", VT::Real, "0", "-", "Non-dimensional in-plane pre-stress in y",
            F(prestress_y)},
           {"Thermal load", VT::Real, "0", "-",
            "Non-dimensional thermal load R_T = 12 (1 + nu) alpha Delta T (a/h)^2 of a panel "
            "restrained in-plane, added as -R_T to Pre-stress Rx and Ry (TAIFUN extension)",
            F(thermal_load), "prestress_x, prestress_y"},
           {"Structural Damping", VT::Real, "0", "-",
            "Viscous damping coefficient g per unit tau, mass-proportional (C = g M: mode k gets "
            "the damping ratio g / (2 omega_k)); for a damping ratio see Modal damping ratio",
            F(structural_damping), "lib/structure"},
           {"Modal damping ratio", VT::Real, "0", "-",
            "Damping ratio zeta of every natural mode (NASTRAN's structural damping g = 2 zeta); "
            "added to Structural Damping (TAIFUN extension, docs/input.md \"Damping\")",
            F(modal_damping_ratio), "lib/structure/modal_damping.cpp", between(0, 1)},
           {"Damping ratio of mode (k)", VT::Real, "0", "-",
            "Damping ratio zeta_k of natural mode k (ascending frequency), in place of Modal "
            "damping ratio for that mode (TAIFUN extension)",
            read_by("mode_damping[k-1]", "set_modal_damping"), "lib/structure/modal_damping.cpp"},
           {"Delta tau", VT::Real, "0.001", "-",
            "Non-dimensional time step of the integration; 'auto': the largest step that meets "
            "the accuracy rule of docs/integration.md (\"Delta tau = 'auto'\")",
            delta_tau(), "lib/integrate, lib/run/auto_step.cpp", greater(0), {}, "auto"},
           {"Max tau", VT::Real, "0.2", "-",
            "Non-dimensional time at which the run stops (with Analyse solution: when the "
            "motion is identified, see docs/analysis.md)",
            F(max_tau), "lib/integrate"},
           {"Integration order", VT::Int, "4", "-",
            "Adams-Bashforth order 1..4 (TAIFUN extension, not in appendix D)",
            F(integration_order), "lib/integrate", between(1, 4)},
           {"Integration method", VT::Choice, "'exponential'", "-",
            "Time marching: 'exponential' (linear part exact, no step-size bound from the "
            "stiffest mode) or 'adams-bashforth' (TAIFUN extension, not in appendix D)",
            F(integration_method), "lib/integrate"},
           {"Boundary constraints", VT::Choice, "'clamped'", "-",
            "Edge condition of the panel: 'clamped', 'pinned' or 'elastic' (rotational edge "
            "springs, Rotational stiffness x and y, beyond appendix D)", F(bc), "lib/modes"},
           {"Rotational stiffness x", VT::Real, "0", "-",
            "Elastic edges: rotational spring stiffness of the edges x = 0, a (leading and "
            "trailing), k_x = K_r a / D (0 pinned, infinity clamped); required with Boundary "
            "constraints = 'elastic' (TAIFUN extension, docs/input.md \"Elastic edges\")",
            F(stiffness_x), "lib/modes", at_least(0)},
           {"Rotational stiffness y", VT::Real, "0", "-",
            "Elastic edges: rotational spring stiffness of the edges y = 0, b (the sides), "
            "k_y = K_r b / D; required with Boundary constraints = 'elastic' and Aspect ratio > 0 "
            "(TAIFUN extension)",
            F(stiffness_y), "lib/modes", at_least(0)},
           {"Nonlinear", VT::Bool, ".true.", "-", "Include the von Karman nonlinearity",
            F(nonlinear), "lib/structure"},
           {"Zero edge displacement", VT::Bool, ".false.", "-",
            "Include a zero in-plane edge displacement condition", F(zero_edge_displacement),
            "lib/structure"},
           {"Set delta s", VT::Bool, ".false.", "-",
            "Set the time step of the admittance functions manually", F(admittance.set_ds),
            "admittance functions, lib/aero"},
           {"Set nr. of time steps", VT::Bool, ".false.", "-",
            "Set the number of time steps of the admittance functions manually",
            F(admittance.set_nsteps), "admittance functions, lib/aero"},
           {"Delta s", VT::Real, "0.001", "-", "Time step s of the admittance functions",
            F(admittance.ds), "admittance functions, lib/aero"},
           {"Number of time steps", VT::Int, "1000", "-",
            "Number of time steps of the admittance functions", F(admittance.nsteps),
            "admittance functions, lib/aero"},
           {"Aerodynamic model", VT::Choice, "'potential'", "-",
            "Aerodynamics: 'potential' (linearised potential theory), 'piston' or 'none'", F(aero),
            "lib/aero"},
           {"Piston theory", VT::Choice, "'classical'", "-",
            "Piston theory form: 'classical' (rho U^2/M, thesis eq. 3.33), 'supersonic' (rho "
            "U^2/beta with the (M^2-2)/(M^2-1) damping factor) or 'third-order' (nonlinear); "
            "docs/piston.md (TAIFUN extension)",
            F(piston_theory), "lib/aero/piston.cpp"},
           {"Thickness ratio", VT::Real, "0", "-",
            "Panel thickness over length h/a for 'third-order' piston theory (0: Thickness / "
            "Edge a when Dimensioned values = .true.) (TAIFUN extension)",
            F(thickness_ratio), "lib/aero/piston.cpp", at_least(0)},
           {"Flow angle", VT::Real, "0", "deg",
            "Yaw of the flow: angle Lambda from the streamwise edge a (x) towards y, in [-90, "
            "90] (the mirror image x -> a - x covers the other directions); piston theory and "
            "potential flow (3-D panels): docs/piston.md, docs/potential-flow.md (TAIFUN "
            "extension)",
            F(flow_angle), "lib/aero/flow_direction.cpp, lib/aero/potential", between(-90, 90)},
           {"Interpolate adm. fcn.", VT::Bool, ".false.", "-",
            "Interpolate the admittance functions (implied by Set delta s / Set nr. of time "
            "steps)",
            F(admittance.interpolate), "admittance functions, lib/aero"},
           {"Interpolation type", VT::Choice, "'polynomic'", "-",
            "Admittance interpolation: 'linear' or 'polynomic' (Lagrange)",
            F(admittance.interpolation), "admittance functions, lib/aero"},
           {"Interpolation degree", VT::Int, kFromComponent, "-",
            "Number of nodes of the Lagrange interpolation", F(admittance.interpolation_degree),
            "admittance functions, lib/aero", at_least(1)},
           {"Overwrite adm. fcn.", VT::Bool, ".false.", "-",
            "Replace the original admittance functions in the output file", F(admittance.overwrite),
            "admittance functions, lib/aero + lib/io"},
       }},
      {kSectionDimensioned,
       {
           {"Dimensioned values", VT::Bool, ".false.", "-",
            "Input in SI units; lambda, mu and a/b are computed from them", F(dimensioned),
            "build_case conversion, eq. 5.2/5.3"},
           {"Edge a", VT::Real, "0.875", "m", "Panel length a (streamwise)", F(dimensional.edge_a)},
           {"Edge b", VT::Real, "0.875", "m", "Panel width b (spanwise)", F(dimensional.edge_b)},
           {"Youngs modulus", VT::Real, "4.739", "Pa", "Young's modulus E of the material",
            F(dimensional.youngs_modulus)},
           {"Thickness", VT::Real, "1.0e-3", "m", "Panel thickness h", F(dimensional.thickness)},
           {"Structure density", VT::Real, "2909.9", "kg/m^3", "Density rho_m of the material",
            F(dimensional.structure_density)},
           {"Fluid density", VT::Real, "0.7207", "kg/m^3", "Density rho of the fluid",
            F(dimensional.fluid_density)},
           {"Pressure", VT::Real, "48355.0", "Pa", "Static pressure p of the flow",
            F(dimensional.pressure)},
           {"Isentropic exponent", VT::Real, "1.4", "-", "Isentropic exponent kappa",
            F(dimensional.isentropic_exponent)},
           {"Gas constant", VT::Real, "287", "J/(kg K)", "Specific gas constant R",
            F(dimensional.gas_constant)},
           {"Fluid temperature", VT::Real, "233.75714885495", "K", "Static temperature T",
            F(dimensional.fluid_temperature)},
           {"Flight condition", VT::Choice, "'temperature'", "-",
            "Where the flow's rho, p and speed of sound come from: 'temperature' (Fluid "
            "density, Pressure, c = sqrt(kappa R T) of Fluid temperature), 'speed of sound' "
            "(Fluid density, Pressure, Speed of sound) or 'altitude' (the 1976 U.S. Standard "
            "Atmosphere at Altitude, docs/atmosphere.md) (TAIFUN extension)",
            F(dimensional.flight_condition), "convert_dimensioned_values, lib/atmosphere", {},
            {"temperature", "speed of sound", "altitude"}},
           {"Speed of sound", VT::Real, "0", "m/s",
            "Speed of sound c of the flow, with Flight condition = 'speed of sound' (TAIFUN "
            "extension)",
            F(dimensional.speed_of_sound), "convert_dimensioned_values", at_least(0)},
           {"Altitude", VT::Real, "0", "m",
            "Geometric altitude Z (-5000 to 86000 m), with Flight condition = 'altitude': rho, "
            "p, T, c of the 1976 U.S. Standard Atmosphere (TAIFUN extension)",
            F(dimensional.altitude), "convert_dimensioned_values, lib/atmosphere"},
           {"Dynamic pressure", VT::Real, "0", "Pa",
            "Dynamic pressure q: lambda = 2 q a^3 / D in place of rho (M c)^2 a^3 / D, Mach "
            "number and rho as given (0: from the flight condition) (TAIFUN extension)",
            F(dimensional.dynamic_pressure), "convert_dimensioned_values", at_least(0)},
           {"Flow speed", VT::Real, "0", "m/s",
            "Flow speed U: lambda = rho U^2 a^3 / D in place of U = M c, Mach number as given "
            "(0: M c) (TAIFUN extension)",
            F(dimensional.flow_speed), "convert_dimensioned_values", at_least(0)},
           {"Temperature difference", VT::Real, "0", "K",
            "Uniform temperature rise Delta T of the panel over its stress-free state, with "
            "Thermal expansion: the thermal load R_T (TAIFUN extension)",
            F(dimensional.delta_t), "thermal_load"},
           {"Thermal expansion", VT::Real, "0", "1/K",
            "Coefficient of thermal expansion alpha of the material (TAIFUN extension)",
            F(dimensional.alpha)},
           {"Material E1 (k)", VT::Real, "0", "Pa",
            "Ply material k of a laminate: Young's modulus along the fibres E1 (TAIFUN "
            "extension)",
            read_by("laminate.materials[k-1].e1", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Material E2 (k)", VT::Real, "0", "Pa",
            "Ply material k: Young's modulus across the fibres E2 (TAIFUN extension)",
            read_by("laminate.materials[k-1].e2", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Material G12 (k)", VT::Real, "0", "Pa", "Ply material k: in-plane shear modulus G12 (TAIFUN extension)",
            read_by("laminate.materials[k-1].g12", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Material nu12 (k)", VT::Real, "0", "-",
            "Ply material k: major Poisson ratio nu12 (nu21 = nu12 E2/E1) (TAIFUN extension)",
            read_by("laminate.materials[k-1].nu12", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Material density (k)", VT::Real, "0", "kg/m^3", "Ply material k: density (TAIFUN extension)",
            read_by("laminate.materials[k-1].density", "read_laminate"),
            "lib/structure/laminate.cpp"},
           {"Material alpha1 (k)", VT::Real, "0", "1/K",
            "Ply material k: thermal expansion along the fibres (with Temperature difference) (TAIFUN extension)",
            read_by("laminate.materials[k-1].alpha1", "read_laminate"),
            "lib/structure/laminate.cpp"},
           {"Material alpha2 (k)", VT::Real, "0", "1/K",
            "Ply material k: thermal expansion across the fibres (with Temperature difference) (TAIFUN extension)",
            read_by("laminate.materials[k-1].alpha2", "read_laminate"),
            "lib/structure/laminate.cpp"},
           {"Ply material (k)", VT::Int, "0", "-",
            "Ply k of the laminate, counted from the bottom (-z): its material (the k of "
            "Material ... (k)) (TAIFUN extension)",
            read_by("laminate.plies[k-1].material", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Ply angle (k)", VT::Real, "0", "deg",
            "Ply k: fibre angle from the streamwise edge a (x), -90 to 90 degrees (TAIFUN extension)",
            read_by("laminate.plies[k-1].angle_deg", "read_laminate"), "lib/structure/laminate.cpp"},
           {"Ply thickness (k)", VT::Real, "0", "m", "Ply k: thickness (TAIFUN extension)",
            read_by("laminate.plies[k-1].thickness", "read_laminate"), "lib/structure/laminate.cpp"},
       }},
      {kSectionInitial,
       {
           {"Initial displ. (k)", VT::Real, "0", "-",
            "Initial generalised displacement q_k(0) of mode k",
            read_by("q0[k-1]", "set_initial_conditions"), "lib/integrate"},
           {"Initial velocity (k)", VT::Real, "0", "-",
            "Initial generalised velocity dq_k/dtau(0) of mode k",
            read_by("qdot0[k-1]", "set_initial_conditions"), "lib/integrate"},
       }},
      {kSectionIteration,
       {
           {"Iteration status", VT::Bool, ".false.", "-", "Run an automatic parameter iteration",
            F(iteration.enabled), "parameter-study driver"},
           {"Iteration parameter", VT::Identifier, "Lambda", "-",
            "Numeric identifier that is iterated (its value is the start value)",
            F(iteration.parameter), "parameter-study driver"},
           {"Iteration increment", VT::Real, "5", "-", "Increment (or factor) of the iteration",
            F(iteration.increment), "parameter-study driver"},
           {"Multiplication", VT::Bool, ".false.", "-",
            "Multiply by the increment instead of adding it", F(iteration.multiply),
            "parameter-study driver"},
           {"Iteration limit", VT::Real, "550", "-", "Value up to which the iteration runs",
            F(iteration.limit), "parameter-study driver"},
       }},
      {kSectionAnalysis,
       {
           {"Analyse solution", VT::Bool, ".false.", "-",
            "Run the automatic analysis of the solution", F(analysis.enabled),
            "solution analysis, lib/analysis"},
           {"Analyse sol. at point", VT::Int, "2", "-",
            "Plot point (1..Plot points) whose displacement is analysed", F(analysis.point),
            "solution analysis, lib/analysis"},
           {"Compare slopes", VT::Bool, kFromComponent, "-",
            "Find amplitudes by comparing slopes instead of values", F(analysis.options.compare_slopes),
            "solution analysis, lib/analysis"},
           {"No. of values to comp.", VT::Int, kFromComponent, "-", "Number of slopes that are compared",
            F(analysis.options.n_slopes), "solution analysis, lib/analysis"},
           {"Min. stable amplitudes", VT::Int, kFromComponent, "-",
            "Number of stable amplitudes that declare a sustained oscillation",
            F(analysis.options.min_stable_amplitudes), "solution analysis, lib/analysis"},
           {"Max. adjustment steps", VT::Int, "50", "-",
            "Adjustment steps after which the critical-value search is cancelled",
            F(adjustment.max_steps), "critical-value search, lib/stability"},
           {"Max. allowed deviation", VT::Real, kFromComponent, "-",
            "Range in which the growth of the mean amplitude counts as stable",
            F(analysis.options.max_allowed_deviation), "solution analysis, lib/analysis"},
           {"Max. amp. fluctuation", VT::Real, kFromComponent, "-",
            "Range in which amplitude differences count as stable",
            F(analysis.options.max_amp_fluctuation), "solution analysis, lib/analysis"},
           {"Start analyse at tau", VT::Real, kFromComponent, "-",
            "Non-dimensional time after which the analysis starts", F(analysis.options.start_analyse_at_tau),
            "solution analysis, lib/analysis"},
           {"Skip until tau", VT::Real, kFromComponent, "-",
            "Non-dimensional time up to which the solution is excluded", F(analysis.options.skip_until_tau),
            "solution analysis, lib/analysis"},
           {"Nr. of skipped amp.", VT::Int, kFromComponent, "-",
            "Amplitudes after the skipped time that are excluded", F(analysis.options.n_skipped_amplitudes),
            "solution analysis, lib/analysis"},
           {"Start 1st attempt at", VT::Int, kFromComponent, "-",
            "Amplitudes needed for the 1st attempt (all local log. decrements)",
            F(analysis.options.start_attempt1), "solution analysis, lib/analysis"},
           {"Start 2nd attempt at", VT::Int, kFromComponent, "-",
            "Amplitudes needed for the 2nd attempt (majority of local decrements)",
            F(analysis.options.start_attempt2), "solution analysis, lib/analysis"},
           {"Start 3rd attempt at", VT::Int, kFromComponent, "-",
            "Amplitudes needed for the 3rd attempt (mean decrement vs growth)",
            F(analysis.options.start_attempt3), "solution analysis, lib/analysis"},
           {"Stop analysis at", VT::Int, kFromComponent, "-",
            "Number of amplitudes after which the analysis is aborted", F(analysis.options.stop_analysis_at),
            "solution analysis, lib/analysis"},
           {"Analysis increment", VT::Int, "500", "-", "Time steps between two analysis attempts",
            F(analysis.increment), "solution analysis, lib/analysis"},
       }},
      {kSectionAdjustment,
       {
           {"Automatic adjustment", VT::Bool, ".false.", "-",
            "Search the critical value of a parameter automatically", F(adjustment.enabled),
            "critical-value search, lib/stability"},
           {"Adjustment parameter", VT::Identifier, "Lambda", "-",
            "Numeric identifier whose critical value is searched", F(adjustment.parameter),
            "critical-value search, lib/stability"},
           {"Lower range value", VT::Real, "485", "-", "Lower bound of the search range",
            F(adjustment.lower), "critical-value search, lib/stability"},
           {"Upper range value", VT::Real, "500", "-", "Upper bound of the search range",
            F(adjustment.upper), "critical-value search, lib/stability"},
           {"Expand upper range by", VT::Real, "10", "-",
            "Increase of the upper bound when it is not yet unstable",
            F(adjustment.expand_upper_by), "critical-value search, lib/stability"},
           {"Keep interim solutions", VT::Bool, ".true.", "-",
            "Keep the solutions of the intermediate runs", F(adjustment.keep_interim),
            "critical-value search, lib/stability + lib/io"},
           {"Range precision", VT::Real, "0.5", "-",
            "Width of the range in which the critical value is located", F(adjustment.precision),
            "critical-value search, lib/stability"},
       }},
      {kSectionTrajectory,
       {
           {"Compute trajectory", VT::Bool, ".false.", "-",
            "Vary Mach number and lambda in time from a trajectory file", F(trajectory.enabled),
            "time-variable flow, lib/integrate + lib/aero"},
           {"Trajectory file", VT::String, "''", "-",
            "File with the trajectory table (tau, M, lambda)", F(trajectory.file),
            "trajectory reader, lib/io"},
           {"1st line of data", VT::Int, "6", "-",
            "Line of the trajectory file where the data start", F(trajectory.first_data_line),
            "trajectory reader, lib/io"},
           {"Polyn. interpolation", VT::Bool, ".true.", "-",
            "Lagrange (.true.) or linear interpolation of the trajectory",
            F(trajectory.polynomial_interpolation), "time-variable flow, lib/integrate"},
           {"Trajectory units",
            VT::Choice,
            "'nondimensional'",
            "-",
            "Trajectory columns: (tau, M, lambda) or (t [s], M, pressure [Pa]) converted with the "
            "panel's SI properties, eq. 5.2/5.3 (TAIFUN extension)",
            trajectory_units(),
            "trajectory reader, lib/trajectory",
            {},
            {"nondimensional", "dimensional"}},
           {"Trajectory pressure",
            VT::Choice,
            "'dynamic'",
            "-",
            "Dimensional trajectories: the third column is the dynamic pressure q = rho U^2/2 "
            "(lambda = 2 q a^3/D) or the static pressure p (lambda = kappa M^2 p a^3/D, eq. 5.2); "
            "'atmosphere': four columns t, M, rho [kg/m^3], p [Pa] of the altitude, lambda by "
            "eq. 5.2 and mu = rho a/m along the path; 'altitude': three columns t, M, Z [m] "
            "(geometric altitude), rho, p, c of the 1976 U.S. Standard Atmosphere at each row, "
            "lambda = rho (M c)^2 a^3/D and mu = rho a/m (TAIFUN extension)",
            trajectory_pressure(),
            "trajectory reader, lib/trajectory, lib/atmosphere",
            {},
            {"dynamic", "static", "atmosphere", "altitude"}},
           {"Trajectory a3/D factor", VT::Real, "1", "-",
            "Shift of the trajectory (thesis 5.4.1): a^3/D is multiplied by this factor through "
            "the bending stiffness D (a and mass fixed): lambda x f, tau x 1/sqrt(f) (TAIFUN "
            "extension)",
            F(trajectory.a3_over_d_factor), "trajectory reader, lib/trajectory"},
       }},
      {kSectionPlot,
       {
           {"Plot solution", VT::Bool, ".true.", "-", "Write displacements and velocities",
            F(plot_solution), "lib/io"},
           {"Plot surface solution", VT::Bool, ".false.", "-", "Write the surface deformation grid",
            F(plot_surface), "lib/io"},
           {"Plot adm. fcn.", VT::Bool, ".false.", "-", "Write the admittance functions",
            F(plot_admittance), "lib/io"},
           {"Plot B", VT::Bool, ".false.", "-", "Write the B matrix", F(plot_b), "lib/io"},
           {"Plot amplitudes", VT::Bool, ".false.", "-", "Write the identified amplitudes",
            F(plot_amplitudes), "lib/io"},
           {"Plot results", VT::Bool, ".false.", "-", "Write the identified critical values",
            F(plot_results), "lib/io"},
           {"Write tecplot header", VT::Bool, ".true.", "-",
            "Write a Tecplot 360 header line into the solution files", F(write_tecplot_header),
            "lib/io"},
           {"Plot points", VT::Int, "3", "-",
            "Number of points along the plate length where w and dw/dtau are written",
            F(plot_points), "lib/io", at_least(1)},
           {"Plot modal particip.", VT::Bool, ".false.", "-",
            "Write the modal participation into the solution file", F(plot_modal_participation),
            "lib/io"},
       }},
      {kSectionSurface,
       {
           {"Surface plot period", VT::Int, "1", "-",
            "Time-step increment between two surface outputs", F(surface.period), "lib/io"},
           {"Start surface solution", VT::Real, "0", "-",
            "Non-dimensional time from which the surface is written", F(surface.start_tau),
            "lib/io"},
           {"No. of elements in x", VT::Int, "50", "-", "Grid points of the surface in x",
            F(surface.elements_x), "lib/io", at_least(1)},
           {"No. of elements in y", VT::Int, "50", "-", "Grid points of the surface in y",
            F(surface.elements_y), "lib/io", at_least(1)},
           {"Scaling", VT::Real, "1", "-", "Scale factor of the written surface deformations",
            F(surface.scaling), "lib/io"},
           {"No. of plot periods", VT::Int, "1", "-",
            "Number of time windows in which the surface is written",
            read_by("surface.windows.size()", "read_surface_windows"), "lib/io",
            between(0, kMaxPlotPeriods)},
           {"Start surface plot(k)", VT::Real, "0", "-", "Start tau of surface window k",
            read_by("surface.windows[k-1].start", "read_surface_windows"), "lib/io"},
           {"End surface plot(k)", VT::Real, "0", "-", "End tau of surface window k",
            read_by("surface.windows[k-1].end", "read_surface_windows"), "lib/io"},
       }},
  };

  std::vector<ParameterSpec> out;
  for (const auto& block : blocks) {
    for (const auto& row : block.rows) {
      ParameterSpec s;
      s.identifier = row.identifier;
      s.type = row.type;
      static const Case component_defaults;
      s.default_value = row.default_value ? std::string(row.default_value)
                                          : input_text(row.binding.get(component_defaults));
      s.unit = row.unit;
      s.section = std::string(block.section);
      s.description = row.description;
      s.binding = row.binding;
      s.maps_to = s.binding.field;
      if (*row.honoured_by) s.maps_to += std::string(" (") + row.honoured_by + ")";
      s.rule = row.rule;
      s.choices = row.choices.empty() ? s.binding.choices : row.choices;
      s.word = row.word;
      const std::string id = s.identifier;
      if (id.size() > 3 && id.compare(id.size() - 3, 3, "(k)") == 0) {
        s.indexed = true;
        s.key = normalize_identifier(std::string_view(id).substr(0, id.size() - 3));
      } else {
        s.key = normalize_identifier(id);
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

#undef F

std::string num(double v) { return fmt::format("{}", v); }

struct Index {
  std::unordered_map<std::string, const ParameterSpec*> scalar;
  std::unordered_map<std::string, const ParameterSpec*> indexed;
};

const Index& index() {
  static const Index idx = [] {
    Index i;
    for (const auto& s : registry()) (s.indexed ? i.indexed : i.scalar)[s.key] = &s;
    return i;
  }();
  return idx;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Splits "base (k)" into base and k. Returns false when text does not end in ")".
bool split_index(const std::string& norm, std::string& base, std::string& index_text) {
  if (norm.empty() || norm.back() != ')') return false;
  const auto open = norm.rfind('(');
  if (open == std::string::npos) return false;
  base = norm.substr(0, open);
  while (!base.empty() && base.back() == ' ') base.pop_back();
  index_text = norm.substr(open + 1, norm.size() - open - 2);
  while (!index_text.empty() && index_text.front() == ' ') index_text.erase(0, 1);
  while (!index_text.empty() && index_text.back() == ' ') index_text.pop_back();
  return true;
}

}  // namespace

std::string_view to_string(ValueType type) {
  switch (type) {
    case ValueType::Real:
      return "real";
    case ValueType::Int:
      return "int";
    case ValueType::Bool:
      return "bool";
    case ValueType::String:
      return "string";
    case ValueType::Choice:
      return "choice";
    case ValueType::Identifier:
      return "identifier";
  }
  return "?";
}

const std::vector<ParameterSpec>& registry() {
  static const std::vector<ParameterSpec> r = build_registry();
  return r;
}

std::string normalize_identifier(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  bool pending_blank = false;
  for (char c : text) {
    if (is_blank(c) || c == '\r' || c == '\n') {
      pending_blank = !out.empty();
      continue;
    }
    if (pending_blank) out.push_back(' ');
    pending_blank = false;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::size_t edit_distance_within(std::string_view a, std::string_view b, std::size_t limit) {
  const std::size_t over = limit + 1;
  const std::size_t la = a.size(), lb = b.size();
  if ((la > lb ? la - lb : lb - la) > limit) return over;
  // Two rows of the table in columns j = 0..lb; a cell outside the band |i - j| <= limit is
  // "over". On the stack for identifiers (short), on the heap for anything longer.
  constexpr std::size_t kStack = 128;
  std::size_t stack_rows[2][kStack];
  std::vector<std::size_t> heap;
  std::size_t* prev = stack_rows[0];
  std::size_t* cur = stack_rows[1];
  if (lb + 1 > kStack) {
    heap.assign(2 * (lb + 1), over);
    prev = heap.data();
    cur = heap.data() + lb + 1;
  }
  for (std::size_t j = 0; j <= lb; ++j) prev[j] = j <= limit ? j : over;
  for (std::size_t i = 1; i <= la; ++i) {
    const std::size_t lo = i > limit ? i - limit : 1, hi = std::min(lb, i + limit);
    cur[0] = i <= limit ? i : over;
    if (lo > 1) cur[lo - 1] = over;  // the band's left neighbour (read by cur[lo])
    std::size_t row_min = cur[0];
    for (std::size_t j = lo; j <= hi; ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      std::size_t v = std::min(prev[j] + 1, cur[j - 1] + 1);
      v = std::min(std::min(v, sub), over);
      cur[j] = v;
      row_min = std::min(row_min, v);
    }
    if (hi < lb) cur[hi + 1] = over;  // the band's right neighbour (read as prev[j] next row)
    if (row_min > limit) return over;
    std::swap(prev, cur);
  }
  return std::min(prev[lb], over);
}

namespace {

// Characters per bucket of a text (c & 31): the L1 distance of two texts' histograms, halved,
// bounds their edit distance from below (an edit changes at most two counts by one), and
// merging characters into buckets only lowers it. A cheap first test of the typo search.
using Histogram = std::array<std::uint16_t, 32>;

Histogram histogram(std::string_view s) {
  Histogram h{};
  for (unsigned char c : s) h[c & 31u] = static_cast<std::uint16_t>(std::min(h[c & 31u] + 1, 65535));
  return h;
}

std::size_t histogram_bound(const Histogram& a, const Histogram& b) {
  std::size_t l1 = 0;
  for (std::size_t k = 0; k < a.size(); ++k) l1 += a[k] > b[k] ? a[k] - b[k] : b[k] - a[k];
  return (l1 + 1) / 2;
}

// The limit of the typo search for a known identifier: max(2, 25 % of its length).
std::size_t typo_limit(const ParameterSpec& s) { return std::max<std::size_t>(2, s.key.size() / 4); }

// The registry's identifiers a typed text of each length can be within the limit of (the length
// difference bounds the distance from below: |typed - key| <= typo_limit), by that length, in
// registry order; indexed identifiers apart (their base is compared when an index is typed).
// The typo search looks at those only: a text of another length costs nothing per identifier
// (one comparison each under the fuzzer's instrumentation was most of the search's time).
struct TypoCandidates {
  std::vector<std::vector<std::size_t>> plain, indexed;
  std::vector<Histogram> histograms;  // of each identifier's key, by registry number
  std::size_t band = 2;               // the largest limit of any identifier
};

const TypoCandidates& typo_candidates() {
  static const TypoCandidates c = [] {
    TypoCandidates t;
    const auto& reg = registry();
    std::size_t longest = 0;
    for (const auto& s : reg) {
      longest = std::max(longest, s.key.size() + typo_limit(s));
      t.band = std::max(t.band, typo_limit(s));
      t.histograms.push_back(histogram(s.key));
    }
    t.plain.resize(longest + 1);
    t.indexed.resize(longest + 1);
    for (std::size_t k = 0; k < reg.size(); ++k) {
      const std::size_t n = reg[k].key.size(), limit = typo_limit(reg[k]);
      for (std::size_t len = n > limit ? n - limit : 0; len <= n + limit; ++len)
        (reg[k].indexed ? t.indexed : t.plain)[len].push_back(k);
    }
    return t;
  }();
  return c;
}

}  // namespace

Lookup find_identifier(std::string_view text) {
  const std::string norm = normalize_identifier(text);
  const Index& idx = index();
  if (auto it = idx.scalar.find(norm); it != idx.scalar.end()) return {it->second, 0, false};
  std::string base, index_text;
  if (!split_index(norm, base, index_text)) return {};
  auto it = idx.indexed.find(base);
  if (it == idx.indexed.end()) return {};
  int k = 0;
  const char* first = index_text.data();
  const char* last = first + index_text.size();
  auto [ptr, ec] = std::from_chars(first, last, k);
  if (index_text.empty() || ec != std::errc() || ptr != last || k < 1) return {it->second, 0, true};
  return {it->second, k, false};
}

const ParameterSpec& spec(std::string_view identifier) {
  const std::string norm = normalize_identifier(identifier);
  for (const auto& s : registry()) {
    if (s.key == norm || normalize_identifier(s.identifier) == norm) return s;
  }
  throw Error(ErrorKind::Internal, std::string(identifier), "not in the input registry");
}

Suggestion nearest_identifier(std::string_view text) {
  const std::string norm = normalize_identifier(text);
  std::string base, index_text;
  const bool has_index = split_index(norm, base, index_text);
  Suggestion best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  const TypoCandidates& c = typo_candidates();
  const auto& reg = registry();
  // Only the identifiers of a compatible length (typo_candidates): an identifier whose length
  // differs from the text by more than its limit is never within it, so one 10 MB line costs
  // nothing per identifier. The indexed ones compare the base when an index is typed.
  static const std::vector<std::size_t> none;
  const std::string& indexed_typed = has_index ? base : norm;
  const auto& plain = norm.size() < c.plain.size() ? c.plain[norm.size()] : none;
  const auto& indexed =
      indexed_typed.size() < c.indexed.size() ? c.indexed[indexed_typed.size()] : none;
  const Histogram norm_h = histogram(norm), base_h = histogram(base);
  auto consider = [&](std::size_t k) {
    const ParameterSpec& s = reg[k];
    const bool use_base = s.indexed && has_index;
    const std::string& typed = use_base ? base : norm;
    // A distance beyond the band can never be suggested (see below): skipped by its bound.
    if (histogram_bound(use_base ? base_h : norm_h, c.histograms[k]) > c.band) return;
    // Banded at the largest limit of any identifier: every distance that can be suggested is
    // exact, every other one is above every limit (the nearest identifier and the answer are
    // those of the full table; the fuzzed input harness spent a fifth of its time in them).
    const std::size_t d = edit_distance_within(typed, s.key, c.band);
    if (d < best_d) {
      best_d = d;
      best.spec = &s;
      best.distance = d;
    }
  };
  // Both lists in registry order, merged: the first identifier at the least distance wins.
  std::size_t i = 0, j = 0;
  while (i < plain.size() || j < indexed.size()) {
    if (j == indexed.size() || (i < plain.size() && plain[i] < indexed[j]))
      consider(plain[i++]);
    else
      consider(indexed[j++]);
  }
  if (best.spec == nullptr) return {};
  if (best_d > typo_limit(*best.spec)) return {};
  return best;
}

std::string indexed_identifier(const ParameterSpec& s, int k) {
  if (!s.indexed) return s.identifier;
  return s.identifier.substr(0, s.identifier.size() - 2) + std::to_string(k) + ")";
}

bool output_only(const ParameterSpec& s) {
  if (s.section == kSectionOutput || s.section == kSectionSurface) return true;
  return s.section == kSectionPlot && s.identifier != "Plot points";
}

bool is_study_parameter(const ParameterSpec& s) {
  return !s.indexed && (s.type == ValueType::Real || s.type == ValueType::Int) &&
         (s.section == kSectionNonDimensional || s.section == kSectionDimensioned ||
          s.identifier == "Trajectory a3/D factor");
}

std::string rule_violation(const Rule& rule, const Entry& e) {
  if (rule.kind == Rule::None) return {};
  // The word of a Real row (Delta tau = 'auto') is not a number: the rule is the number's.
  if (e.spec && e.spec->type == ValueType::Real && std::holds_alternative<std::string>(e.value))
    return {};
  if (rule.kind == Rule::NotEmpty)
    return std::get<std::string>(e.value).empty() ? "must not be empty" : "";
  const double v = e.number();
  switch (rule.kind) {
    case Rule::None:
    case Rule::NotEmpty:
      break;
    case Rule::AtLeast:
      if (!(v >= rule.lo)) return fmt::format("must be >= {} (got {})", num(rule.lo), num(v));
      break;
    case Rule::Greater:
      if (!(v > rule.lo)) return fmt::format("must be > {} (got {})", num(rule.lo), num(v));
      break;
    case Rule::Between:
      if (!(v >= rule.lo && v <= rule.hi))
        return fmt::format("must be >= {} and <= {} (got {})", num(rule.lo), num(rule.hi), num(v));
      break;
    case Rule::Open:
      if (!(v > rule.lo && v < rule.hi))
        return fmt::format("must be > {} and < {} (got {})", num(rule.lo), num(rule.hi), num(v));
      break;
  }
  return {};
}

std::string to_string(const Rule& rule) {
  switch (rule.kind) {
    case Rule::None:
      return "";
    case Rule::NotEmpty:
      return "not empty";
    case Rule::AtLeast:
      return ">= " + num(rule.lo);
    case Rule::Greater:
      return "> " + num(rule.lo);
    case Rule::Between:
      return num(rule.lo) + ".." + num(rule.hi);
    case Rule::Open:
      return "> " + num(rule.lo) + " and < " + num(rule.hi);
  }
  return "";
}

std::string registry_markdown_table() {
  auto cell = [](std::string text) {
    std::string out;
    for (char c : text) {
      if (c == '|')
        out += "\\|";
      else
        out.push_back(c);
    }
    return out;
  };
  std::string out =
      "| Identifier | Type | Default | Unit | Meaning | Maps to (honoured by) |\n"
      "|---|---|---|---|---|---|\n";
  std::string section;
  for (const auto& s : registry()) {
    if (s.section != section) {
      section = s.section;
      out += "| **" + section + "** | | | | | |\n";
    }
    std::string type(to_string(s.type));
    if (!s.word.empty()) type += " or '" + s.word + "'";
    if (s.type == ValueType::Choice) {
      type += ": ";
      for (std::size_t i = 0; i < s.choices.size(); ++i) {
        type += (i ? ", " : "") + s.choices[i];
      }
    }
    out += "| `" + s.identifier + "` | " + cell(type) + " | `" + s.default_value + "` | " +
           cell(s.unit) + " | " + cell(s.description) + " | " + cell(s.maps_to) + " |\n";
  }
  return out;
}

}  // namespace taifun::input
