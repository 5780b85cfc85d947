// The critical-value search cannot walk into nonsense: it never expands
// Lambda, Density ratio or Aspect ratio below 0, and it stops when every run so far diverged
// before one period of the lowest mode (numerical instability) instead of expanding further.
// The warnings of a study's runs are given once per study. An analysed run ends when the
// analysis has identified the motion, not at Max tau (docs/analysis.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "input/resources.hpp"
#include "run/case_run.hpp"
#include "study/study.hpp"
#include "test_util.hpp"

using namespace taifun;

namespace {

// 2-D pinned panel, piston theory, 4 modes: a few seconds per search.
std::string piston_case(const std::string& extra) {
  return "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
         "Mach number = 2\nLambda = 600\nDensity ratio = 0.01\nNumber of modes = 4\n"
         "Nonlinear = .true.\nZero edge displacement = .true.\nDelta tau = 0.001\n"
         "Max tau = 100\nInitial velocity (1) = 0.001\nOutput to file = .false.\n"
         "Analyse solution = .true.\nAnalyse sol. at point = 3\nMin. stable amplitudes = 20\n"
         "Analysis increment = 250\nAutomatic adjustment = .true.\n"
         "Keep interim solutions = .false.\nMax. adjustment steps = 40\n" +
         extra;
}

study::AdjustmentResult search(const std::string& text) {
  const input::ParameterSet p = input::ParameterSet::parse(text, "search.inp");
  const input::Configuration c = input::configure(p);
  Log log("test", false);
  study::StudyOptions so;
  so.run.progress = false;
  return study::run_adjustment(p, c, text, log, so);
}

double lowest_value(const study::AdjustmentResult& r) {
  double v = 1e300;
  for (const study::Evaluation& e : r.runs) v = std::min(v, e.value);
  return v;
}

}  // namespace

// Linear panel above the boundary for every density ratio (lambda/M = 400 > 343): the lower
// end is never damped (the runs grow and diverge after a few cycles: physical, not early).
// The range moves down by 0.05 from 0.005: clipped to 0, evaluated there, then stop.
TEST(StudyStops, DensityRatioIsClippedAtZeroThenTheSearchStops) {
  const study::AdjustmentResult r =
      search(piston_case("Lambda = 800\nNonlinear = .false.\nRange precision = 0.0001\n"
                         "Adjustment parameter = Density ratio\n"
                         "Lower range value = 0.005\nUpper range value = 0.01\n"
                         "Expand upper range by = 0.05\n"));
  EXPECT_EQ(r.status, study::SearchStatus::LowerLimit) << r.message;
  EXPECT_EQ(lowest_value(r), 0.0);
  EXPECT_EQ(r.runs.size(), 3u);
  EXPECT_NE(r.message.find("Density ratio: the lower end Density ratio = 0 is not damped"),
            std::string::npos)
      << r.message;
}

// Without aerodynamic damping (Density ratio = 0) nothing is damped at any Lambda: the range
// [10, 20] moves down to [-5, 10], clipped to [0, 10], and the search stops at Lambda = 0.
TEST(StudyStops, LambdaIsNeverExpandedBelowZero) {
  const study::AdjustmentResult r = search(
      piston_case("Density ratio = 0\nRange precision = 0.0001\nAdjustment parameter = Lambda\n"
                  "Lower range value = 10\nUpper range value = 20\n"
                  "Expand upper range by = 15\n"));
  EXPECT_EQ(r.status, study::SearchStatus::LowerLimit) << r.message;
  EXPECT_EQ(lowest_value(r), 0.0);
  EXPECT_LE(r.runs.size(), 3u);
  EXPECT_NE(r.message.find("Lambda: the lower end Lambda = 0 is not damped"), std::string::npos)
      << r.message;
}

