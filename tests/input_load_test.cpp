// input::load_case, the one path every tool loads a case by: the diagnostics policy
// (rejected values are errors, --lenient, --strict), files that are not input files, echo caps,
// resource estimates before any work; and the trajectory column rule.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <string>

#include "core/detail/cli_error.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "input/load_case.hpp"
#include "input/resources.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

namespace {

using taifun::Error;
using taifun::ErrorKind;
using taifun::Log;
using namespace taifun::input;

std::string example(const std::string& name) {
  return std::string(TAIFUN_SOURCE_DIR) + "/examples/" + name;
}

struct Outcome {
  std::string error;  // what() of the Error thrown, "" when loaded
  ErrorKind kind = ErrorKind::Internal;
  std::string err;  // everything written to stderr (load_case and report_input)
  Configuration c;
};

Outcome load_text(const std::string& text, LoadOptions o = {}, bool quiet = true) {
  Outcome out;
  Log log("taifun-test", !quiet);
  testing::internal::CaptureStderr();
  try {
    const LoadedCase l = load_case_text(text, "case.inp", o, log);
    report_input(l, o, log, false);
    out.c = l.config;
  } catch (const Error& e) {
    out.error = e.what();
    out.kind = e.kind();
  }
  out.err = testing::internal::GetCapturedStderr();
  return out;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::string kPiston = "Aerodynamic model = 'piston'\n";

TEST(InputLoad, RejectedValueIsAnErrorListingEveryLine) {
  const Outcome r = load_text(kPiston + "Mach number = 1,5\nLambda = lots\nNumber of modes = 8\n");
  EXPECT_EQ(static_cast<int>(r.kind), static_cast<int>(ErrorKind::Input));
  // The last rejected line is the error thrown, the others are on stderr first.
  EXPECT_EQ(r.error, "case.inp:3: Lambda: not a real number (got 'lots')");
  EXPECT_TRUE(
      contains(r.err, "taifun-test: case.inp:2: Mach number: not a real number (got '1,5')"))
      << r.err;
}

TEST(InputLoad, LenientIgnoresRejectedValuesWithAWarningEvenWhenQuiet) {
  LoadOptions o;
  o.lenient = true;
  const Outcome r = load_text(kPiston + "Mach number = 1,5\n", o, /*quiet=*/true);
  EXPECT_EQ(r.error, "");
  EXPECT_DOUBLE_EQ(r.c.aero.flow.mach, 1.35);
  EXPECT_TRUE(contains(r.err,
                       "taifun-test: warning: case.inp:2: Mach number: not a real number (got "
                       "'1,5'); ignored (--lenient), using 1.35 (default)"))
      << r.err;
}

TEST(InputLoad, TypoWarnsEvenWhenQuietAndIsAnErrorWhenStrict) {
  const std::string text = kPiston + "Mach nummber = 2\n";
  const Outcome r = load_text(text);
  EXPECT_EQ(r.error, "");
  EXPECT_TRUE(contains(r.err,
                       "warning: case.inp:2: Mach nummber: unknown identifier, did you "
                       "mean 'Mach number'?"))
      << r.err;
  LoadOptions strict;
  strict.strict = true;
  EXPECT_EQ(load_text(text, strict).error,
            "case.inp:2: Mach nummber: unknown identifier, did you mean 'Mach number'?");
}

TEST(InputLoad, KnownIdentifierWithoutSeparatorWarns) {
  const std::string text = kPiston + "Mach number 1.5\nLambda is the dynamic pressure\n";
  const Outcome r = load_text(text);
  EXPECT_EQ(r.error, "");
  EXPECT_DOUBLE_EQ(r.c.aero.flow.mach, 1.35);
  EXPECT_TRUE(
      contains(r.err, "warning: case.inp:2: Mach number: no '=' or ':' after the identifier"))
      << r.err;
  EXPECT_FALSE(contains(r.err, "case.inp:3")) << r.err;  // prose stays free text
  LoadOptions strict;
  strict.strict = true;
  EXPECT_TRUE(contains(load_text(text, strict).error, "case.inp:2: Mach number: no '='"));
}

TEST(InputLoad, ExamplesLoadStrictWithoutWarnings) {
  LoadOptions strict;
  strict.strict = true;
  strict.check_resources = true;
  for (const char* name : {"appendix-d.inp", "appendix-c-dip.inp"}) {
    Log log("taifun-test", false);
    testing::internal::CaptureStderr();
    EXPECT_NO_THROW(load_case(example(name), strict, log)) << name;
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << name;
  }
}

TEST(InputLoad, DuplicateIdentifierNotedWithBothLines) {
  const auto p = ParameterSet::parse("Lambda = 300\nMach number = 2\nLambda = 320\n", "case.inp");
  EXPECT_DOUBLE_EQ(p.real("Lambda"), 320.0);
  ASSERT_EQ(p.diagnostics().size(), 1u);
  EXPECT_EQ(p.diagnostics()[0].kind, Kind::Duplicate);
  EXPECT_EQ(p.diagnostics()[0].to_string(),
            "case.inp:3: note: Lambda: given again (first on line 1); the value of line 3 is used");
  const Outcome r = load_text(kPiston + "Lambda = 300\nLambda = 320\n", {}, /*quiet=*/false);
  EXPECT_TRUE(contains(r.err, "note: case.inp:3: Lambda: given again (first on line 2)")) << r.err;
}

TEST(InputLoad, FilesWithoutIdentifiersAreRefused) {
  const std::string no_ids = "no TAIFUN identifiers found";
  EXPECT_TRUE(contains(load_text("").error, no_ids));
  EXPECT_TRUE(contains(load_text("just some text\nwithout assignments\n").error, no_ids));
  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes.push_back(static_cast<char>((i * 7919 + 13) % 256));
  EXPECT_TRUE(contains(load_text(bytes).error, no_ids));
  std::string utf16 = "\xFF\xFE";
  for (char ch : std::string("Mach number = 1.5\nLambda = 300\n")) {
    utf16.push_back(ch);
    utf16.push_back('\0');
  }
  EXPECT_TRUE(contains(load_text(utf16).error, no_ids));
  const Outcome cr = load_text("Aerodynamic model = 'piston'\rMach number = 1.5\r");
  EXPECT_TRUE(contains(cr.error, "case.inp: the lines end in CR only")) << cr.error;
  EXPECT_EQ(static_cast<int>(cr.kind), static_cast<int>(ErrorKind::Input));
  // CRLF and a UTF-8 byte order mark keep working.
  const Outcome crlf = load_text(
      "\xEF\xBB\xBF"
      "Aerodynamic model = 'piston'\r\nMach number = 1.5\r\n");
  EXPECT_EQ(crlf.error, "");
  EXPECT_DOUBLE_EQ(crlf.c.aero.flow.mach, 1.5);
}

TEST(InputLoad, DirectoryAndMissingFilesAreIoErrors) {
  taifun::test::TempDir tmp;
  Log log("taifun-test", false);
  try {
    load_case(tmp.dir.string(), {}, log);
    ADD_FAILURE() << "a directory loaded";
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(ErrorKind::Io));
    EXPECT_TRUE(contains(e.what(), "is a directory")) << e.what();
  }
  try {
    load_case((tmp.dir / "missing.inp").string(), {}, log);
    ADD_FAILURE() << "a missing file loaded";
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(ErrorKind::Io));
  }
}

