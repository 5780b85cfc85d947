// Grammar of the legacy input file (thesis section 4.3): tests of ParameterSet.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "input/parameters.hpp"

namespace {

using taifun::Error;
using taifun::ErrorKind;
using taifun::input::Diagnostic;
using taifun::input::Level;
using taifun::input::ParameterSet;
using taifun::input::Source;

std::string example_path() { return std::string(TAIFUN_SOURCE_DIR) + "/examples/appendix-d.inp"; }

// The message of the Error thrown by f, or "" when nothing is thrown.
template <class F>
std::string error_of(F f, ErrorKind expected = ErrorKind::Input) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(expected)) << e.what();
    return e.what();
  }
  return "";
}

TEST(InputParser, EqualsAndColonAtLineStart) {
  const auto p = ParameterSet::parse("Mach number = 1.8\n   Lambda:300\n", "case.inp");
  EXPECT_DOUBLE_EQ(p.real("Mach number"), 1.8);
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 300.0);
  EXPECT_EQ(p.get("Lambda").line, 2);
  EXPECT_EQ(p.get("Lambda").file, "case.inp");
  EXPECT_EQ(p.get("Lambda").source, Source::File);
  EXPECT_EQ(p.get("Lambda").raw, "300");
  EXPECT_TRUE(p.diagnostics().empty());
}

TEST(InputParser, IdentifierNotAtLineStartIsFreeText) {
  const auto p = ParameterSet::parse("The Lambda = 300 is not an assignment\n", "c.inp");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 250.0);  // default
  EXPECT_EQ(p.get("Lambda").source, Source::Default);
}

TEST(InputParser, IterationParameterValueDoesNotSetLambda) {
  const auto p = ParameterSet::parse(
      "Lambda = 320\nIteration parameter          = Lambda\n"
      "Adjustment parameter = lambda\n",
      "c.inp");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 320.0);
  EXPECT_EQ(p.get("Lambda").line, 1);
  EXPECT_EQ(p.text("Iteration parameter"), "Lambda");
  EXPECT_EQ(p.text("Adjustment parameter"), "Lambda");  // stored canonically
  EXPECT_TRUE(p.diagnostics().empty());
}

TEST(InputParser, CaseInsensitiveAndBlankRuns) {
  const auto p = ParameterSet::parse("  MACH    number\t= 2.5\nnumber  OF modes = 7\n", "c.inp");
  EXPECT_DOUBLE_EQ(p.real("Mach number"), 2.5);
  EXPECT_EQ(p.integer("Number of modes"), 7);
  EXPECT_TRUE(p.diagnostics().empty());
}

TEST(InputParser, LastValidOccurrenceWins) {
  const auto p = ParameterSet::parse("Lambda = 100\nLambda = 200\nLambda = 300\n", "c.inp");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 300.0);
  EXPECT_EQ(p.get("Lambda").line, 3);
}

TEST(InputParser, WrongTypeIsReportedAndIgnored) {
  const std::string text =
      "Number of modes = 8\n"
      "Number of modes = twelve\n"
      "Lambda = lots\n";
  const auto p = ParameterSet::parse(text, "case.inp");
  EXPECT_EQ(p.integer("Number of modes"), 8);  // the earlier valid value stays
  EXPECT_EQ(p.get("Number of modes").line, 1);
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 250.0);  // the default stays
  ASSERT_EQ(p.diagnostics().size(), 2u);
  const Diagnostic& d = p.diagnostics()[0];
  EXPECT_EQ(d.level, Level::Error);
  EXPECT_EQ(d.file, "case.inp");
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.identifier, "Number of modes");
  EXPECT_EQ(d.message, "not an integer (got 'twelve')");
  EXPECT_EQ(d.to_string(), "case.inp:2: Number of modes: not an integer (got 'twelve')");
  EXPECT_EQ(p.diagnostics()[1].to_string(), "case.inp:3: Lambda: not a real number (got 'lots')");
  EXPECT_TRUE(p.has_errors());
}

TEST(InputParser, InvalidLaterOccurrenceKeepsEarlierValue) {
  const auto p = ParameterSet::parse("Nonlinear = .false.\nNonlinear = maybe\n", "c.inp");
  EXPECT_FALSE(p.flag("Nonlinear"));
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].line, 2);
  EXPECT_EQ(p.diagnostics()[0].message,
            "not a boolean (.true./.false., true/false, T/F) (got 'maybe')");
}

