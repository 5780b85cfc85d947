// Indexed identifiers as axes of taifun-map --axis and taifun-boundary --grid
// (lib/study/grid.hpp): one index, several that move together, negated indices, the canonical
// identifier and dimension name, the point's set lines, and every rule that refuses one.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "input/parameters.hpp"
#include "study/grid.hpp"

using namespace taifun;
using study::Axis;

namespace {

std::string error_of(const std::vector<std::string>& given) {
  try {
    study::parse_axes(given, "--grid");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
    return e.what();
  }
  return {};
}

// A four-ply laminate with one material and 3 x 2 modes, as the case's parameters.
input::ParameterSet four_plies() {
  std::string text =
      "Plate model = 'laminate'\nNumber of modes = 3\nSpanwise modes = 2\n"
      "Material E1 (1) = 181e9\nMaterial E2 (1) = 10.3e9\nMaterial G12 (1) = 7.17e9\n"
      "Material nu12 (1) = 0.28\nMaterial density (1) = 1590\n"
      "Start surface plot(1) = 2\n";
  for (int k = 1; k <= 4; ++k)
    text += "Ply material (" + std::to_string(k) + ") = 1\nPly angle (" + std::to_string(k) +
            ") = 0\nPly thickness (" + std::to_string(k) + ") = 0.5e-3\n";
  return input::ParameterSet::parse(text, "four.inp");
}

std::string missing_error(const std::string& axis, const input::ParameterSet& base) {
  try {
    study::refuse_missing_indices(study::parse_axes({axis}, "--grid"), base, "--grid");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
    return e.what();
  }
  return {};
}

}  // namespace

TEST(StudyGridIndexed, OneIndexIsOneIdentifier) {
  const Axis a = study::parse_axis("ply  ANGLE(2) = 0:90:45");
  EXPECT_EQ(a.identifier, "Ply angle (2)");
  EXPECT_EQ(a.name, "ply_angle_2");
  EXPECT_EQ(a.indices, (std::vector<int>{2}));
  EXPECT_EQ(a.values, (std::vector<double>{0, 45, 90}));
  EXPECT_EQ(a.set_lines(1), (std::vector<std::string>{"Ply angle (2) = 45"}));
  EXPECT_EQ(a.identifiers(), (std::vector<std::string>{"Ply angle (2)"}));
  ASSERT_NE(a.spec, nullptr);
  EXPECT_TRUE(a.sets(*a.spec, 2));
  EXPECT_FALSE(a.sets(*a.spec, 3));
  // An identifier written without a blank before '(' keeps the registry's spelling.
  const Axis s = study::parse_axis("Start surface plot (1)=1,2");
  EXPECT_EQ(s.identifier, "Start surface plot(1)");
  EXPECT_EQ(s.name, "start_surface_plot_1");
}

TEST(StudyGridIndexed, SeveralIndicesMoveTogetherAndMinusNegates) {
  const Axis a = study::parse_axis("Ply angle (2, 15)=0:90:30");
  EXPECT_EQ(a.identifier, "Ply angle (2,15)");
  EXPECT_EQ(a.name, "ply_angle_2_15");
  EXPECT_EQ(a.set_lines(2), (std::vector<std::string>{"Ply angle (2) = 60", "Ply angle (15) = 60"}));
  const Axis b = study::parse_axis("Ply angle (1,-2,-3,4)=0,22.5");
  EXPECT_EQ(b.identifier, "Ply angle (1,-2,-3,4)");
  EXPECT_EQ(b.name, "ply_angle_1_m2_m3_4");
  EXPECT_EQ(b.values, (std::vector<double>{0, 22.5}));  // the axis value is the positive one
  // 0 negated is written "0", not "-0".
  EXPECT_EQ(b.set_lines(0), (std::vector<std::string>{"Ply angle (1) = 0", "Ply angle (2) = 0",
                                                      "Ply angle (3) = 0", "Ply angle (4) = 0"}));
  EXPECT_EQ(b.set_lines(1),
            (std::vector<std::string>{"Ply angle (1) = 22.5", "Ply angle (2) = -22.5",
                                      "Ply angle (3) = -22.5", "Ply angle (4) = 22.5"}));
  // A grid's points carry every index's line, axis by axis.
  const auto axes = study::parse_axes({"Ply angle (2,3)=0,45", "Mach number=2,3"});
  EXPECT_EQ(study::point_set_lines(axes, 3),
            (std::vector<std::string>{"Ply angle (2) = 45", "Ply angle (3) = 45",
                                      "Mach number = 3"}));
  // Several indices of the same identifier on different axes are fine while they differ.
  EXPECT_EQ(study::parse_axes({"Ply angle (1,4)=0,45", "Ply angle (2,3)=0,90"}).size(), 2u);
}