TEST(InputLoad, EchoedTextIsCapped) {
  // A 4 MB value of a known identifier: rejected, quoting at most kEchoLimit bytes.
  const std::string big(4 << 20, 'x');
  const Outcome r = load_text(kPiston + "Lambda = " + big + "\n");
  EXPECT_TRUE(contains(r.error, "case.inp:2: Lambda: not a real number (got 'xxxx")) << r.error;
  EXPECT_LT(r.error.size(), 120u);
  EXPECT_TRUE(contains(r.error, "...')"));
  // A 4 MB identifier-like line is free text: no diagnostic, no echo (and parsed in linear time).
  const Outcome k = load_text(kPiston + std::string(4 << 20, 'a') + " = 1\n");
  EXPECT_EQ(k.error, "");
  EXPECT_EQ(k.err, "");
  // Lines of a file that is not an input file are never echoed (/etc/shadow read as a case).
  const Outcome s = load_text("root:$6$secrethash$abc:19000:0:99999:7:::\ndaemon:*:19000:0::::\n");
  EXPECT_TRUE(contains(s.error, "no TAIFUN identifiers found"));
  EXPECT_FALSE(contains(s.error + s.err, "secret")) << s.error << s.err;
  EXPECT_FALSE(contains(s.error + s.err, "daemon")) << s.error << s.err;
  EXPECT_EQ(echo(std::string("a\x01") + std::string(50, 'b')),
            "'a?" + std::string(38, 'b') + "...'");
}

