// Every value of every Choice enumeration through every conversion: the
// edge condition (modes::Edge) and the input's AeroModelKind, Interpolation and
// IntegrationMethod, PistonTheory. A value added to an enumeration and to its array but missed by
// one of the conversions fails here; one missed in a to_string switch fails to compile (-Wswitch
// with -Werror). The mode family and its one Gauss–Legendre rule are checked alongside.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "aero/potential/admittance.hpp"
#include "aero/potential/detail/correlation.hpp"
#include "core/error.hpp"
#include "input/detail/case.hpp"
#include "input/parameters.hpp"
#include "input/registry.hpp"
#include "io/admittance_file.hpp"
#include "h5/hdf5.hpp"
#include "modes/beam_functions.hpp"
#include "modes/edge.hpp"
#include "structure/plate.hpp"
#include "surface/surface.hpp"

using namespace taifun;

namespace {

input::Case build(const std::string& text) {
  return input::build_case(input::ParameterSet::parse(text, "case.inp"));
}

// The registry's words of a Choice identifier, as a set (the order is the registry's own).
std::set<std::string> registry_words(const char* identifier) {
  const auto& c = input::spec(identifier).choices;
  return {c.begin(), c.end()};
}

template <class E, std::size_t N>
std::set<std::string> enum_words(const std::array<E, N>& all) {
  const auto w = input::choice_words(all);
  EXPECT_EQ(w.size(), N) << "a word for every value";
  return {w.begin(), w.end()};
}

}  // namespace

TEST(InputChoices, EveryEdgeConditionThroughEveryConversion) {
  EXPECT_EQ(registry_words("Boundary constraints"), enum_words(modes::kEdges));
  std::set<modes::Family> families;
  for (const modes::Edge e : modes::kEdges) {
    const std::string word(modes::to_string(e));
    SCOPED_TRACE(word);
    ASSERT_FALSE(word.empty());
    EXPECT_EQ(modes::parse_edge(word), e);
    EXPECT_NE(modes::edge_words().find("'" + word + "'"), std::string::npos);
    // Input file -> Case -> plate model and surface spec (elastic edges with their stiffness).
    const bool elastic = e == modes::Edge::Elastic;
    const double k = elastic ? 10.0 : 0.0;
    const input::Case c = build("Boundary constraints = '" + word + "'\n" +
                                (elastic ? "Rotational stiffness x = 10\nRotational stiffness y = 10\n"
                                         : ""));
    EXPECT_EQ(c.bc, e);
    const modes::Family f = modes::family(e, k);
    EXPECT_NE(f, modes::Family::Unit);
    families.insert(f);
    structure::PlateSpec ps;
    ps.edges = e;
    ps.stiffness_x = k;
    ps.modes_x = 2;
    EXPECT_EQ(structure::PlateModel(ps).family_x(), f);
    EXPECT_EQ(surface::spec_from_config(input::configure(c)).edges, e);
    EXPECT_EQ(surface::spec_from_config(input::configure(c)).stiffness_x, k);
    EXPECT_EQ(surface::parse_edges(word, "test"), e);
    // The admittance file stores the word and reads it back to the value.
    aero::AdmittanceSpec as;
    as.mach = 2.0;
    as.edges = e;
    as.stiffness_x = k;
    as.modes_x = 1;
    as.ds = 0.05;
    aero::AccuracyOptions acc;
    const aero::AdmittanceTable t = aero::compute_admittance(as, acc);
    io::File mem = io::File::create_in_memory();
    io::write_admittance(mem, t, acc);
    io::File back = io::File::open_image(mem.close_to_image());
    EXPECT_EQ(back.string_attr("edges"), word);
    EXPECT_EQ(io::read_admittance(back).spec.edges, e);
    EXPECT_NE(io::cache_key_text(as, acc).find("edges=" + word + "\n"), std::string::npos);
    // The stiffness is in the key (and the file) of elastic edges only: a pinned table is never
    // served for an elastic case, and every other key is what it always was.
    EXPECT_EQ(io::cache_key_text(as, acc).find("stiffness_x=10\n") != std::string::npos, elastic);
    EXPECT_EQ(back.has_attr("stiffness_x"), elastic);
    EXPECT_EQ(io::read_admittance(back).spec.stiffness_x, k);
  }
  EXPECT_EQ(families.size(), modes::kEdges.size()) << "every edge condition its own family";
  EXPECT_FALSE(modes::parse_edge("free").has_value());
  EXPECT_FALSE(modes::parse_edge("Pinned").has_value()) << "the registry canonicalises case";
  EXPECT_THROW(surface::parse_edges("free", "test"), Error);
}

