#include "input/detail/case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include "atmosphere/standard_atmosphere.hpp"
#include "core/error.hpp"
#include "input/registry.hpp"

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

// A study (iteration / adjustment) must vary a parameter that has an effect.
void check_study_parameter(std::string_view id, const std::string& parameter, bool dimensioned,
                           const ParameterSet& p) {
  const ParameterSpec& s = spec(parameter);
  if (!s.word.empty() && std::holds_alternative<std::string>(p.get(parameter).value))
    violate(id, fmt::format("'{}' is '{}': a study needs a number to start from", parameter,
                            s.word));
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

}  // namespace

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
      {"fluid_density", d.fluid_density, "kg/m^3"},
      {"pressure", d.pressure, "Pa"},
      {"temperature", d.temperature, "K"},
      // h as the run used it: the Thickness given, or a laminate's ply stack (the input group
      // records the identifiers as given, so a laminate's Thickness there is its default).
      {"thickness", dimensional.thickness, "m"},
  };
}

namespace {

// ---- The steps of build_case: each checks (or derives) what needs more than one value.

// Every identifier with a field binding, from its entry (registry order); no checks.
// Every non-indexed identifier has its one entry in a set (ParameterSet() holds them all), and
// entries() lists them in registry order: each is bound straight from its entry (a lookup by
// name, normalising and copying, per identifier was a tenth of a fuzzed load).
void bind_fields(Case& c, const ParameterSet& p) {
  for (const Entry* e : p.entries())
    if (!e->spec->indexed && e->spec->binding.set) e->spec->binding.set(c, *e);
}

// The rule of each identifier's row (registry order), on the value as given.
void check_identifier_rules(const ParameterSet& p) {
  for (const Entry* e : p.entries()) {
    const ParameterSpec& s = *e->spec;
    if (s.indexed || s.rule.kind == Rule::None) continue;
    const std::string why = rule_violation(s.rule, *e);
    if (!why.empty()) violate(s.identifier, why);
  }
}

// "If 'Set delta s' or 'Set nr. of time steps' is set to true this will automatically be done."
void imply_admittance_interpolation(Case& c) {
  AdmittanceOptions& adm = c.admittance;
  adm.interpolate = adm.interpolate || adm.set_ds || adm.set_nsteps;
}

// The Mach rule of the model (its descriptor, aero/kinds.hpp) and of the piston theory form
// when the model reads the piston options.
void check_mach_for_aero_model(const Case& c) {
  const aero::ModelDescriptor& d = aero::descriptor(c.aero);
  if (d.options == aero::OptionsUsed::Piston &&
      c.piston_theory != aero::PistonTheory::Classical && !(c.mach > 1)) {
    violate("Piston theory", fmt::format("'{}' needs Mach number > 1 (got {})",
                                         aero::to_string(c.piston_theory), num(c.mach)));
  }
  if (!d.mach_allowed(c.mach)) {
    violate("Mach number", fmt::format("must be {} with Aerodynamic model = '{}' (got {})",
                                       d.mach_words(), aero::to_string(c.aero), num(c.mach)));
  }
}

void check_time_steps(const Case& c) {
  if (!c.dtau_auto && !(c.max_tau >= c.dtau)) {
    violate("Max tau",
            fmt::format("must be >= Delta tau ({}) (got {})", num(c.dtau), num(c.max_tau)));
  }
  const AdmittanceOptions& adm = c.admittance;
  if (adm.set_ds) greater("Delta s", adm.ds, 0);
  if (adm.set_nsteps) at_least("Number of time steps", adm.nsteps, 1);
}

// A value of the flight condition that the chosen condition does not use: given = it differs
// from its default (by value: a stored case read back from a history has every identifier
// set, at its default when it was not given). The unused value is an error; stated in the file at
// its default value it is only noted.
void check_unused(Case& c, const ParameterSet& p, const char* identifier, const std::string& why) {
  const Entry e = p.get(identifier);
  const ParameterSpec& s = *e.spec;
  Value dflt;
  std::string ignored;
  parse_value(s, s.default_value, dflt, ignored);
  if (e.value != dflt)
    violate(identifier, fmt::format("{}: remove it, or choose another Flight condition (got {})",
                                    why, e.value_text()));
  if (e.source == Source::File)
    c.diagnostics.push_back({Level::Note, e.file, e.line, identifier,
                             fmt::format("not used: {}", why)});
}

// The identifiers of a laminate, and whether one was given (a value other than its default).
constexpr const char* kLaminateStiffnessIds[] = {
    "Laminate D12", "Laminate D22", "Laminate D66", "Laminate D16", "Laminate D26", "Laminate A11",
    "Laminate A12", "Laminate A22", "Laminate A66", "Laminate A16", "Laminate A26"};

bool differs_from_default(const ParameterSet& p, const char* identifier) {
  const Entry e = p.get(identifier);
  Value dflt;
  std::string ignored;
  parse_value(*e.spec, e.spec->default_value, dflt, ignored);
  return e.value != dflt;
}

// An isotropic identifier a laminate takes from its ply stack: an error when given with
// another value than its default, a note when written with the default.
void laminate_unused(Case& c, const ParameterSet& p, const char* identifier,
                     const std::string& why) {
  const Entry e = p.get(identifier);
  if (differs_from_default(p, identifier))
    violate(identifier, fmt::format("{}: remove it (got {})", why, e.value_text()));
  if (e.source == Source::File)
    c.diagnostics.push_back({Level::Note, e.file, e.line, identifier,
                             fmt::format("not used: {}", why)});
}

// Plate model = 'laminate' (docs/input.md "Laminated plates"): the material table and the ply
// stack, bottom to top, give A, B, D (structure/laminate.hpp); without plies, the stiffnesses
// over D11 are given (Laminate D12 ...). Every material needs E1, E2, G12, nu12 and density
// (and alpha1, alpha2 with a Temperature difference), every ply its material, angle and
// thickness; nothing is defaulted. An unsymmetric stack (B != 0) is refused.
void read_laminate(Case& c, const ParameterSet& p) {
  struct MaterialField {
    const char* id;
    double structure::PlyMaterial::*member;
  };
  static constexpr MaterialField kMaterial[] = {
      {"Material E1 (k)", &structure::PlyMaterial::e1},
      {"Material E2 (k)", &structure::PlyMaterial::e2},
      {"Material G12 (k)", &structure::PlyMaterial::g12},
      {"Material nu12 (k)", &structure::PlyMaterial::nu12},
      {"Material density (k)", &structure::PlyMaterial::density},
      {"Material alpha1 (k)", &structure::PlyMaterial::alpha1},
      {"Material alpha2 (k)", &structure::PlyMaterial::alpha2}};
  static constexpr const char* kPly[] = {"Ply material (k)", "Ply angle (k)", "Ply thickness (k)"};
  if (c.plate_model != structure::ModelKind::Laminate) {
    for (const char* id : kLaminateStiffnessIds)
      if (differs_from_default(p, id))
        violate(id, "has no effect unless Plate model = 'laminate'");
    for (const MaterialField& f : kMaterial)
      if (const auto e = p.indexed(f.id); !e.empty())
        violate(e.front()->identifier, "has no effect unless Plate model = 'laminate'");
    for (const char* id : kPly)
      if (const auto e = p.indexed(id); !e.empty())
        violate(e.front()->identifier, "has no effect unless Plate model = 'laminate'");
    return;
  }
  laminate_unused(c, p, "Poisson ratio",
                  "a laminate's Poisson effects are in its D12 and A12 (Plate model = 'laminate')");
  // The material table: materials 1..n, each with its required fields.
  int materials = 0, plies = 0;
  for (const MaterialField& f : kMaterial)
    for (const Entry* e : p.indexed(f.id)) materials = std::max(materials, e->index);
  for (const char* id : kPly)
    for (const Entry* e : p.indexed(id)) plies = std::max(plies, e->index);
  std::vector<std::vector<bool>> given(static_cast<std::size_t>(materials),
                                       std::vector<bool>(std::size(kMaterial), false));
  c.laminate.materials.assign(static_cast<std::size_t>(materials), {});
  for (std::size_t f = 0; f < std::size(kMaterial); ++f)
    for (const Entry* e : p.indexed(kMaterial[f].id)) {
      c.laminate.materials[static_cast<std::size_t>(e->index - 1)].*kMaterial[f].member =
          std::get<double>(e->value);
      given[static_cast<std::size_t>(e->index - 1)][f] = true;
    }
  const bool thermal = c.dimensional.delta_t != 0.0;
  for (int k = 1; k <= materials; ++k)
    for (std::size_t f = 0; f < std::size(kMaterial); ++f) {
      const bool needed = f < 5 || thermal;
      if (needed && !given[static_cast<std::size_t>(k - 1)][f]) {
        const std::string id(kMaterial[f].id);
        violate(fmt::format("{}({})", id.substr(0, id.size() - 3), k),
                fmt::format("missing: material {} of the laminate needs E1, E2, G12, nu12 and "
                            "density{}",
                            k, thermal ? " (and alpha1, alpha2 with a Temperature difference)" : ""));
      }
    }
  // The ply stack, bottom to top.
  c.laminate.plies.assign(static_cast<std::size_t>(plies), {});
  std::vector<std::array<bool, 3>> ply_given(static_cast<std::size_t>(plies), {false, false, false});
  for (const Entry* e : p.indexed("Ply material (k)")) {
    const int m = std::get<int>(e->value);
    if (!(m >= 1 && m <= materials))
      violate(e->identifier,
              fmt::format("material {} is not in the material table ({} material{} given: "
                          "Material E1 (1) ...)",
                          m, materials, materials == 1 ? "" : "s"));
    c.laminate.plies[static_cast<std::size_t>(e->index - 1)].material = m - 1;
    ply_given[static_cast<std::size_t>(e->index - 1)][0] = true;
  }
  for (const Entry* e : p.indexed("Ply angle (k)")) {
    const double a = std::get<double>(e->value);
    if (!(a >= -90.0 && a <= 90.0))
      violate(e->identifier, fmt::format("must be between -90 and 90 degrees (got {})", num(a)));
    c.laminate.plies[static_cast<std::size_t>(e->index - 1)].angle_deg = a;
    ply_given[static_cast<std::size_t>(e->index - 1)][1] = true;
  }
  for (const Entry* e : p.indexed("Ply thickness (k)")) {
    const double t = std::get<double>(e->value);
    if (!(t > 0)) violate(e->identifier, fmt::format("must be > 0 (got {})", num(t)));
    c.laminate.plies[static_cast<std::size_t>(e->index - 1)].thickness = t;
    ply_given[static_cast<std::size_t>(e->index - 1)][2] = true;
  }
  for (int k = 1; k <= plies; ++k)
    for (int f = 0; f < 3; ++f)
      if (!ply_given[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(f)]) {
        const std::string id(kPly[f]);
        violate(fmt::format("{}({})", id.substr(0, id.size() - 3), k),
                fmt::format("missing: ply {} of {} needs its material, angle and thickness "
                            "(plies are numbered 1, 2, ... from the bottom without gaps)",
                            k, plies));
      }
  if (plies == 0) {
    if (materials > 0)
      violate("Ply material (1)", "a material table without plies: give the ply stack (Ply "
                                  "material (k), Ply angle (k), Ply thickness (k))");
    if (c.dimensioned)
      violate("Plate model",
              "'laminate' with Dimensioned values = .true. needs the ply stack (Material ... (k), "
              "Ply ... (k)): D11, the mass per area and the thickness in SI come from it");
    if (thermal)
      violate("Temperature difference", "a laminate's thermal load needs its ply stack");
    if (c.trajectory.enabled && c.trajectory.dimensional)
      violate("Trajectory units",
              "'dimensional' needs D11 in SI, which a laminate without its ply stack does not "
              "have: give the ply stack, or a nondimensional trajectory");
    c.laminate_stiffness = c.laminate_given;
    c.laminate_stiffness.d11 = 1.0;
    c.laminate_stiffness.validate();  // Error(Input, "Laminate D22" / "Laminate A11", ...)
  } else {
    for (const char* id : kLaminateStiffnessIds)
      if (differs_from_default(p, id))
        violate(id, "is computed from the ply stack (Ply ... (k)); remove it");
    c.laminate_si = structure::laminate_stiffness(c.laminate);
    const double coupling = c.laminate_si.coupling();
    if (coupling > 1e-10) {
      // The first ply (from the bottom) that differs from its mirror image n + 1 - k: the one a
      // user (or a --grid axis over one ply) changed. A mirror-symmetric stack has B = 0, so
      // one exists; the message names it and its mirror.
      const auto& ps = c.laminate.plies;
      const std::size_t n = ps.size();
      std::string id = "Ply angle (1)", pair;
      for (std::size_t k = 0; k < n / 2; ++k) {
        const structure::Ply& lo = ps[k];
        const structure::Ply& hi = ps[n - 1 - k];
        const char* field = lo.angle_deg != hi.angle_deg   ? "Ply angle"
                            : lo.thickness != hi.thickness ? "Ply thickness"
                            : lo.material != hi.material   ? "Ply material"
                                                           : nullptr;
        if (field == nullptr) continue;
        id = fmt::format("{} ({})", field, k + 1);
        pair = fmt::format(" (ply {} is {} deg, {} m, material {}; its mirror ply {} is {} deg, "
                           "{} m, material {})",
                           k + 1, lo.angle_deg, lo.thickness, lo.material + 1, n - k,
                           hi.angle_deg, hi.thickness, hi.material + 1);
        break;
      }
      violate(id,
              fmt::format("the ply stack is not symmetric about its mid-plane{}: B != 0 (max "
                          "|B_ij| / (max |A_ij| h) = {:.3g}) couples in-plane stretching and "
                          "bending, which the plate model does not include (it would need the "
                          "in-plane displacements, or the Airy function coupled to W through B in "
                          "both the compatibility and the bending equation); it is refused rather "
                          "than run as a symmetric laminate. Make the stack symmetric",
                          pair, coupling));
    }
    c.laminate_stiffness = structure::nondimensional(c.laminate_si);
    c.laminate_from_plies = true;
    if (c.dimensioned) {
      const std::string why = "a laminate takes it from its ply stack";
      laminate_unused(c, p, "Youngs modulus", why);
      laminate_unused(c, p, "Thickness", why + " (the sum of Ply thickness (k))");
      laminate_unused(c, p, "Structure density", why + " (Material density (k))");
      laminate_unused(c, p, "Thermal expansion", why + " (Material alpha1/alpha2 (k))");
      c.dimensional.thickness = c.laminate_si.thickness;
      c.dimensional.structure_density = c.laminate_si.mass_per_area / c.laminate_si.thickness;
    }
  }
  if (c.nonlinear && !c.laminate_stiffness.has_inplane())
    violate("Nonlinear",
            "the von Karman membrane force of a laminate needs its in-plane stiffness (Laminate "
            "A11 ... A26, or a ply stack); give it, or set Nonlinear = .false.");
}

// The SI-only inputs of the flight: errors without Dimensioned values (a value given that would
// have no effect).
void check_flight_inputs_need_dimensioned(const Case& c) {
  if (c.dimensioned) return;
  const DimensionalInput& d = c.dimensional;
  const std::pair<const char*, bool> given[] = {
      {"Flight condition", d.flight_condition != "temperature"},
      {"Speed of sound", d.speed_of_sound != 0},
      {"Altitude", d.altitude != 0},
      {"Dynamic pressure", d.dynamic_pressure != 0},
      {"Flow speed", d.flow_speed != 0},
  };
  for (const auto& [id, set] : given)
    if (set)
      violate(id, "needs Dimensioned values = .true. (the panel in SI units); otherwise give "
                  "Lambda and Density ratio");
}

// Dimensioned values (eq. 5.2, 5.3): the SI inputs must be positive; lambda, mu and a/b are
// computed from them and overwrite the values given. The flow's rho, p and c come from the
// Flight condition; Dynamic pressure or Flow speed, when given, set lambda in place of
// rho (M c)^2 (Mach number and rho stay: mu and the aerodynamics).
void convert_dimensioned_values(Case& c, const ParameterSet& p) {
  check_flight_inputs_need_dimensioned(c);
  if (!c.dimensioned) return;
  const DimensionalInput& d = c.dimensional;
  // The flow's state as used (the given values, or the atmosphere's at the altitude).
  double rho = d.fluid_density, pres = d.pressure, temp = d.fluid_temperature, gas = d.gas_constant;
  const std::string& fc = d.flight_condition;
  if (fc != "speed of sound" && d.speed_of_sound != 0)
    violate("Speed of sound",
            fmt::format("is used only with Flight condition = 'speed of sound' (it is '{}'; got {})",
                        fc, num(d.speed_of_sound)));
  if (fc != "altitude" && d.altitude != 0)
    violate("Altitude", fmt::format("is used only with Flight condition = 'altitude' (it is '{}'; "
                                    "got {})",
                                    fc, num(d.altitude)));
  if (d.dynamic_pressure > 0 && d.flow_speed > 0)
    violate("Flow speed",
            fmt::format("give either Dynamic pressure or Flow speed, not both: each sets lambda "
                        "(got {} Pa and {} m/s)",
                        num(d.dynamic_pressure), num(d.flow_speed)));
  double c_sound = 0;
  if (fc == "altitude") {
    const std::string why = "Flight condition = 'altitude' takes rho, p and T from the standard "
                            "atmosphere";
    check_unused(c, p, "Fluid density", why);
    check_unused(c, p, "Pressure", why);
    check_unused(c, p, "Fluid temperature", why);
    check_unused(c, p, "Gas constant", why);
    const atmosphere::State st = atmosphere::us_standard_1976(d.altitude);  // Error(Input, Altitude)
    rho = st.density;
    pres = st.pressure;
    temp = st.temperature;
    gas = atmosphere::kSpecificGasConstant;
    c_sound = st.speed_of_sound;
    if (std::abs(d.isentropic_exponent - atmosphere::kGamma) > 1e-12)
      violate("Isentropic exponent",
              fmt::format("the standard atmosphere's speed of sound is for air, kappa = {}; with "
                          "Flight condition = 'altitude' leave Isentropic exponent at {} (got {})",
                          atmosphere::kGamma, atmosphere::kGamma, num(d.isentropic_exponent)));
  } else if (fc == "speed of sound") {
    if (!(d.speed_of_sound > 0))
      violate("Speed of sound",
              fmt::format("must be > 0 with Flight condition = 'speed of sound' (got {})",
                          num(d.speed_of_sound)));
    check_unused(c, p, "Fluid temperature",
                 "Flight condition = 'speed of sound' takes c from Speed of sound");
    c_sound = d.speed_of_sound;
  }
  const std::pair<const char*, double> inputs[] = {
      {"Edge a", d.edge_a},
      {"Edge b", d.edge_b},
      {"Youngs modulus", d.youngs_modulus},
      {"Thickness", d.thickness},
      {"Structure density", d.structure_density},
      {"Fluid density", rho},
      {"Pressure", pres},
      {"Isentropic exponent", d.isentropic_exponent},
      {"Gas constant", gas},
      {"Fluid temperature", fc == "speed of sound" ? 1.0 : temp},
  };
  // The panel's SI data must be given: the registry's defaults are appendix D's placeholders
  // (Youngs modulus = 4.739 Pa), never a panel's.
  // (A laminate's Youngs modulus, Thickness and Structure density come from its ply stack.)
  for (const char* id : {"Edge a", "Edge b", "Youngs modulus", "Thickness", "Structure density"})
    if (p.get(id).source == Source::Default &&
        !(c.laminate_from_plies && std::string_view(id) != "Edge a" && std::string_view(id) != "Edge b"))
      violate(id, fmt::format("must be given with Dimensioned values = .true. (the panel's SI "
                              "data: Edge a, Edge b, Youngs modulus, Thickness, Structure "
                              "density); the default {} is a placeholder",
                              p.get(id).value_text()));
  for (const auto& [id, v] : inputs) {
    if (!(v > 0)) {
      violate(id, fmt::format("must be > 0 with Dimensioned values = .true. (got {})", num(v)));
    }
  }
  if (fc == "speed of sound")  // the temperature of that c (for the record; c is what is used)
    temp = c_sound * c_sound / (d.isentropic_exponent * gas);
  DerivedValues& x = c.derived;
  const double h = d.thickness, a = d.edge_a;
  const structure::ModelDescriptor& model = structure::descriptor(c.plate_model);
  structure::PlateMaterial material;
  material.youngs_modulus = d.youngs_modulus;
  material.thickness = h;
  material.poisson = c.poisson;
  material.alpha = d.alpha;
  material.laminate = c.laminate_from_plies ? &c.laminate_si : nullptr;
  x.bending_stiffness = model.bending_stiffness(material);
  x.mass_per_area = c.laminate_from_plies ? c.laminate_si.mass_per_area : d.structure_density * h;
  x.speed_of_sound =
      c_sound > 0 ? c_sound : std::sqrt(d.isentropic_exponent * gas * temp);
  // The flow speed: M c, or given (Flow speed), or of the given dynamic pressure.
  x.velocity = d.flow_speed > 0         ? d.flow_speed
               : d.dynamic_pressure > 0 ? std::sqrt(2.0 * d.dynamic_pressure / rho)
                                        : c.mach * x.speed_of_sound;
  x.dynamic_pressure =
      d.dynamic_pressure > 0 ? d.dynamic_pressure : 0.5 * rho * x.velocity * x.velocity;
  x.time_scale = std::sqrt(x.mass_per_area * a * a * a * a / x.bending_stiffness);
  x.lambda = d.dynamic_pressure > 0
                 ? 2.0 * d.dynamic_pressure * a * a * a / x.bending_stiffness
                 : rho * x.velocity * x.velocity * a * a * a / x.bending_stiffness;
  x.lambda_check =
      d.isentropic_exponent * c.mach * c.mach * pres * a * a * a / x.bending_stiffness;
  x.mu = rho * a / x.mass_per_area;
  x.aspect_ratio = a / d.edge_b;
  x.fluid_density = rho;
  x.pressure = pres;
  x.temperature = temp;
  x.available = true;
  c.lambda = x.lambda;
  c.mu = x.mu;
  c.aspect_ratio = x.aspect_ratio;
  if (d.dynamic_pressure > 0 || d.flow_speed > 0) {
    // An off-design point: lambda from q (or U), Mach number and mu from the flight condition.
    const char* id = d.dynamic_pressure > 0 ? "Dynamic pressure" : "Flow speed";
    const Entry e = p.get(id);
    const double q_flight = 0.5 * rho * std::pow(c.mach * x.speed_of_sound, 2);
    c.diagnostics.push_back(
        {Level::Note, e.source == Source::File ? e.file : p.file(), e.line, id,
         fmt::format("lambda = 2 q a^3/D = {:.6g} with q = {:.6g} Pa ({:.4g} x the flight "
                     "condition's rho (M c)^2/2 = {:.6g} Pa); Mach number {} and mu = {:.6g} as "
                     "given",
                     x.lambda, x.dynamic_pressure, x.dynamic_pressure / q_flight, q_flight,
                     num(c.mach), x.mu)});
    return;
  }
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

// Thermal load (docs/input.md, "Thermal loads"): a uniform temperature rise of a panel whose
// edges are restrained in-plane is the biaxial compression N = -E h alpha Delta T / (1 - nu),
// i.e. N a^2/D = -R_T, added to the given pre-stress. A Delta T that would have no effect, or
// two thermal inputs, are errors: a given value is never dropped. (By value, not by source: a
// stored case read back from a history has every identifier set.)
void apply_thermal_load(Case& c) {
  const DimensionalInput& d = c.dimensional;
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
    } else if (c.plate_model == structure::ModelKind::Laminate) {
      // The plies' expansion (read_laminate checked that every material has its alpha1, alpha2):
      // N = -N_T Delta T on the restrained panel, mapped to Pre-stress Rx, Ry over D11.
      structure::PlateMaterial m;
      m.thickness = c.laminate_si.thickness;
      m.laminate = &c.laminate_si;
      const structure::ThermalLoad r =
          structure::descriptor(c.plate_model).thermal_load(m, dT, d.edge_a);
      c.thermal_load = r.x;
      c.thermal_load_y = r.y;
    } else if (!(alpha > 0.0)) {
      violate("Thermal expansion",
              fmt::format("must be > 0 with a Temperature difference (got {})", num(alpha)));
    } else {
      structure::PlateMaterial m;
      m.youngs_modulus = d.youngs_modulus;
      m.thickness = d.thickness;
      m.poisson = c.poisson;
      m.alpha = alpha;
      const structure::ThermalLoad r =
          structure::descriptor(c.plate_model).thermal_load(m, dT, d.edge_a);
      c.thermal_load = r.x;
      c.thermal_load_y = r.y;
    }
  } else if (alpha < 0.0) {
    violate("Thermal expansion", fmt::format("must be >= 0 (got {})", num(alpha)));
  }
  // The non-dimensional Thermal load (and the isotropic plate's): biaxial, equal.
  if (dT == 0.0 || c.plate_model != structure::ModelKind::Laminate) c.thermal_load_y = c.thermal_load;
  c.prestress_x -= c.thermal_load;
  c.prestress_y -= c.thermal_load_y;
}

