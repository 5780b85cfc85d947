// The structured error: what() composed from location, subject and reason;
// located() keeps the innermost location; within() names a larger subject; every ErrorKind has
// its exit code; and the tool skeleton (core/tool.hpp) maps what a tool throws to those codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/signals.hpp"
#include "core/tool.hpp"

namespace {

using taifun::Error;
using taifun::ErrorKind;
using taifun::SourceLocation;

TEST(CoreError, WhatIsLocationSubjectReason) {
  EXPECT_STREQ(
      Error(ErrorKind::Input, "Mach number", "must be >= 1 (got 0.8)", {"case.inp", 37}).what(),
      "case.inp:37: Mach number: must be >= 1 (got 0.8)");
  // Each part only when known.
  EXPECT_STREQ(Error(ErrorKind::Input, "Mach number", "must be >= 1").what(),
               "Mach number: must be >= 1");
  EXPECT_STREQ(Error(ErrorKind::Usage, "", "no input file given").what(), "no input file given");
  EXPECT_STREQ(Error(ErrorKind::Io, "", "not an HDF5 file", {"run.h5"}).what(),
               "run.h5: not an HDF5 file");
  EXPECT_STREQ(Error(ErrorKind::Io, "run.h5:/q", "").what(), "run.h5:/q");
  const Error e(ErrorKind::Input, "Lambda", "must be >= 0", {"c.inp", 3});
  EXPECT_EQ(e.kind(), ErrorKind::Input);
  EXPECT_EQ(e.subject(), "Lambda");
  EXPECT_EQ(e.reason(), "must be >= 0");
  EXPECT_EQ(e.location().file, "c.inp");
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().str(), "c.inp:3");
  EXPECT_EQ(SourceLocation{"c.inp"}.str(), "c.inp");  // line 0: the whole file
  EXPECT_TRUE(SourceLocation{}.empty());
}

TEST(CoreError, LocatedAddsALocationAndKeepsAnInnerOne) {
  const Error bare(ErrorKind::Input, "Mach number", "must be >= 1");
  const Error at = bare.located({"case.inp", 12});
  EXPECT_STREQ(at.what(), "case.inp:12: Mach number: must be >= 1");
  EXPECT_EQ(at.kind(), ErrorKind::Input);
  EXPECT_EQ(at.subject(), "Mach number");
  // The innermost reader knows best: an outer located() does not replace the location.
  const Error again = at.located({"other.inp", 99});
  EXPECT_STREQ(again.what(), "case.inp:12: Mach number: must be >= 1");
  EXPECT_EQ(again.location().line, 12);
}

TEST(CoreError, WithinNamesTheLargerSubjectAndKeepsTheRest) {
  const Error inner(ErrorKind::Numeric, "p-method", "branch 2 lost at lambda = 500",
                    {"case.inp", 4});
  const Error outer = inner.within("point 3 (Lambda=100)");
  EXPECT_STREQ(outer.what(),
               "case.inp:4: point 3 (Lambda=100): p-method: branch 2 lost at lambda = 500");
  EXPECT_EQ(outer.kind(), ErrorKind::Numeric);
  EXPECT_EQ(outer.reason(), inner.reason());
  EXPECT_EQ(outer.location().str(), "case.inp:4");
  // Without a subject the outer one is the subject.
  EXPECT_STREQ(Error(ErrorKind::Io, "", "cannot write").within("-o x.csv").what(),
               "-o x.csv: cannot write");
  // Nesting reads outermost first.
  EXPECT_EQ(inner.within("b").within("a").subject(), "a: b: p-method");
}

// The exit code each kind must have (README.md "Exit status"). A switch without default: a new
// ErrorKind that is not given its code here fails to compile (-Wswitch, warnings are errors).
int documented_exit_code(ErrorKind k) {
  switch (k) {
    case ErrorKind::Usage:
      return 1;
    case ErrorKind::Input:
      return 1;
    case ErrorKind::Io:
      return 2;
    case ErrorKind::Numeric:
      return 6;
    case ErrorKind::Internal:
      return 4;
  }
  return -1;
}

