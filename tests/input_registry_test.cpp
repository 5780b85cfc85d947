// The identifier registry: one table, every identifier of appendix D plus the TAIFUN extensions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "input/detail/case.hpp"
#include "input/parameters.hpp"
#include "input/registry.hpp"

namespace {

using namespace taifun::input;

std::string fmt_double(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

TEST(InputRegistry, SizeAndUniqueKeys) {
  // 86 scalar identifiers of appendix D, 4 indexed ones, 9 TAIFUN extensions (the last three:
  // Thermal load, Temperature difference, Thermal expansion).
  // + Piston theory, Thickness ratio; + the SI front end: Modal damping ratio, Damping ratio
  // of mode (k), Flight condition, Speed of sound, Altitude, Dynamic pressure, Flow speed;
  // + the laminate: Plate model, Laminate D12 ... D26 and A11 ... A26 (11), Material ... (k)
  // (7), Ply material/angle/thickness (k) (3); + Flow angle (yawed flow); + elastic edges:
  // Rotational stiffness x, y.
  EXPECT_EQ(registry().size(), 133u);
  std::set<std::string> keys;
  for (const auto& s : registry()) {
    EXPECT_TRUE(keys.insert(s.key + (s.indexed ? "(k)" : "")).second) << s.identifier;
    EXPECT_FALSE(s.description.empty()) << s.identifier;
    EXPECT_FALSE(s.unit.empty()) << s.identifier;
    EXPECT_FALSE(s.maps_to.empty()) << s.identifier;
    EXPECT_FALSE(s.section.empty()) << s.identifier;
    EXPECT_EQ(s.type == ValueType::Choice, !s.choices.empty()) << s.identifier;
  }
}

// Every identifier reaches the Case: a row either binds a field (set and get) or names the
// build_case step that reads it; no two rows bind the same field. A new row without a binding
// fails here (and a value that is read nowhere is the silent failure to avoid).
TEST(InputRegistry, EveryIdentifierIsBoundToACaseField) {
  const std::set<std::string> steps = {"set_initial_conditions", "read_surface_windows",
                                       "set_modal_damping", "read_laminate"};
  std::set<std::string> fields;
  for (const auto& s : registry()) {
    const Binding& b = s.binding;
    EXPECT_FALSE(b.field.empty()) << s.identifier << ": no Case field";
    EXPECT_TRUE(fields.insert(b.field).second)
        << s.identifier << ": field " << b.field << " is bound twice";
    EXPECT_EQ(s.maps_to.rfind(b.field, 0), 0u) << s.identifier << ": maps_to " << s.maps_to;
    if (b.set) {
      EXPECT_NE(b.get, nullptr) << s.identifier;
      EXPECT_TRUE(b.step.empty()) << s.identifier;
      EXPECT_FALSE(s.indexed) << s.identifier << ": an indexed value needs a step";
    } else {
      EXPECT_TRUE(steps.count(b.step))
          << s.identifier << ": neither a setter nor a known step ('" << b.step << "')";
    }
  }
}

// Binding each value: the default case holds every identifier's default in its field, and a
// value set on a field-bound identifier is the value its field holds (each identifier alone,
// so that the cross-field rules of the others hold).
TEST(InputRegistry, EveryBoundFieldHoldsItsValue) {
  const ParameterSet defaults;
  const Case c = build_case(defaults);
  for (const auto& s : registry()) {
    if (!s.binding.get) continue;
    EXPECT_EQ(s.binding.get(c), defaults.get(s.identifier).value) << s.identifier;
  }
  int changed = 0;
  for (const auto& s : registry()) {
    if (!s.binding.get ||
        (s.type != ValueType::Real && s.type != ValueType::Int && s.type != ValueType::Bool))
      continue;
    ParameterSet p;
    const Entry before = p.get(s.identifier);
    std::string text;
    if (s.type == ValueType::Bool)
      text = std::get<bool>(before.value) ? ".false." : ".true.";
    else if (s.type == ValueType::Int)
      text = std::to_string(std::get<int>(before.value) + 1);
    else
      text = fmt_double(std::get<double>(before.value) * 1.25 + 0.5);
    p.apply_override(s.identifier + " = " + text);
    Case other;
    try {
      other = build_case(p);
    } catch (const taifun::Error&) {
      continue;  // the changed value breaks a cross-field rule: nothing to compare
    }
    const Value want = p.get(s.identifier).value;
    // Values that a step derives from (the dimensioned ones are used only when dimensioned).
    EXPECT_EQ(s.binding.get(other), want) << s.identifier << " = " << text;
    ++changed;
  }
  EXPECT_GT(changed, 60);
}

TEST(InputRegistry, DefaultsAreValidValues) {
  for (const auto& s : registry()) {
    Value v;
    std::string error;
    EXPECT_TRUE(parse_value(s, s.default_value, v, error)) << s.identifier << ": " << error;
  }
}

TEST(InputRegistry, SelectedEntries) {
  const auto& spanwise = spec("Spanwise modes");
  EXPECT_EQ(spanwise.type, ValueType::Int);
  EXPECT_EQ(spanwise.default_value, "1");
  const auto& order = spec("Integration order");
  EXPECT_EQ(order.type, ValueType::Int);
  EXPECT_EQ(order.default_value, "4");
  const auto& bc = spec("Boundary constraints");
  EXPECT_EQ(bc.type, ValueType::Choice);
  EXPECT_EQ(bc.choices, (std::vector<std::string>{"clamped", "elastic", "pinned"}));
  const auto& aero = spec("Aerodynamic model");
  EXPECT_EQ(aero.choices, (std::vector<std::string>{"potential", "piston", "none"}));
  EXPECT_EQ(spec("Interpolation type").choices, (std::vector<std::string>{"linear", "polynomic"}));
  EXPECT_EQ(spec("Youngs modulus").unit, "Pa");
  EXPECT_EQ(spec("Edge a").unit, "m");
  EXPECT_EQ(spec("Fluid temperature").unit, "K");
  EXPECT_EQ(spec("Iteration parameter").type, ValueType::Identifier);
  const auto& displ = spec("Initial displ. (k)");
  EXPECT_TRUE(displ.indexed);
  EXPECT_EQ(displ.key, "initial displ.");
  EXPECT_EQ(indexed_identifier(displ, 7), "Initial displ. (7)");
  EXPECT_EQ(indexed_identifier(spec("End surface plot(k)"), 2), "End surface plot(2)");
}

TEST(InputRegistry, Normalisation) {
  EXPECT_EQ(normalize_identifier("  Mach \t  NUMBER  "), "mach number");
  EXPECT_EQ(normalize_identifier("Initial displ.  (3)"), "initial displ. (3)");
}

TEST(InputRegistry, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("mach nummber", "mach number"), 1u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  // Banded: exact up to the limit, limit + 1 beyond, on random-ish pairs as on named ones.
  const char* words[] = {"",         "a",           "mach number", "mach nummber",
                         "kitten",   "sitting",     "lambda",      "density ratio",
                         "dens rat", "pre-stress rx", "max tau",   "delta tau"};
  for (const char* x : words)
    for (const char* y : words)
      for (std::size_t limit : {0u, 1u, 2u, 3u, 5u, 8u}) {
        const std::size_t full = edit_distance(x, y);
        EXPECT_EQ(edit_distance_within(x, y, limit), std::min(full, limit + 1))
            << "'" << x << "' / '" << y << "' limit " << limit;
      }
  // Longer than the stack rows (128): the heap path.
  std::string long_a(300, 'a'), long_b = long_a;
  long_b[10] = 'b';
  long_b[150] = 'c';
  long_b.insert(200, "x");
  EXPECT_EQ(edit_distance(long_a, long_b), 3u);
  EXPECT_EQ(edit_distance_within(long_a, long_b, 5), 3u);
  EXPECT_EQ(edit_distance_within(long_a, long_b, 2), 3u) << "limit + 1";
}

// The typo search looks only at the identifiers of a compatible length (|typed - key| within
// the key's limit max(2, 25 % of its length)) and bounds the distances it cannot suggest; its
// answer must be that of the full edit-distance table over the same identifiers: the first of
// the registry at the least distance, when within its limit. Checked on every identifier
// mutated (a character dropped, doubled, changed; an index typed; halves and extensions) and
// on words of every length up to 60.
TEST(InputRegistry, TheTypoSearchAnswersAsTheFullTable) {
  auto reference = [](const std::string& text) -> const ParameterSpec* {
    const std::string norm = normalize_identifier(text);
    std::string base = norm;
    bool has_index = false;
    if (!norm.empty() && norm.back() == ')') {
      if (const auto open = norm.rfind('('); open != std::string::npos) {
        base = norm.substr(0, open);
        while (!base.empty() && base.back() == ' ') base.pop_back();
        has_index = true;
      }
    }
    const ParameterSpec* best = nullptr;
    std::size_t best_d = static_cast<std::size_t>(-1);
    for (const auto& s : registry()) {
      const std::string& typed = s.indexed && has_index ? base : norm;
      const std::size_t limit = std::max<std::size_t>(2, s.key.size() / 4);
      if (typed.size() + limit < s.key.size() || s.key.size() + limit < typed.size()) continue;
      const std::size_t d = edit_distance(typed, s.key);
      if (d < best_d) {
        best_d = d;
        best = &s;
      }
    }
    return best && best_d <= std::max<std::size_t>(2, best->key.size() / 4) ? best : nullptr;
  };
  std::vector<std::string> texts;
  for (const auto& s : registry()) {
    const std::string& k = s.key;
    for (std::size_t i = 0; i < k.size(); i += 3) {
      texts.push_back(k.substr(0, i) + k.substr(i + 1));           // dropped
      texts.push_back(k.substr(0, i) + k[i] + k.substr(i));        // doubled
      texts.push_back(k.substr(0, i) + 'q' + k.substr(i + 1));     // changed
    }
    texts.push_back(k + " (3)");
    texts.push_back(k.substr(0, k.size() / 2));
    texts.push_back(k + "xyz");
    texts.push_back(k + k);
  }
  for (std::size_t n = 0; n <= 60; ++n) texts.push_back(std::string(n, 'e'));
  for (const std::string& t : texts) {
    const Suggestion got = nearest_identifier(t);
    EXPECT_EQ(got.spec, reference(t)) << "'" << t << "': " << (got.spec ? got.spec->key : "none");
  }
  EXPECT_GT(texts.size(), 1000u);
}

TEST(InputRegistry, FindIdentifier) {
  auto l = find_identifier("mach   number");
  ASSERT_NE(l.spec, nullptr);
  EXPECT_EQ(l.spec->identifier, "Mach number");
  l = find_identifier("Start surface plot (12)");
  ASSERT_NE(l.spec, nullptr);
  EXPECT_EQ(l.spec->identifier, "Start surface plot(k)");
  EXPECT_EQ(l.index, 12);
  l = find_identifier("Initial velocity (-1)");
  EXPECT_TRUE(l.bad_index);
  EXPECT_EQ(find_identifier("Mach").spec, nullptr);
  EXPECT_EQ(find_identifier("Plot surface").spec, nullptr);  // no prefix matching
}

TEST(InputRegistry, StudyParameters) {
  EXPECT_TRUE(is_study_parameter(spec("Lambda")));
  EXPECT_TRUE(is_study_parameter(spec("Edge b")));
  EXPECT_TRUE(is_study_parameter(spec("Number of modes")));
  EXPECT_FALSE(is_study_parameter(spec("Nonlinear")));
  EXPECT_FALSE(is_study_parameter(spec("Plot points")));
  EXPECT_FALSE(is_study_parameter(spec("Initial displ. (k)")));
}

// Every "Identifier = value" line of the appendix-D example names a registry entry, and every
// registry entry except the extensions appears in the example.
TEST(InputRegistry, MatchesAppendixD) {
  const std::string path = std::string(TAIFUN_SOURCE_DIR) + "/examples/appendix-d.inp";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  std::ifstream in(path);
  const std::regex assignment(R"(^\s*([A-Za-z0-9][^=:]*?)\s*[=:]\s*\S)");
  std::set<const ParameterSpec*> seen;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, assignment)) continue;
    const Lookup l = find_identifier(m[1].str());
    if (l.spec == nullptr) continue;  // free text such as "Defines ... Attention: ..."
    seen.insert(l.spec);
    ++n;
  }
  EXPECT_EQ(n, 118);  // 86 scalars + 24 initial conditions + 8 surface windows
  for (const auto& s : registry()) {
    const bool extension = s.description.find("TAIFUN extension") != std::string::npos;
    EXPECT_EQ(seen.count(&s) == 1, !extension) << s.identifier;
  }
}

}  // namespace

