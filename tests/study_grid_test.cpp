// The axis / grid syntax shared by taifun-map --axis, taifun-boundary --grid and the Snakemake
// workflow (lib/study/grid.hpp): values, canonical identifiers, row-major points, and every
// rule that refuses a specification.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "study/grid.hpp"

using namespace taifun;
using study::Axis;

namespace {

// The message of the Usage error a specification gives ("" when it parses).
std::string error_of(const std::vector<std::string>& given) {
  try {
    study::parse_axes(given);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
    return e.what();
  }
  return {};
}

}  // namespace

TEST(StudyGrid, RangeIsInclusiveAndSnapsToTheDecimalValues) {
  const Axis a = study::parse_axis("Pre-stress Rx=-40:0:10");
  EXPECT_EQ(a.identifier, "Pre-stress Rx");
  EXPECT_EQ(a.name, "pre_stress_rx");
  EXPECT_EQ(a.values, (std::vector<double>{-40, -30, -20, -10, 0}));
  EXPECT_EQ(a.set_lines(1), (std::vector<std::string>{"Pre-stress Rx = -30"}));
  // 0.1 steps: 0.3 is the double nearest 0.3, not 0.1 + 0.1 + 0.1.
  const Axis m = study::parse_axis("mach  NUMBER = 1.1:1.5:0.1");
  EXPECT_EQ(m.identifier, "Mach number");
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m.values[2], 1.3);
  EXPECT_EQ(m.values[4], 1.5);
  EXPECT_EQ(m.texts[2], "1.3");
  // A range that does not reach its end stops before it; a descending range.
  EXPECT_EQ(study::parse_axis("Lambda=0:25:10").values, (std::vector<double>{0, 10, 20}));
  EXPECT_EQ(study::parse_axis("Lambda=600:0:-300").values, (std::vector<double>{600, 300, 0}));
  EXPECT_EQ(study::parse_axis("Lambda=5:5:1").values, (std::vector<double>{5}));
}

TEST(StudyGrid, ListsKeepTheirOrderAndAcceptInputSyntax) {
  const Axis a = study::parse_axis("Aspect ratio=0, 0.5,1,2");
  EXPECT_EQ(a.values, (std::vector<double>{0, 0.5, 1, 2}));
  EXPECT_EQ(study::parse_axis("Lambda=1.5d2").values, (std::vector<double>{150}));
  const Axis n = study::parse_axis("Number of modes=4,6");
  EXPECT_EQ(n.texts, (std::vector<std::string>{"4", "6"}));
}

TEST(StudyGrid, PointsAreRowMajorWithTheLastAxisFastest) {
  const auto axes = study::parse_axes({"Pre-stress Rx=-20:0:10", "Lambda=0,300"});
  ASSERT_EQ(study::point_count(axes), 6u);
  EXPECT_EQ(study::point_index(axes, 0), (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(study::point_index(axes, 1), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(study::point_index(axes, 5), (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(study::point_set_lines(axes, 3),
            (std::vector<std::string>{"Pre-stress Rx = -10", "Lambda = 300"}));
  EXPECT_EQ(study::point_count({}), 1u);
  EXPECT_THROW(study::point_index(axes, 6), Error);
}

TEST(StudyGrid, WorkflowListSplitsAtSemicolons) {
  EXPECT_EQ(study::split_axes("Pre-stress Rx=-20:0:10; Lambda=0:600:100;"),
            (std::vector<std::string>{"Pre-stress Rx=-20:0:10", "Lambda=0:600:100"}));
  EXPECT_TRUE(study::split_axes(" ; ").empty());
}

TEST(StudyGrid, DimensionNames) {
  EXPECT_EQ(study::dimension_name("Mach number"), "mach_number");
  EXPECT_EQ(study::dimension_name("Pre-stress Ry"), "pre_stress_ry");
  EXPECT_EQ(study::dimension_name("Structural Damping"), "structural_damping");
  EXPECT_EQ(study::dimension_name(" a3/D (x) "), "a3_d_x");
}

TEST(StudyGrid, RefusesEveryBrokenRuleByName) {
  struct Case {
    std::vector<std::string> given;
    std::string expected;  // part of the message
  };
  const std::vector<Case> cases = {
      {{"Lambda 0:600:10"}, "no '='"},
      {{"Lamda=0:600:10"}, "did you mean 'Lambda'"},
      {{"Frobnication=1"}, "unknown identifier"},
      {{"Boundary constraints=1,2"}, "not numeric"},
      {{"Initial displ.=0.1"}, "indexed identifier: give its index"},
      {{"Lambda="}, "no values"},
      {{"Lambda=0:600"}, "a:b:step"},
      {{"Lambda=0:600:0"}, "must not be 0"},
      {{"Lambda=0:600:-10"}, "goes away from the end"},
      {{"Lambda=0:1:1e-9"}, "at most 100000"},
      {{"Lambda=1,x"}, "not a real number"},
      {{"Lambda=1,,2"}, "empty value"},
      {{"Lambda=1,2,1"}, "given twice"},
      {{"Number of modes=2.5"}, "not an integer"},
      {{"Lambda=1", "lambda=2"}, "already an axis"},
      {{"Lambda=1:1000:1", "Mach number=1:2:0.0005"}, "at most 1000000"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.given);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "given '" << c.given.front() << "': expected a message with '" << c.expected
        << "', got '" << msg << "'";
  }
  // The option is named as the user typed it.
  try {
    study::parse_axes({"Lambda=0:600:0"}, "--grid");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--grid 'Lambda=0:600:0'", 0), 0u) << e.what();
  }
}

// A rule broken by a point's own axis value is located by the point, not by the "--set" its
// line was loaded under; a value of the input file or of the user's --set keeps its location.
TEST(StudyGrid, PointErrorsNameThePointBeforeTheRule) {
  const std::vector<Axis> axes = study::parse_axes({"Mach number=0.5,2"}, "--grid");
  const std::string where = "--grid point 'Mach number = 0.5'";
  const Error own(ErrorKind::Input, "Mach number", "must be >= 1 (got 0.5)", {"--set"});
  const Error e = study::point_error(own, axes, where);
  EXPECT_STREQ(e.what(), "--grid point 'Mach number = 0.5': Mach number: must be >= 1 (got 0.5)");
  EXPECT_EQ(e.kind(), ErrorKind::Input);
  EXPECT_TRUE(e.location().empty());
  const Error other(ErrorKind::Input, "Aerodynamic model", "rule", {"--set"});
  EXPECT_STREQ(study::point_error(other, axes, where).what(),
               "--set: --grid point 'Mach number = 0.5': Aerodynamic model: rule");
  const Error in_file(ErrorKind::Input, "Mach number", "rule", {"case.inp", 3});
  EXPECT_STREQ(study::point_error(in_file, axes, where).what(),
               "case.inp:3: --grid point 'Mach number = 0.5': Mach number: rule");
}