TEST(InputParser, MissingIdentifierTakesDefault) {
  const auto p = ParameterSet::parse("", "c.inp");
  const auto e = p.get("Integration order");
  EXPECT_EQ(std::get<int>(e.value), 4);
  EXPECT_EQ(e.source, Source::Default);
  EXPECT_EQ(to_string(e.source), "default");
  EXPECT_EQ(e.line, 0);
  EXPECT_EQ(p.integer("Spanwise modes"), 1);
  EXPECT_EQ(p.text("Boundary constraints"), "clamped");
}

TEST(InputParser, Booleans) {
  const char* truthy[] = {".true.", ".TRUE.", "true", "True", "T", "t"};
  for (const char* v : truthy) {
    const auto p = ParameterSet::parse(std::string("Nonlinear = .false.\nNonlinear = ") + v, "c");
    EXPECT_TRUE(p.flag("Nonlinear")) << v;
    // Only the note that line 2 repeats line 1 (duplicates are noted).
    ASSERT_EQ(p.diagnostics().size(), 1u) << v;
    EXPECT_EQ(p.diagnostics()[0].kind, taifun::input::Kind::Duplicate) << v;
  }
  const char* falsy[] = {".false.", ".False.", "false", "FALSE", "F", "f"};
  for (const char* v : falsy) {
    const auto p = ParameterSet::parse(std::string("Nonlinear = ") + v, "c");
    EXPECT_FALSE(p.flag("Nonlinear")) << v;
    EXPECT_TRUE(p.diagnostics().empty()) << v;
  }
  const auto bad = ParameterSet::parse("Nonlinear = yes", "c");
  EXPECT_TRUE(bad.flag("Nonlinear"));  // default
  EXPECT_EQ(bad.diagnostics().size(), 1u);
}

TEST(InputParser, RealsAcceptFortranExponents) {
  const auto p = ParameterSet::parse(
      "Delta tau = 1.0d-3\nMax tau = 2D1\nLambda = +1.5E2\nThickness = .5e-3\nEdge a = 2.\n",
      "c.inp");
  EXPECT_DOUBLE_EQ(p.real("Delta tau"), 1.0e-3);
  EXPECT_DOUBLE_EQ(p.real("Max tau"), 20.0);
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 150.0);
  EXPECT_DOUBLE_EQ(p.real("Thickness"), 0.5e-3);
  EXPECT_DOUBLE_EQ(p.real("Edge a"), 2.0);
  EXPECT_TRUE(p.diagnostics().empty());
  const auto bad = ParameterSet::parse("Lambda = 1.0d\nMach number = inf\nEdge b = 3 m\n", "c");
  ASSERT_EQ(bad.diagnostics().size(), 3u);
  EXPECT_EQ(bad.diagnostics()[0].message, "not a real number (got '1.0d')");
  EXPECT_EQ(bad.diagnostics()[1].message, "not a real number (got 'inf')");
  EXPECT_EQ(bad.diagnostics()[2].message, "not a real number (got '3 m')");
}

TEST(InputParser, Integers) {
  const auto p = ParameterSet::parse("Number of modes = +6\nPlot points = 4.0\n", "c.inp");
  EXPECT_EQ(p.integer("Number of modes"), 6);
  EXPECT_EQ(p.integer("Plot points"), 3);
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].to_string(), "c.inp:2: Plot points: not an integer (got '4.0')");
}

TEST(InputParser, StringsQuotedOrBare) {
  auto p = ParameterSet::parse("Output folder = 'run 1'\n", "c");
  EXPECT_EQ(p.text("Output folder"), "run 1");
  p = ParameterSet::parse("Output folder = \"run:2\"\n", "c");
  EXPECT_EQ(p.text("Output folder"), "run:2");
  p = ParameterSet::parse("Output folder =    bare name   \n", "c");
  EXPECT_EQ(p.text("Output folder"), "bare name");
  p = ParameterSet::parse("Output folder = 'open\n", "c");
  EXPECT_EQ(p.text("Output folder"), "output");
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].message, "unterminated quote (got ''open')");
}

