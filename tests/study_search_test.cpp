// Parameter studies (thesis 4.4): the automatic critical-value search with piston theory
// against the linear eigenvalues (two independent computations), the iteration values and
// the time resolution index of eq. 5.1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "input/config.hpp"
#include "input/parameters.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "study/study.hpp"
#include "test_util.hpp"

using namespace taifun;

namespace {

std::string search_case(const std::string& edges, double r, int modes, double lo, double hi,
                        double dtau) {
  return "Aerodynamic model = 'piston'\n"
         "Boundary constraints = '" +
         edges +
         "'\n"
         "Aspect ratio = " +
         std::to_string(r) +
         "\n"
         "Mach number = 2\nDensity ratio = 0.01\nPoisson ratio = 0.3\n"
         "Number of modes = " +
         std::to_string(modes) +
         "\n"
         "Nonlinear = .true.\nZero edge displacement = .true.\n"
         "Delta tau = " +
         std::to_string(dtau) +
         "\nMax tau = 100\n"
         "Initial velocity (1) = 0.001\nOutput to file = .false.\n"
         "Analyse solution = .true.\nAnalyse sol. at point = 3\n"
         "Min. stable amplitudes = 20\nAnalysis increment = 250\n"
         "Automatic adjustment = .true.\nAdjustment parameter = Lambda\n"
         "Lower range value = " +
         std::to_string(lo) + "\nUpper range value = " + std::to_string(hi) +
         "\nExpand upper range by = 50\nRange precision = 0.5\nMax. adjustment steps = 40\n"
         "Keep interim solutions = .false.\n";
}

double eigen_onset_lambda(modes::Edge f, double r, int modes, double mach, double mu) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = f;
  s.aspect_ratio = r;
  s.modes_x = modes;
  s.nonlinear = false;
  const auto on = stability::piston_flutter_onset(structure::PlateModel(s), mu / mach);
  EXPECT_TRUE(on.found);
  return on.value * mach;
}

}  // namespace

TEST(StudySearch, CriticalLambdaMatchesEigenvalues) {
  struct Case {
    const char* edges;
    modes::Edge family;
    double r;
    int modes;
    double dtau;
  };
  for (const Case c : {Case{"pinned", modes::Edge::Pinned, 0.0, 6, 2e-4},
                       Case{"pinned", modes::Edge::Pinned, 1.0, 6, 1e-4},
                       Case{"clamped", modes::Edge::Clamped, 0.0, 8, 1e-4}}) {
    const double eig = eigen_onset_lambda(c.family, c.r, c.modes, 2.0, 0.01);
    // A bracket that does not contain the boundary: the search must expand it first.
    const std::string text = search_case(c.edges, c.r, c.modes, 0.85 * eig, 0.97 * eig, c.dtau);
    const input::ParameterSet p = input::ParameterSet::parse(text, "search.inp");
    const input::Configuration cs = input::configure(p);
    Log log("test", false);
    study::StudyOptions so;
    so.run.progress = false;
    const study::AdjustmentResult r = study::run_adjustment(p, cs, text, log, so);
    ASSERT_EQ(r.status, study::SearchStatus::Converged) << r.message;
    EXPECT_LE(r.upper - r.lower, 0.5);
    // Range precision plus 0.05% for the time discretization and the finite observation.
    const double tol = 0.5 + 5e-4 * eig;
    EXPECT_NEAR(r.critical, eig, tol)
        << c.edges << " a/b = " << c.r << ": expected " << eig << " (eigenvalues), actual "
        << r.critical << " (time marching) after " << r.runs.size() << " runs";
    EXPECT_GT(r.runs.size(), 3u);
    std::printf(
        "[ search   ] %s a/b=%g: eigenvalue lambda_crit %.3f (lambda/M %.3f), search %.3f in "
        "[%.3f, %.3f], %zu runs\n",
        c.edges, c.r, eig, eig / 2, r.critical, r.lower, r.upper, r.runs.size());
  }
}

TEST(StudySearch, IterationValues) {
  input::IterationOptions it;
  it.increment = 5;
  it.limit = 20;
  EXPECT_EQ(study::iteration_values(0, it), (std::vector<double>{0, 5, 10, 15, 20}));
  it.multiply = true;
  it.increment = 2;
  it.limit = 10;
  EXPECT_EQ(study::iteration_values(1, it), (std::vector<double>{1, 2, 4, 8}));
  it.multiply = false;
  it.increment = -0.5;
  it.limit = 1;
  EXPECT_EQ(study::iteration_values(2, it), (std::vector<double>{2, 1.5, 1}));
}

TEST(StudySearch, TimeResolutionIndexOfEquation51) {
  // eps = 1%, Fs = 3, r = 2, p = 1.75: 3 * 0.01 * 3.3636 / 2.3636 = 4.269%.
  const double rp = std::pow(2.0, 1.75);
  EXPECT_TRUE(test::near_rel(study::time_resolution_index(1.01, 1.0, 3.0),
                             300 * 0.01 * rp / (rp - 1), 1e-12));
  EXPECT_NEAR(study::time_resolution_index(1.0, 1.0, 3.0), 0.0, 1e-15);
}