// The panel's a/b, lambda and mu as used (given, or computed from the dimensioned values).
void check_panel_ratios(const Case& c) {
  at_least("Aspect ratio", c.aspect_ratio, 0);
  if (c.aspect_ratio == 0 && c.modes_y != 1) {
    violate("Spanwise modes",
            fmt::format("must be 1 for the 2-D panel (Aspect ratio = 0) (got {})", c.modes_y));
  }
  at_least("Lambda", c.lambda, 0);
  at_least("Density ratio", c.mu, 0);
  if (aero::descriptor(c.aero).needs_density_ratio == aero::Capability::Yes && !(c.mu > 0)) {
    violate("Density ratio", fmt::format("must be > 0 with Aerodynamic model = '{}' (got {})",
                                         aero::to_string(c.aero), num(c.mu)));
  }
}

// Third-order piston theory: h/a (its nonlinear terms scale with w/a = (h/a) W) and the ratio
// of specific heats (`Isentropic exponent`, default 1.4).
void set_third_order_piston(Case& c) {
  const DimensionalInput& d = c.dimensional;
  c.piston_gamma = d.isentropic_exponent;
  if (aero::descriptor(c.aero).options != aero::OptionsUsed::Piston ||
      c.piston_theory != aero::PistonTheory::ThirdOrder)
    return;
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

// Initial displ. (k) / Initial velocity (k): k beyond the modes is ignored with a warning.
void set_initial_conditions(Case& c, const ParameterSet& p) {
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
        Diagnostic d{Level::Warning, e->file, e->line, e->identifier,
                     fmt::format("mode {} does not exist (Number of modes x Spanwise modes = {}); "
                                 "ignored",
                                 e->index, total)};
        d.kind = Kind::Ignored;
        c.diagnostics.push_back(std::move(d));
      }
    }
  }
}