namespace {

// Every default is stated once: the values the input takes from their components (the
// analysis options, the Poisson ratio, the interpolation degree) arrive there unchanged from
// an input file that gives none of them, so the registry cannot state another.
TEST(InputRegistry, DefaultsOfTheComponentsAreTheInputs) {
  const taifun::input::Configuration c = taifun::input::configure(ParameterSet());
  const taifun::analysis::Options a;
  const taifun::analysis::Options& got = c.analysis.options;
  EXPECT_EQ(got.compare_slopes, a.compare_slopes);
  EXPECT_EQ(got.n_slopes, a.n_slopes);
  EXPECT_EQ(got.min_stable_amplitudes, a.min_stable_amplitudes);
  EXPECT_EQ(got.max_allowed_deviation, a.max_allowed_deviation);
  EXPECT_EQ(got.max_amp_fluctuation, a.max_amp_fluctuation);
  EXPECT_EQ(got.start_analyse_at_tau, a.start_analyse_at_tau);
  EXPECT_EQ(got.skip_until_tau, a.skip_until_tau);
  EXPECT_EQ(got.n_skipped_amplitudes, a.n_skipped_amplitudes);
  EXPECT_EQ(got.start_attempt1, a.start_attempt1);
  EXPECT_EQ(got.start_attempt2, a.start_attempt2);
  EXPECT_EQ(got.start_attempt3, a.start_attempt3);
  EXPECT_EQ(got.stop_analysis_at, a.stop_analysis_at);
  EXPECT_EQ(c.plate.poisson, taifun::structure::PlateSpec().poisson);
  EXPECT_EQ(c.plate.poisson, 0.33) << "thesis appendix D";
  EXPECT_EQ(c.aero.potential.interpolation_nodes,
            taifun::aero::PotentialFlowOptions().interpolation_nodes);
}

}  // namespace
