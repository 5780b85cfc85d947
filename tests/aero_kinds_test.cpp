// The aerodynamic models as descriptors (aero/kinds.hpp): every kind declares every capability,
// and each declared capability is what the program does with the kind (the input's rules, the
// tables a run needs, the time-domain model, the flutter boundary, the resource estimate).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "aero/kinds.hpp"
#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "input/resources.hpp"
#include "integrate/integrate.hpp"
#include "run/simulation.hpp"
#include "stability/boundary.hpp"

namespace {

using namespace taifun;

TEST(AeroKinds, EveryKindDeclaresEveryCapability) {
  for (const aero::ModelKind k : aero::kModelKinds) {
    const aero::ModelDescriptor& d = aero::descriptor(k);
    SCOPED_TRACE(std::string(aero::to_string(k)));
    EXPECT_EQ(d.kind, k);
    EXPECT_FALSE(d.title.empty());
    EXPECT_FALSE(aero::to_string(k).empty());
    EXPECT_NE(d.mach, aero::MachRule::Undeclared);
    EXPECT_NE(d.needs_density_ratio, aero::Capability::Undeclared);
    EXPECT_NE(d.tables, aero::TablesNeeded::Undeclared);
    EXPECT_NE(d.frequency_domain, aero::FrequencyDomain::Undeclared);
    EXPECT_NE(d.lyapunov, aero::Capability::Undeclared);
    EXPECT_NE(d.trajectories, aero::Capability::Undeclared);
    EXPECT_NE(d.options, aero::OptionsUsed::Undeclared);
    EXPECT_NE(d.make, nullptr);
  }
}

// A small 2-D pinned panel at M = 2 with the kind's word.
input::ParameterSet small_case(aero::ModelKind k, const std::string& extra = "") {
  return input::ParameterSet::parse(
      "Aerodynamic model = '" + std::string(aero::to_string(k)) +
          "'\nBoundary constraints = 'pinned'\nAspect ratio = 0\nNumber of modes = 4\n"
          "Mach number = 2\nLambda = 100\nDensity ratio = 0.1\nDelta tau = 0.001\n"
          "Max tau = 0.05\nInitial velocity (1) = 0.01\nNonlinear = .false.\n" +
          extra,
      "kinds.inp");
}

bool refused(const input::ParameterSet& p) {
  try {
    (void)input::configure(p);
  } catch (const Error& e) {
    return e.kind() == ErrorKind::Input;
  }
  return false;
}

TEST(AeroKinds, TheDeclaredCapabilitiesAreWhatTheProgramDoes) {
  for (const aero::ModelKind k : aero::kModelKinds) {
    const aero::ModelDescriptor& d = aero::descriptor(k);
    SCOPED_TRACE(std::string(aero::to_string(k)));
    // The input's word reaches the configuration.
    const input::Configuration c = input::configure(small_case(k));
    EXPECT_EQ(c.aero.kind, k);
    // The Mach and density-ratio rules.
    EXPECT_EQ(refused(small_case(k, "Mach number = 1\n")), !d.mach_allowed(1.0));
    EXPECT_EQ(refused(small_case(k, "Density ratio = 0\n")),
              d.needs_density_ratio == aero::Capability::Yes);
    // The tables: needed by the assembly, counted by the resource estimate.
    const bool tables = d.tables == aero::TablesNeeded::Admittance;
    EXPECT_EQ(input::estimate_resources(c).table_rows > 0, tables);
    integrate::AeroResources res;
    if (tables) {
      EXPECT_THROW((void)integrate::assemble(c, res), Error);
      res.table = std::make_shared<const aero::AdmittanceTable>(
          aero::compute_admittance(integrate::admittance_spec(c)));
    }
    // The time-domain model marches.
    const integrate::Simulation sim = integrate::assemble(c, res);
    ASSERT_TRUE(sim.aero);
    EXPECT_FALSE(sim.aero->name().empty());
    const integrate::RunSummary r = integrate::integrate(*sim.plate, *sim.aero, sim.flow,
                                                         sim.options, sim.q0, sim.qdot0, {});
    EXPECT_EQ(r.status, integrate::Status::Completed) << r.message;
    // The flutter boundary: none, or an onset of the 2-D pinned panel at M = 2.
    if (d.frequency_domain == aero::FrequencyDomain::NoBoundary) {
      EXPECT_THROW((void)stability::flutter_point(c, 2.0, {}), Error);
    } else {
      const stability::BoundaryPoint b = stability::flutter_point(c, 2.0, {});
      EXPECT_TRUE(b.found);
      EXPECT_GT(b.lambda_crit, 100.0);
    }
  }
}

// The boundary file's `aerodynamics` attribute (schemas/boundary.json) lists the words of the
// kinds that have a flutter boundary, no more, no fewer.
TEST(AeroKinds, TheBoundarySchemaListsEveryKindWithABoundary) {
  std::set<std::string> expected;
  for (const aero::ModelKind k : aero::kModelKinds)
    if (aero::descriptor(k).frequency_domain != aero::FrequencyDomain::NoBoundary)
      expected.insert(std::string(aero::to_string(k)));
  const std::string path = std::string(TAIFUN_SOURCE_DIR) + "/schemas/boundary.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("\"aerodynamics\"");
  ASSERT_NE(at, std::string::npos) << path;
  const std::size_t open = text.find('[', at), close = text.find(']', at);
  ASSERT_LT(open, close) << path << ": no enum of \"aerodynamics\"";
  std::set<std::string> words;
  for (std::size_t q = text.find('"', open); q < close; q = text.find('"', q + 1)) {
    const std::size_t e = text.find('"', q + 1);
    words.insert(text.substr(q + 1, e - q - 1));
    q = e;
  }
  EXPECT_EQ(words, expected) << path;
}

}  // namespace