// Modal damping ratio (every natural mode) and Damping ratio of mode (k) (mode k in place of
// it): zeta_k in [0, 1]; k beyond the modes is ignored with a warning.
void set_modal_damping(Case& c, const ParameterSet& p) {
  const int total = c.total_modes();
  c.mode_damping.assign(static_cast<std::size_t>(total), c.modal_damping_ratio);
  for (const Entry* e : p.indexed("Damping ratio of mode (k)")) {
    const double z = std::get<double>(e->value);
    if (!(z >= 0 && z <= 1))
      violate(e->identifier, fmt::format("must be >= 0 and <= 1 (got {})", num(z)));
    if (e->index <= total) {
      c.mode_damping[static_cast<std::size_t>(e->index - 1)] = z;
    } else {
      c.diagnostics.push_back(
          {Level::Warning, e->file, e->line, e->identifier,
           fmt::format("mode {} does not exist (Number of modes x Spanwise modes = {}); ignored",
                       e->index, total)});
    }
  }
  if (std::all_of(c.mode_damping.begin(), c.mode_damping.end(), [](double z) { return z == 0; }))
    c.mode_damping.clear();
}

void check_iteration(const Case& c, const ParameterSet& p) {
  const IterationOptions& it = c.iteration;
  if (!it.enabled) return;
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

void check_analysis(const Case& c) {
  const AnalysisConfig& an = c.analysis;
  const analysis::Options& o = an.options;
  if (!an.enabled) return;
  if (!(an.point >= 1 && an.point <= c.plot_points)) {
    violate("Analyse sol. at point",
            fmt::format("must be >= 1 and <= Plot points ({}) with Analyse solution = .true. "
                        "(got {})",
                        c.plot_points, an.point));
  }
  at_least("No. of values to comp.", o.n_slopes, 1);
  at_least("Min. stable amplitudes", o.min_stable_amplitudes, 1);
  greater("Max. allowed deviation", o.max_allowed_deviation, 0);
  greater("Max. amp. fluctuation", o.max_amp_fluctuation, 0);
  at_least("Skip until tau", o.skip_until_tau, 0);
  at_least("Nr. of skipped amp.", o.n_skipped_amplitudes, 0);
  at_least("Analysis increment", an.increment, 1);
}

void check_adjustment(const Case& c, const ParameterSet& p) {
  const AdjustmentOptions& adj = c.adjustment;
  if (!adj.enabled) return;
  check_study_parameter("Adjustment parameter", adj.parameter, c.dimensioned, p);
  if (!(adj.lower < adj.upper)) {
    violate("Lower range value", fmt::format("must be < Upper range value ({}) (got {})",
                                             num(adj.upper), num(adj.lower)));
  }
  greater("Range precision", adj.precision, 0);
  at_least("Max. adjustment steps", adj.max_steps, 1);
  at_least("Expand upper range by", adj.expand_upper_by, 0);
}

// The trajectory reader converts dimensional rows with the panel's SI data: given values (the
// registry's defaults are appendix D's placeholders, e.g. Youngs modulus = 4.739 Pa, never a
// panel's), each > 0.
void check_trajectory(Case& c, const ParameterSet& p) {
  TrajectoryOptions& tr = c.trajectory;
  const DimensionalInput& d = c.dimensional;
  tr.edge_a = d.edge_a;
  tr.youngs_modulus = d.youngs_modulus;
  tr.thickness = d.thickness;
  tr.structure_density = d.structure_density;
  tr.isentropic_exponent = d.isentropic_exponent;
  if (!tr.enabled) return;
  if (tr.file.empty())
    violate("Trajectory file", "must not be empty with Compute trajectory = .true.");
  at_least("1st line of data", tr.first_data_line, 1);
  greater("Trajectory a3/D factor", tr.a3_over_d_factor, 0);
  if (tr.dimensional) {
    const std::pair<const char*, double> need[] = {{"Edge a", d.edge_a},
                                                   {"Youngs modulus", d.youngs_modulus},
                                                   {"Thickness", d.thickness},
                                                   {"Structure density", d.structure_density}};
    for (const auto& [id, v] : need) {
      if (p.get(id).source == Source::Default &&
          !(c.laminate_from_plies && std::string_view(id) != "Edge a"))
        violate(id, fmt::format("must be given with Trajectory units = 'dimensional': the rows are "
                                "converted with the panel's SI data (Edge a, Youngs modulus, "
                                "Thickness, Structure density); the default {} is a placeholder",
                                num(v)));
      if (!(v > 0))
        violate(id,
                fmt::format("must be > 0 with Trajectory units = 'dimensional' (got {})", num(v)));
    }
    if (tr.static_pressure && !(d.isentropic_exponent > 0))
      violate("Isentropic exponent",
              fmt::format("must be > 0 with Trajectory pressure = '{}' (got {})",
                          tr.atmosphere ? "atmosphere" : "static", num(d.isentropic_exponent)));
  } else if (tr.atmosphere || tr.altitude) {
    violate("Trajectory pressure",
            tr.altitude ? "'altitude' needs Trajectory units = 'dimensional' (rows t [s], M, Z [m])"
                        : "'atmosphere' needs Trajectory units = 'dimensional' (rows t, M, rho, p)");
  }
}

// The first `No. of plot periods` windows (Start/End surface plot(k)); the rest are unused.
void read_surface_windows(Case& c, const ParameterSet& p) {
  const int periods = p.integer("No. of plot periods");  // 0..kMaxPlotPeriods (its rule)
  for (int k = 1; k <= periods; ++k) {
    const std::string start_id = fmt::format("Start surface plot({})", k);
    const std::string end_id = fmt::format("End surface plot({})", k);
    c.surface.windows.push_back({p.real(start_id), p.real(end_id)});
  }
}

void check_surface_output(const Case& c) {
  if (!c.plot_surface) return;
  at_least("Surface plot period", c.surface.period, 1);
  for (std::size_t k = 1; k <= c.surface.windows.size(); ++k) {
    const SurfaceWindow& w = c.surface.windows[k - 1];
    if (!(w.end >= w.start)) {
      violate(fmt::format("End surface plot({})", k),
              fmt::format("must be >= Start surface plot({}) ({}) (got {})", k, num(w.start),
                          num(w.end)));
    }
  }
}

}  // namespace