TEST(StudyGridIndexed, RefusesEveryBrokenRuleByName) {
  struct Case {
    std::vector<std::string> given;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"Ply angle=0:90:15"}, "'Ply angle (k)' is an indexed identifier: give its index, e.g. "
                              "'Ply angle (2)=...', or several that move together, "
                              "'Ply angle (2,15)=...'"},
      {{"Ply angle (0)=0:90:15"}, "index '0' is not an integer >= 1"},
      {{"Ply angle (2,x)=0:90:15"}, "index 'x' is not an integer >= 1"},
      {{"Ply angle (2,)=0:90:15"}, "index '' is not an integer >= 1"},
      {{"Ply angle (2.5)=0"}, "not an integer >= 1"},
      {{"Ply angle (2,-2)=0"}, "'Ply angle (k)': index 2 given twice"},
      {{"Mach number (2)=1.5"}, "'Mach number' is not an indexed identifier"},
      {{"Ply material (1)=1.5"}, "not an integer"},
      {{"Ply angle (2,3)=0,45", "Ply angle (3)=0,90"}, "already an axis"},
      {{"Ply angle (2)=0,45", "ply angle(2)=0,90"}, "already an axis"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.given);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "given '" << c.given.back() << "': expected a message with '" << c.expected
        << "', got '" << msg << "'";
  }
}

TEST(StudyGridIndexed, SetOfAnAxisIndexIsRefusedOtherIndicesPass) {
  const auto axes = study::parse_axes({"Ply angle (2,15)=0:90:15"}, "--grid");
  EXPECT_NO_THROW(study::refuse_sets_on_axes({"Ply angle (3) = 30"}, axes, "--grid"));
  try {
    study::refuse_sets_on_axes({"ply angle(15)=30"}, axes, "--grid");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Ply angle (15) is also the axis --grid"),
              std::string::npos)
        << e.what();
  }
}

TEST(StudyGridIndexed, AnIndexTheCaseDoesNotHaveIsRefusedByName) {
  const input::ParameterSet base = four_plies();
  EXPECT_EQ(missing_error("Ply angle (1,-2,-3,4)=0:90:15", base), "");
  EXPECT_EQ(missing_error("Ply thickness (3)=1e-3", base), "");
  EXPECT_EQ(missing_error("Material E1 (1)=150e9", base), "");
  EXPECT_EQ(missing_error("Material alpha1 (1)=1e-6", base), "");  // material 1 exists
  EXPECT_EQ(missing_error("Initial displ. (6)=0.1", base), "");
  EXPECT_EQ(missing_error("Start surface plot(1)=1,3", base), "");
  EXPECT_EQ(missing_error("Ply angle (2,5)=0:90:15", base),
            "--grid 'Ply angle (2,5)=0:90:15': Ply angle (5): the case has no ply 5 (its plies: "
            "1, 2, 3, 4)");
  EXPECT_EQ(missing_error("Material E1 (2)=150e9", base),
            "--grid 'Material E1 (2)=150e9': Material E1 (2): the case has no material 2 (its "
            "materials: 1)");
  EXPECT_EQ(missing_error("Initial displ. (7)=0.1", base),
            "--grid 'Initial displ. (7)=0.1': Initial displ. (7): the case has no mode 7 (Number "
            "of modes x Spanwise modes = 6)");
  EXPECT_NE(missing_error("End surface plot(1)=5", base).find("the case does not set it"),
            std::string::npos);
  const input::ParameterSet isotropic = input::ParameterSet::parse("Lambda = 300\n", "iso.inp");
  EXPECT_NE(missing_error("Ply angle (1)=0,45", isotropic).find("the case has no ply 1 (it "
                                                                 "defines no plies"),
            std::string::npos);
}