TEST(InputParser, ChoicesAreCanonical) {
  auto p = ParameterSet::parse(
      "Boundary constraints = 'PINNED'\nAerodynamic model = Piston\n"
      "Interpolation type = \"Linear\"\n",
      "c");
  EXPECT_EQ(p.text("Boundary constraints"), "pinned");
  EXPECT_EQ(p.text("Aerodynamic model"), "piston");
  EXPECT_EQ(p.text("Interpolation type"), "linear");
  EXPECT_EQ(p.get("Boundary constraints").raw, "'PINNED'");
  EXPECT_EQ(p.get("Boundary constraints").value_text(), "'pinned'");
  p = ParameterSet::parse("Boundary constraints = 'free'\n", "c.inp");
  EXPECT_EQ(p.text("Boundary constraints"), "clamped");
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].to_string(),
            "c.inp:1: Boundary constraints: not one of 'clamped', 'elastic', 'pinned' (got 'free')");
}

TEST(InputParser, StudyParameterMustNameNumericIdentifier) {
  auto p = ParameterSet::parse("Iteration parameter = mach   NUMBER\n", "c");
  EXPECT_EQ(p.text("Iteration parameter"), "Mach number");
  p = ParameterSet::parse("Iteration parameter = Nonlinear\nAdjustment parameter = Foo\n", "c");
  EXPECT_EQ(p.text("Iteration parameter"), "Lambda");
  ASSERT_EQ(p.diagnostics().size(), 2u);
  EXPECT_EQ(p.diagnostics()[0].message,
            "not a numeric identifier of the parameter definitions (got 'Nonlinear')");
}

TEST(InputParser, IndexedIdentifiers) {
  const auto p = ParameterSet::parse(
      "Initial displ. (1) = 0.5\nInitial displ.(3) = -1\ninitial velocity ( 2 ) = 0.01\n"
      "Start surface plot (2) = 10\nEnd surface plot(2) = 10.5\n",
      "c.inp");
  EXPECT_TRUE(p.diagnostics().empty());
  EXPECT_DOUBLE_EQ(p.real("Initial displ. (1)"), 0.5);
  EXPECT_DOUBLE_EQ(p.real("Initial displ. (3)"), -1.0);
  EXPECT_DOUBLE_EQ(p.real("Initial displ. (2)"), 0.0);  // unset: default
  EXPECT_DOUBLE_EQ(p.real("Initial velocity (2)"), 0.01);
  EXPECT_DOUBLE_EQ(p.real("Start surface plot(2)"), 10.0);
  EXPECT_DOUBLE_EQ(p.real("End surface plot (2)"), 10.5);
  const auto displ = p.indexed("Initial displ. (k)");
  ASSERT_EQ(displ.size(), 2u);
  EXPECT_EQ(displ[0]->index, 1);
  EXPECT_EQ(displ[1]->index, 3);
  EXPECT_EQ(displ[1]->identifier, "Initial displ. (3)");
  EXPECT_EQ(displ[1]->line, 2);
  EXPECT_EQ(p.find("Initial displ. (2)"), nullptr);
  const auto bad = ParameterSet::parse("Initial displ. (0) = 1\nInitial displ. (x) = 1\n", "c");
  ASSERT_EQ(bad.diagnostics().size(), 2u);
  EXPECT_EQ(bad.diagnostics()[0].to_string(),
            "c:1: Initial displ. (0): the index of 'Initial displ. (k)' must be an integer >= 1");
}

TEST(InputParser, UnknownIdentifierNearKnownOneWarns) {
  const auto p = ParameterSet::parse("Mach nummber = 2\n", "case.inp");
  EXPECT_DOUBLE_EQ(p.real("Mach number"), 1.35);
  ASSERT_EQ(p.diagnostics().size(), 1u);
  const Diagnostic& d = p.diagnostics()[0];
  EXPECT_EQ(d.level, Level::Warning);
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.identifier, "Mach nummber");
  EXPECT_EQ(d.to_string(),
            "case.inp:1: warning: Mach nummber: unknown identifier, did you mean 'Mach number'?");
  EXPECT_FALSE(p.has_errors());
}

TEST(InputParser, UnknownIndexedIdentifierSuggestsTheIndexedOne) {
  const auto p = ParameterSet::parse("Intial displ (4) = 1\n", "c");
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].message, "unknown identifier, did you mean 'Initial displ. (k)'?");
}

