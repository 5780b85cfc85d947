// The configuration-to-spec step (input::admittance_spec) sets every field of the admittance
// spec's field list (aero::admittance_fields(): the cache key, file attributes, mismatch
// message and transform key are generated from it) from the input. Every identifier of the
// registry is perturbed in turn (a real scaled, an integer + 1, a flag flipped, every other word
// of a choice) from a potential-flow case; each field of the list must change for at least one
// of them. A field added to AdmittanceSpec and to its list but not set from the Configuration
// (a yaw angle that stays at its default whatever the input says: one cache entry for every
// yaw, silently) fails here, naming the field.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "input/registry.hpp"
#include "modes/basis.hpp"

namespace {

using namespace taifun;

// A 3-D potential-flow case whose table grid is given (Set delta s, Set nr. of time steps), so
// that every field has a value from the input.
const char* const kBase =
    "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = 1\n"
    "Number of modes = 3\nSpanwise modes = 2\nMach number = 1.5\nLambda = 100\n"
    "Density ratio = 0.1\nDelta tau = 0.001\nMax tau = 1\nSet delta s = .true.\n"
    "Delta s = 0.02\nSet nr. of time steps = .true.\nNumber of time steps = 400\n";
// The same case with elastic edges (whose stiffness fields exist only then).
const std::string kElasticBase = std::string(kBase) +
                                 "Boundary constraints = 'elastic'\nRotational stiffness x = 3\n"
                                 "Rotational stiffness y = 5\n";

// The values to try for an identifier, in input syntax, from its current value.
std::vector<std::string> perturbations(const input::ParameterSpec& spec, const input::Entry& e) {
  switch (spec.type) {
    case input::ValueType::Real: {
      if (!std::holds_alternative<double>(e.value)) return {};
      const double v = std::get<double>(e.value);
      return {fmt::format("{:.17g}", v * 1.25 + 0.1), fmt::format("{:.17g}", v * 0.8 - 0.05)};
    }
    case input::ValueType::Int: {
      const int v = std::get<int>(e.value);
      return {std::to_string(v + 1), std::to_string(v - 1)};
    }
    case input::ValueType::Bool:
      return {std::get<bool>(e.value) ? ".false." : ".true."};
    case input::ValueType::Choice: {
      std::vector<std::string> out;
      for (const std::string& w : spec.choices)
        if (w != std::get<std::string>(e.value)) out.push_back("'" + w + "'");
      return out;
    }
    case input::ValueType::String:
    case input::ValueType::Identifier:
      return {};  // file names, titles and study parameters name no field of a table
  }
  return {};
}

TEST(SpecFromConfiguration, EveryAdmittanceFieldIsSetFromTheInput) {
  const auto& fields = aero::admittance_fields();
  std::map<std::string, std::set<std::string>> moved_by;  // field -> identifiers that move it
  int tried = 0;
  for (const std::string& text : {std::string(kBase), kElasticBase}) {
  const input::ParameterSet base = input::ParameterSet::parse(text, "spec.inp");
  const aero::AdmittanceSpec reference = input::admittance_spec(input::configure(base));
  for (const input::ParameterSpec& spec : input::registry()) {
    if (spec.indexed) continue;  // initial conditions and windows: no table field
    for (const std::string& value : perturbations(spec, base.get(spec.identifier))) {
      input::ParameterSet p = base;
      try {
        p.apply_override(spec.identifier + " = " + value);
        const aero::AdmittanceSpec s = input::admittance_spec(input::configure(p));
        ++tried;
        for (const auto& f : fields)
          if (modes::field_text(f, s) != modes::field_text(f, reference))
            moved_by[f.name].insert(spec.identifier);
      } catch (const Error&) {
        // an illegal value for this case: no configuration to compare
      }
    }
  }
  }
  EXPECT_GT(tried, 50) << "too few identifiers could be perturbed to say anything";
  for (const auto& f : fields)
    EXPECT_FALSE(moved_by[f.name].empty())
        << "admittance field '" << f.name << "' (" << f.label
        << ") does not follow any input identifier: input::admittance_spec does not set it from "
           "the Configuration";
  // The fields follow the identifiers that say so (a mapping to the wrong field fails too).
  const std::map<std::string, std::string> owner = {
      {"mach", "Mach number"},       {"aspect_ratio", "Aspect ratio"},
      {"edges", "Boundary constraints"}, {"nx", "Number of modes"},
      {"ny", "Spanwise modes"},      {"ds", "Delta s"},
      {"nsteps", "Number of time steps"}, {"stiffness_x", "Rotational stiffness x"},
      {"stiffness_y", "Rotational stiffness y"}};
  for (const auto& [field, identifier] : owner)
    EXPECT_TRUE(moved_by[field].count(identifier))
        << "'" << identifier << "' does not move admittance field '" << field << "'";
}

}  // namespace