// The registry binds every value to its field (bind_fields) and checks each identifier's own
// rule; the steps after that check what needs several values, in this order (the first
// violation is the error).
Case build_case(const ParameterSet& p) {
  Case c;
  bind_fields(c, p);
  check_identifier_rules(p);
  imply_admittance_interpolation(c);
  check_mach_for_aero_model(c);
  check_time_steps(c);
  read_laminate(c, p);
  convert_dimensioned_values(c, p);
  apply_thermal_load(c);
  check_panel_ratios(c);
  set_third_order_piston(c);
  set_initial_conditions(c, p);
  set_modal_damping(c, p);
  check_iteration(c, p);
  check_analysis(c);
  check_adjustment(c, p);
  check_trajectory(c, p);
  read_surface_windows(c, p);
  check_surface_output(c);
  return c;
}

SourceLocation value_location(const ParameterSet& p, std::string_view identifier,
                              const std::string& file) {
  const Entry* entry = identifier.empty() ? nullptr : p.find(identifier);
  if (entry && entry->source == Source::File && entry->line > 0) return {entry->file, entry->line};
  if (entry && entry->source == Source::Override) return {"--set"};
  if (entry && entry->source == Source::Default) return {file + " (default value)"};
  return {file};
}

Case build_case_located(const ParameterSet& p, const std::string& file) {
  try {
    return build_case(p);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Input) throw;
    // The rule names its identifier as the subject: the location is where that value came from
    // (its file and line; else "--set" or "<file> (default value)").
    throw e.located(value_location(p, e.subject(), file));
  }
}

}  // namespace taifun::input