std::string resource_error(const std::string& text, ResourceLimits lim = {}) {
  LoadOptions o;
  o.check_resources = true;
  o.limits = lim;
  return load_text(text, o).error;
}

TEST(InputLoad, ResourcesAreCheckedBeforeAnyWork) {
  const std::string steps = resource_error(kPiston + "Max tau = 1e308\n");
  EXPECT_TRUE(contains(steps,
                       "case.inp:2: Max tau: 1e+308 / Delta tau 0.001 = more than 1e308 "
                       "time steps (limit 1e+09, --max-steps)"))
      << steps;
  const std::string points = resource_error(kPiston + "Plot points = 100000000\n");
  EXPECT_TRUE(contains(points, "case.inp:2: Plot points:")) << points;
  EXPECT_TRUE(contains(points, "--max-memory")) << points;
  ResourceLimits big_memory;
  big_memory.max_memory_bytes = 1e15;
  const std::string out = resource_error(kPiston + "Plot points = 100000000\n", big_memory);
  EXPECT_TRUE(contains(out, "Plot points:") && contains(out, "--max-output-bytes")) << out;
  EXPECT_TRUE(contains(resource_error(kPiston + "No. of plot periods = 2147483647\n"),
                       "case.inp:2: No. of plot periods: must be >= 0 and <= 10000"));
  const std::string table = resource_error("Mach number = 1.0001\nDelta tau = 1e-6\n");
  EXPECT_TRUE(contains(table, "case.inp:2: Delta tau: the admittance table needs")) << table;
  EXPECT_TRUE(contains(table, "limit 2e+07")) << table;
  const std::string memory = resource_error("Lambda = 1e-7\n");
  EXPECT_TRUE(contains(memory, "Delta tau:") && contains(memory, "memory states s_max/ds") &&
              contains(memory, "--max-memory"))
      << memory;
  // The exponential integrator's phi-functions: exp of a 6N x 6N matrix (24 x 8 modes: about
  // 106 MB; a linear run's peak resident memory is 130 MB), none with Adams-Bashforth.
  const std::string modes = "Aspect ratio = 1\nNumber of modes = 24\nSpanwise modes = 8\n";
  ResourceLimits hundred_mb;
  hundred_mb.max_memory_bytes = 1e8;
  const std::string phi = resource_error(kPiston + modes, hundred_mb);
  EXPECT_TRUE(contains(phi, "Number of modes: 192 modes: the exponential integrator's matrix "
                            "exponential (size 1152) needs 101 MiB") &&
              contains(phi, "--max-memory"))
      << phi;
  EXPECT_EQ(resource_error(kPiston + modes + "Integration method = 'adams-bashforth'\n", hundred_mb), "");
  const std::string runs =
      resource_error(kPiston + "Iteration status = .true.\nIteration increment = 1e-300\n");
  EXPECT_TRUE(contains(runs, "case.inp:3: Iteration increment:") && contains(runs, "--max-runs"))
      << runs;
  // The options raise the limits.
  ResourceLimits more;
  more.max_steps = 1e12;
  EXPECT_EQ(resource_error(kPiston + "Max tau = 2000\nPlot solution = .false.\n"
                                     "Plot surface solution = .false.\nDelta tau = 1e-6\n",
                           more),
            "");
}