TEST(CoreError, EveryKindHasItsExitCode) {
  EXPECT_EQ(taifun::kExitOk, 0);
  EXPECT_EQ(taifun::kExitDiverged, 3);
  EXPECT_EQ(taifun::kExitNotConverged, 5);
  EXPECT_EQ(taifun::kExitNumeric, 6);
  std::vector<int> seen;
  for (int i = 0; i <= static_cast<int>(ErrorKind::Internal); ++i) {
    const auto k = static_cast<ErrorKind>(i);
    EXPECT_EQ(taifun::exit_code(k), documented_exit_code(k)) << "kind " << i;
    // Through the skeleton's one catch, too.
    taifun::Log quiet("test", false);
    int code = -1;
    try {
      throw Error(k, "x", "y");
    } catch (...) {
      code = taifun::report_current_exception(quiet);
    }
    EXPECT_EQ(code, documented_exit_code(k)) << "kind " << i;
    seen.push_back(code);
  }
  // A numerical failure is no longer reported as a bug.
  EXPECT_NE(taifun::exit_code(ErrorKind::Numeric), taifun::kExitInternal);
  EXPECT_EQ(seen.size(), 5u);
}

int code_of(const std::function<void()>& f) {
  taifun::Log quiet("test", false);
  try {
    f();
  } catch (...) {
    return taifun::report_current_exception(quiet);
  }
  return -1;
}

TEST(CoreTool, TheOneCatchMapsEveryException) {
  EXPECT_EQ(code_of([] {
              throw std::filesystem::filesystem_error(
                  "create_directories", "/x", std::make_error_code(std::errc::permission_denied));
            }),
            taifun::kExitIo);
  EXPECT_EQ(code_of([] { throw std::logic_error("a bug"); }), taifun::kExitInternal);
  EXPECT_EQ(code_of([] { throw 42; }), taifun::kExitInternal);
  EXPECT_EQ(code_of([] { throw taifun::Interrupted(15); }), 128 + 15);
  taifun::clear_interrupted();
}

int run(taifun::Tool& tool, std::vector<std::string> args, const taifun::Tool::Body& body) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return tool.run(static_cast<int>(argv.size()), argv.data(), body);
}

TEST(CoreTool, RunParsesAnswersVersionAndMapsErrors) {
  {
    taifun::Tool tool("taifun-test", "test");
    int n = 0;
    tool.app().add_option("--n", n);
    tool.add_quiet_flag();
    bool ran = false;
    EXPECT_EQ(run(tool, {"taifun-test", "--n", "3", "-q"},
                  [&](taifun::Log&) {
                    ran = true;
                    return 5;
                  }),
              5);
    EXPECT_TRUE(ran);
    EXPECT_EQ(n, 3);
    EXPECT_TRUE(tool.quiet());
  }
  {
    taifun::Tool tool("taifun-test", "test");
    bool ran = false;
    auto body = [&](taifun::Log&) {
      ran = true;
      return 0;
    };
    EXPECT_EQ(run(tool, {"taifun-test", "--no-such-option"}, body), taifun::kExitInput);
    EXPECT_FALSE(ran);
  }
  {
    taifun::Tool tool("taifun-test", "test");
    std::string req;
    tool.app().add_option("case", req)->required();
    bool ran = false;
    // --version answers even where an argument is required; the body does not run.
    EXPECT_EQ(run(tool, {"taifun-test", "--version"},
                  [&](taifun::Log&) {
                    ran = true;
                    return 1;
                  }),
              0);
    EXPECT_FALSE(ran);
  }
  for (ErrorKind k : {ErrorKind::Usage, ErrorKind::Io, ErrorKind::Numeric}) {
    taifun::Tool tool("taifun-test", "test");
    EXPECT_EQ(
        run(tool, {"taifun-test", "-q"}, [&](taifun::Log&) -> int { throw Error(k, "s", "r"); }),
        taifun::kExitInput)  // -q is not declared here: a usage error before the body
        << static_cast<int>(k);
    taifun::Tool tool2("taifun-test", "test");
    EXPECT_EQ(run(tool2, {"taifun-test"}, [&](taifun::Log&) -> int { throw Error(k, "s", "r"); }),
              taifun::exit_code(k));
  }
}

}  // namespace