// Adams-Bashforth far above its step bound (|s| dtau ~ 6 for the 8th mode): both ends diverge
// within a fraction of the lowest period; the search stops after those two runs (it used to
// expand downwards through 50 diverging runs).
TEST(StudyStops, EveryRunDivergingAtOnceStopsTheSearch) {
  const study::AdjustmentResult r = search(
      piston_case("Number of modes = 8\nDelta tau = 0.01\nIntegration method = 'adams-bashforth'\n"
                  "Initial velocity (1) = 0.01\nLower range value = 500\nUpper range value = 650\n"
                  "Expand upper range by = 50\n"));
  EXPECT_EQ(r.status, study::SearchStatus::Unstable) << r.message;
  ASSERT_EQ(r.runs.size(), 2u);
  for (const study::Evaluation& e : r.runs) {
    EXPECT_TRUE(e.diverged_early()) << e.value << ": tau " << e.tau_end;
    EXPECT_NEAR(e.lowest_period, 2 / M_PI, 1e-9);  // 2 pi / pi^2: the first pinned mode
  }
  EXPECT_NE(r.message.find("numerical instability"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("try a smaller Delta tau"), std::string::npos) << r.message;
  // The same case with the exponential default does not diverge: it finds the boundary
  // (lambda/M = 343.3 for the 2-D pinned panel, eigenvalues; 8 modes at dtau = 0.01 is coarse).
  const study::AdjustmentResult ok =
      search(piston_case("Number of modes = 8\nDelta tau = 0.01\nInitial velocity (1) = 0.01\n"
                         "Lower range value = 500\nUpper range value = 650\n"
                         "Expand upper range by = 50\n"));
  EXPECT_EQ(ok.status, study::SearchStatus::Converged) << ok.message;
  EXPECT_NEAR(ok.critical / 2, 343.3, 0.03 * 343.3);
}

// A divergence after some cycles, or as fast as the linearized physics grows, is not "early".
TEST(StudyStops, DivergenceAfterCyclesIsNotEarly) {
  study::Evaluation e;
  e.status = integrate::Status::Diverged;
  e.lowest_period = 0.6;
  e.tau_end = 5;
  EXPECT_FALSE(e.diverged_early());
  e.tau_end = 0.1;
  EXPECT_TRUE(e.diverged_early());
  e.linear_growth = 20;  // far above the boundary: the physics can grow that fast
  EXPECT_FALSE(e.diverged_early());
  e.linear_growth = 5;  // a factor e^0.5 in tau = 0.1: not from 0.01 to the bound
  EXPECT_TRUE(e.diverged_early());
  e.status = integrate::Status::Completed;
  EXPECT_FALSE(e.diverged_early());
}

// Each kind of warning once per study, not once per run (the step-size bound here).
TEST(StudyStops, WarningsOncePerStudy) {
  const std::string text = piston_case(
      "Number of modes = 8\nDelta tau = 0.002\nMax tau = 0.02\nAnalyse solution = .false.\n"
      "Automatic adjustment = .false.\nIntegration method = 'adams-bashforth'\n");
  const input::ParameterSet p = input::ParameterSet::parse(text, "sweep.inp");
  Log log("test", false);
  study::StudyOptions so;
  so.run.progress = false;
  study::StudyWarnings warned;
  study::evaluate(p, text, "Lambda", {100, 200, 300}, log, so, &warned);
  study::evaluate(p, text, "Lambda", {400}, log, so, &warned);
  const auto n = std::count(warned.kinds.begin(), warned.kinds.end(), "Delta tau");
  EXPECT_EQ(n, 1);
  ASSERT_FALSE(warned.texts.empty());
  EXPECT_NE(warned.texts.front().find("above the stability bound"), std::string::npos);
}

// The analysed run's end: past Max tau until the analysis is done, at most to the cap, which
// the resource estimate uses; a run the user did not ask to analyse ends at Max tau.
TEST(StudyStops, AnalysedRunEndsWhenTheMotionIsIdentified) {
  const std::string text = piston_case(
      "Automatic adjustment = .false.\nMax tau = 0.2\nStart analyse at tau = 15\nLambda = 640\n");
  const input::ParameterSet p = input::ParameterSet::parse(text, "run.inp");
  const input::Configuration c = input::configure(p);
  // 2-D: T_ref = 2/pi; skip 5 + 500 amplitudes.
  EXPECT_NEAR(c.analysis_tau_cap(), 5 + 500 * 2 / M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(c.run_end_tau(), c.analysis_tau_cap());
  EXPECT_NEAR(input::estimate_resources(c).steps, c.analysis_tau_cap() / 0.001, 1e-6);
  Log log("test", false);
  integrate::CaseRunOptions ro;
  ro.progress = false;
  input::Configuration run = c;
  run.output.plot_solution = false;
  const integrate::CaseRunResult r = integrate::run_case(run, input::Provenance{p, text}, log, ro);
  EXPECT_EQ(r.analysis.classification, analysis::Classification::Damped) << r.analysis.reason;
  EXPECT_GE(r.summary.tau_end, 15);  // past Max tau = 0.2, at least to Start analyse at tau
  EXPECT_LT(r.summary.tau_end, c.analysis_tau_cap());
  EXPECT_EQ(r.summary.status, integrate::Status::Stopped);

  input::Configuration plain = c;
  plain.analysis.enabled = false;
  EXPECT_DOUBLE_EQ(plain.run_end_tau(), 0.2);
  plain.analysis.enabled = true;
  plain.analysis.continue_past_max_tau = false;  // as a sweep runs an unanalysed case
  EXPECT_DOUBLE_EQ(plain.run_end_tau(), 0.2);
  plain.integrator.max_tau = 1000;  // Max tau beyond the cap: Max tau
  plain.analysis.continue_past_max_tau = true;
  EXPECT_DOUBLE_EQ(plain.run_end_tau(), 1000);
}

// Potential flow needs Density ratio > 0: the clipped end 0 is not run; the search stops at
// the last valid lower end, naming the parameter and the rule.
TEST(StudyStops, ClippedEndThatIsInvalidIsNotRun) {
  const std::string text =
      "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Mach number = 2\nLambda = 3000\nNumber of modes = 2\nNonlinear = .false.\n"
      "Delta tau = 0.002\nMax tau = 20\nInitial velocity (1) = 0.01\nOutput to file = .false.\n"
      "Analyse solution = .true.\nAnalyse sol. at point = 3\nAutomatic adjustment = .true.\n"
      "Adjustment parameter = Density ratio\nLower range value = 0.02\n"
      "Upper range value = 0.04\nExpand upper range by = 0.05\nRange precision = 0.0001\n"
      "Keep interim solutions = .false.\n";
  test::TempDir dir;
  const input::ParameterSet p = input::ParameterSet::parse(text, "search.inp");
  const input::Configuration c = input::configure(p);
  Log log("test", false);
  study::StudyOptions so;
  so.run.progress = false;
  so.run.cache.dir = dir / "cache";
  const study::AdjustmentResult r = study::run_adjustment(p, c, text, log, so);
  EXPECT_EQ(r.status, study::SearchStatus::LowerLimit) << r.message;
  EXPECT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(lowest_value(r), 0.02);
  EXPECT_NE(r.message.find("Density ratio: the lower end Density ratio = 0.02 is not damped and "
                           "the range cannot be expanded to 0 (Density ratio: must be > 0"),
            std::string::npos)
      << r.message;
}