TEST(InputLoad, ThesisSizedCasesPassTheResourceCheck) {
  // 12 modes, Delta tau = 2e-5, Max tau = 10 (the thesis's largest runs), potential flow near
  // the transonic dip, with a surface.
  EXPECT_EQ(resource_error("Mach number = 1.1\nLambda = 20\nDensity ratio = 0.1\n"
                           "Delta tau = 2e-5\nMax tau = 10\nPlot surface solution = .true.\n"),
            "");
  EXPECT_EQ(resource_error(kPiston + "Delta tau = 2e-5\nMax tau = 100\nPlot points = 21\n"), "");
}

TEST(InputLoad, StoredCaseErrorsAreLocated) {
  ParameterSet p;
  p.apply_override("Number of modes = 0");
  try {
    configure_stored(p, "h.h5:/input");
    ADD_FAILURE() << "built";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--set: Number of modes: must be >= 1 and <= 64 (got 0)");
  }
}

TEST(TrajectoryFile, ExtraColumnsAreAnError) {
  const std::string head = "h\n";
  try {
    taifun::trajectory::parse(head + "0 1.1 10\n1 1.2 11 5\n", "t.traj", 2);
    ADD_FAILURE() << "4 columns accepted as tau, M, lambda";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "t.traj:3: 4 columns; a trajectory row has 3")) << e.what();
  }
  EXPECT_NO_THROW(taifun::trajectory::parse(head + "0 1.1 1 10\n1 1.2 1 11\n", "a.traj", 2, 4));
  try {
    taifun::trajectory::parse(head + "0 1.1 1 10 7\n1 1.2 1 11\n", "a.traj", 2, 4);
    ADD_FAILURE() << "5 columns accepted as t, M, rho, p";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "a.traj:2: 5 columns;")) << e.what();
  }
  // A malformed row quotes at most kEchoLimit characters of it.
  try {
    taifun::trajectory::parse(head + "0 1.1 " + std::string(500, 'z') + "\n", "t.traj", 2);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_LT(std::string(e.what()).size(), 160u) << e.what();
  }
}

TEST(CliError, ParseErrorsAreOneLineNamingTheOption) {
  CLI::App app{"t"};
  double bound = 1;
  std::string input;
  app.add_option("--divergence-bound", bound, "b")->check(CLI::PositiveNumber);
  app.add_option("case", input, "c")->required();
  auto message = [&](std::vector<std::string> args) {
    std::vector<const char*> argv{"t"};
    for (const auto& a : args) argv.push_back(a.c_str());
    try {
      app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    } catch (const CLI::ParseError& e) {
      return taifun::cli_message(e);
    }
    return std::string();
  };
  const std::string huge = message({"x.inp", "--divergence-bound", "-1"});
  EXPECT_EQ(huge.rfind("--divergence-bound: ", 0), 0u) << huge;
  EXPECT_EQ(huge, "--divergence-bound: not a number from 0 to 1.79769e+308 (got '-1')");
  const std::string conv = message({"x.inp", "--divergence-bound", "abc"});
  EXPECT_EQ(conv.rfind("--divergence-bound: ", 0), 0u) << conv;
  EXPECT_TRUE(contains(conv, "abc")) << conv;
  EXPECT_EQ(message({}), "case: required (see --help)");
}

}  // namespace