TEST(InputParser, FreeTextProducesNoDiagnostics) {
  const std::string text =
      "Defines the Mach number. Attention: Values smaller than 1\n"
      "Note: this is a comment\n"
      "-----\n"
      "=====\n"
      "Selects if the panel is clamped or pinned on the edges.\n"
      "Possible choices: see above\n"
      "Example:\n"
      "Ratio = 3\n";  // short but too far from any identifier
  const auto p = ParameterSet::parse(text, "c.inp");
  for (const auto& d : p.diagnostics()) ADD_FAILURE() << d.to_string();
}

TEST(InputParser, DistanceThreshold) {
  // "Edge c" is 1 away from "Edge a": warned. "Lambada" is 1 away from "Lambda".
  auto p = ParameterSet::parse("Edge c = 1\nLambada = 3\n", "c");
  ASSERT_EQ(p.diagnostics().size(), 2u);
  EXPECT_EQ(p.diagnostics()[0].message, "unknown identifier, did you mean 'Edge a'?");
  EXPECT_EQ(p.diagnostics()[1].message, "unknown identifier, did you mean 'Lambda'?");
  // 3 edits from the 6-letter "Lambda" exceeds max(2, 6/4): no warning.
  p = ParameterSet::parse("Lxmbxdx = 3\n", "c");
  EXPECT_TRUE(p.diagnostics().empty());
  // 5 edits from the 22-letter "Zero edge displacement" is allowed (25% = 5).
  p = ParameterSet::parse("Zero edge dispacment XY = .true.\n", "c");
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].message,
            "unknown identifier, did you mean 'Zero edge displacement'?");
}

TEST(InputParser, CrlfAndMissingFinalNewline) {
  const auto p = ParameterSet::parse("Lambda = 12\r\nMach number = 3", "c");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 12.0);
  EXPECT_DOUBLE_EQ(p.real("Mach number"), 3.0);
  EXPECT_EQ(p.get("Mach number").line, 2);
  EXPECT_TRUE(p.diagnostics().empty());
}

TEST(InputParser, OverrideUsesSameGrammar) {
  auto p = ParameterSet::parse("Lambda = 250\n", "c.inp");
  p.apply_override("  lambda : 300");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 300.0);
  EXPECT_EQ(p.get("Lambda").source, Source::Override);
  EXPECT_EQ(to_string(p.get("Lambda").source), "--set");
  EXPECT_EQ(p.get("Lambda").raw, "300");
  p.apply_override("Initial velocity (1) = 0.01");
  EXPECT_DOUBLE_EQ(p.real("Initial velocity (1)"), 0.01);
}

TEST(InputParser, OverrideErrorsAreHard) {
  ParameterSet p;
  EXPECT_EQ(error_of([&] { p.apply_override("Lambda = abc"); }),
            "--set: Lambda: not a real number (got 'abc')");
  EXPECT_EQ(error_of([&] { p.apply_override("Mach nummber = 2"); }),
            "--set: Mach nummber: unknown identifier, did you mean 'Mach number'?");
  EXPECT_EQ(error_of([&] { p.apply_override("Frobnicate = 2"); }),
            "--set: Frobnicate: unknown identifier");
  EXPECT_EQ(error_of([&] { p.apply_override("Lambda 300"); }),
            "--set: 'Lambda 300' is not of the form 'Identifier = value'");
  EXPECT_EQ(error_of([&] { p.apply_override("Lambda ="); }), "--set: Lambda: missing value");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 250.0);
  EXPECT_TRUE(p.diagnostics().empty());
}

TEST(InputParser, SetNumberForStudies) {
  ParameterSet p;
  p.set_number("lambda", 512.5);
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 512.5);
  EXPECT_EQ(p.get("Lambda").source, Source::Study);
  EXPECT_EQ(p.get("Lambda").raw, "512.5");
  p.set_number("Number of modes", 10);
  EXPECT_EQ(p.integer("Number of modes"), 10);
  p.set_number("Initial velocity (3)", 0.1);
  EXPECT_DOUBLE_EQ(p.real("Initial velocity (3)"), 0.1);
  EXPECT_EQ(error_of([&] { p.set_number("Lambdaa", 1); }), "Lambdaa: unknown identifier");
  EXPECT_EQ(error_of([&] { p.set_number("Nonlinear", 1); }),
            "Nonlinear: is not numeric (type bool)");
  EXPECT_EQ(error_of([&] { p.set_number("Number of modes", 10.5); }),
            "Number of modes: 10.5 is not an integer");
  EXPECT_EQ(p.integer("Number of modes"), 10);
}