TEST(InputChoices, EveryInputEnumerationThroughTheCaseBuilder) {
  EXPECT_EQ(registry_words("Aerodynamic model"), enum_words(aero::kModelKinds));
  EXPECT_EQ(registry_words("Interpolation type"), enum_words(aero::kKernelInterpolations));
  EXPECT_EQ(registry_words("Integration method"), enum_words(integrate::kMethods));
  EXPECT_EQ(registry_words("Piston theory"), enum_words(aero::kPistonTheories));
  for (const auto v : aero::kModelKinds) {
    const std::string word(to_string(v));
    // Potential flow needs a Mach number above 1 (the default 1.35 is).
    EXPECT_EQ(build("Aerodynamic model = '" + word + "'\n").aero, v) << word;
  }
  for (const auto v : aero::kPistonTheories) {
    const std::string word(to_string(v));
    EXPECT_EQ(build("Aerodynamic model = 'piston'\nPiston theory = '" + word +
                    "'\nThickness ratio = 0.01\n")
                  .piston_theory,
              v)
        << word;
  }
  for (const auto v : aero::kKernelInterpolations) {
    const std::string word(to_string(v));
    EXPECT_EQ(build("Interpolation type = '" + word + "'\n").admittance.interpolation, v) << word;
  }
  for (const auto v : integrate::kMethods) {
    const std::string word(to_string(v));
    EXPECT_EQ(build("Integration method = '" + word + "'\n").integration_method, v) << word;
  }
}

TEST(InputChoices, ModeFamilyExponentialSumsEqualTheFunctions) {
  for (const modes::Family f : {modes::Family::Pinned, modes::Family::Clamped, modes::Family::Unit})
    for (int m = 1; m <= 7; ++m) {
      const modes::ExpSum e = modes::exp_sum(f, m);
      int qmax = 0;
      for (const auto& [q, c] : e.terms) qmax = std::max(qmax, std::abs(q));
      EXPECT_EQ(qmax, modes::max_wavenumber(f, m)) << modes::to_string(f) << " m=" << m;
      for (double xi : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        EXPECT_NEAR(e(xi).real(), modes::eval(f, m, xi), 1e-13);
        EXPECT_NEAR(e(xi).imag(), 0.0, 1e-13);
        EXPECT_NEAR(e.derivative()(xi).real(), modes::eval(f, m, xi, 1), 1e-11);
      }
    }
}

TEST(InputChoices, OneGaussLegendreRuleExactToItsDegree) {
  for (int n : {1, 2, 5, 12, 40}) {
    const modes::GaussRule g = modes::gauss_legendre(n);
    ASSERT_EQ(g.x.size(), static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(g.x[i], -g.x[n - 1 - i]) << "symmetric nodes";
      EXPECT_EQ(g.w[i], g.w[n - 1 - i]) << "symmetric weights";
      if (i > 0) {
        EXPECT_LT(g.x[i - 1], g.x[i]) << "ascending";
      }
    }
    // int_{-1}^{1} x^k dx for every k <= 2n - 1.
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += g.w[i] * std::pow(g.x[i], k);
      const double exact = k % 2 ? 0.0 : 2.0 / (k + 1);
      EXPECT_NEAR(sum, exact, 1e-14) << "n=" << n << " k=" << k;
    }
    // The composite rule of the plate integrals is built on the same nodes.
    const auto q = modes::Quadrature::gauss_legendre(n, 1, -1.0, 1.0);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(q.x[i], g.x[i], 1e-15);
      EXPECT_NEAR(q.w[i], g.w[i], 1e-15);
    }
  }
}

// The schemas (schemas/*.json, the file layouts' source of truth) list the edge words in the
// "enum" of every "edges" attribute: the same words as modes::kEdges, in every schema.
TEST(InputChoices, SchemasListEveryEdgeWord) {
  const std::set<std::string> expected = enum_words(modes::kEdges);
  for (const char* name :
       {"admittance.json", "history.json", "surface.json", "kernel-transform.json"}) {
    const std::string path = std::string(TAIFUN_SOURCE_DIR) + "/schemas/" + name;
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    int found = 0;
    for (std::size_t at = text.find("\"edges\""); at != std::string::npos;
         at = text.find("\"edges\"", at + 1)) {
      // The object of this "edges" entry: up to its closing brace.
      const std::string entry = text.substr(at, text.find('}', at) - at);
      const std::size_t open = entry.find('['), close = entry.find(']');
      if (entry.find("\"enum\"") == std::string::npos || open == std::string::npos) continue;
      std::set<std::string> words;
      for (std::size_t q = entry.find('"', open); q < close; q = entry.find('"', q + 1)) {
        const std::size_t e = entry.find('"', q + 1);
        words.insert(entry.substr(q + 1, e - q - 1));
        q = e;
      }
      EXPECT_EQ(words, expected) << path << " at offset " << at;
      ++found;
    }
    EXPECT_GE(found, 1) << path << ": no \"edges\" enum found";
  }
}