TEST(InputParser, EntriesAndReport) {
  const auto p = ParameterSet::parse(
      "Lambda = 300\nNumber of modes = twelve\nMach nummber = 2\nInitial displ. (2) = 0.1\n",
      "case.inp");
  const auto all = p.entries();
  // Every non-indexed identifier plus the one indexed entry that was set.
  std::size_t scalars = 0;
  for (const auto& s : taifun::input::registry()) scalars += s.indexed ? 0 : 1;
  EXPECT_EQ(all.size(), scalars + 1);
  EXPECT_EQ(all.front()->identifier, "Output folder");
  const std::string r = p.report();
  EXPECT_NE(r.find("Input parameters from case.inp"), std::string::npos) << r;
  EXPECT_NE(r.find("found in the input file (2):"), std::string::npos) << r;
  EXPECT_NE(r.find("= 300  (line 1)"), std::string::npos) << r;
  EXPECT_NE(r.find("Initial displ. (2)"), std::string::npos) << r;
  EXPECT_NE(r.find("not given, default used (" + std::to_string(scalars - 1) + "):"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("rejected (1):\n    case.inp:2: Number of modes: not an integer (got 'twelve'); "
                   "using 12 (default)"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("warnings (1):\n    case.inp:3: warning: Mach nummber"), std::string::npos) << r;
}

TEST(InputParser, MissingFileIsAnIoError) {
  EXPECT_EQ(error_of([] { ParameterSet::parse_file("/nonexistent/x.inp"); }, ErrorKind::Io),
            "/nonexistent/x.inp: cannot open the input file (No such file or directory)");
}

TEST(InputParser, AppendixDExampleParsesCleanly) {
  const std::string path = example_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  const auto p = ParameterSet::parse_file(path);
  for (const auto& d : p.diagnostics()) ADD_FAILURE() << d.to_string();
  EXPECT_EQ(p.text("Output folder"), "mode-1_cl");
  EXPECT_DOUBLE_EQ(p.real("Mach number"), 1.35);
  EXPECT_EQ(p.get("Mach number").line, 37);
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 250.0);
  EXPECT_EQ(p.integer("Number of modes"), 12);
  EXPECT_DOUBLE_EQ(p.real("Thickness"), 1.0e-3);
  EXPECT_DOUBLE_EQ(p.real("Fluid temperature"), 233.75714885495);
  EXPECT_EQ(p.integer("1st line of data"), 6);
  EXPECT_EQ(p.text("Trajectory file"), "tconst_ab1.traj");
  EXPECT_EQ(p.text("Aerodynamic model"), "potential");
  EXPECT_TRUE(p.flag("Automatic adjustment"));
  EXPECT_DOUBLE_EQ(p.real("End surface plot(4)"), 50.1);
  EXPECT_EQ(p.indexed("Initial velocity (k)").size(), 12u);
  // Every registry identifier except the TAIFUN extensions is in the example file.
  for (const auto* e : p.entries()) {
    if (e->spec->description.find("TAIFUN extension") != std::string::npos) {
      EXPECT_EQ(e->source, Source::Default);
    } else {
      EXPECT_EQ(e->source, Source::File) << e->identifier;
    }
  }
}

}  // namespace

namespace {

TEST(InputParser, ReportListsOverridesAndStudies) {
  auto p = ParameterSet::parse("Lambda = 250\n", "c.inp");
  p.apply_override("Mach number = 2");
  p.set_number("Lambda", 260);
  const std::string r = p.report();
  EXPECT_NE(r.find("set on the command line (--set) (1):\n    Mach number"), std::string::npos)
      << r;
  EXPECT_NE(r.find("set by the parameter study (1):\n    Lambda"), std::string::npos) << r;
  EXPECT_NE(r.find("found in the input file (0):"), std::string::npos) << r;
  EXPECT_EQ(to_string(p.get("Lambda").source), "study");
}

TEST(InputParser, DiagnosticToStringWithoutLocation) {
  const Diagnostic d{Level::Warning, "", 0, "Pressure", "check value differs"};
  EXPECT_EQ(d.to_string(), "warning: Pressure: check value differs");
  const Diagnostic e{Level::Error, "x.inp", 0, "", "something"};
  EXPECT_EQ(e.to_string(), "x.inp: something");
}

}  // namespace
