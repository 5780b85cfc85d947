// Automatic solution analysis (thesis 4.4): options, errors, small building blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "core/error.hpp"
#include "test_util.hpp"

using taifun::Error;
using taifun::ErrorKind;
using taifun::analysis::Analyzer;
using taifun::analysis::Classification;
using taifun::analysis::Options;
using taifun::analysis::refine_parabola;
using taifun::test::near_rel;

TEST(AnalysisOptions, DefaultsAreThoseOfAppendixD) {
  const Options o;
  EXPECT_FALSE(o.compare_slopes);              // Compare slopes = .false.
  EXPECT_EQ(o.n_slopes, 5);                    // No. of values to comp. = 5
  EXPECT_EQ(o.min_stable_amplitudes, 100);     // Min. stable amplitudes = 100
  EXPECT_EQ(o.max_allowed_deviation, 0.0005);  // Max. allowed deviation = 0.0005
  EXPECT_EQ(o.max_amp_fluctuation, 0.001);     // Max. amp. fluctuation = 0.001
  EXPECT_EQ(o.start_analyse_at_tau, 15.0);     // Start analyse at tau = 15
  EXPECT_EQ(o.skip_until_tau, 5.0);            // Skip until tau = 5
  EXPECT_EQ(o.n_skipped_amplitudes, 0);        // Nr. of skipped amp. = 0
  EXPECT_EQ(o.start_attempt1, 5);              // Start 1st attempt at = 5
  EXPECT_EQ(o.start_attempt2, 10);             // Start 2nd attempt at = 10
  EXPECT_EQ(o.start_attempt3, 15);             // Start 3rd attempt at = 15
  EXPECT_EQ(o.stop_analysis_at, 500);          // Stop analysis at = 500
  EXPECT_EQ(o.outlier_fraction, 0.5);
  EXPECT_NO_THROW(o.validate());
}

TEST(AnalysisOptions, ValidateNamesTheFieldOfEveryNonsenseValue) {
  using Case = taifun::test::Spoiled<Options>;
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"n_slopes", [](Options& o) { o.n_slopes = 0; }},
      {"n_slopes", [](Options& o) { o.n_slopes = -3; }},
      {"min_stable_amplitudes", [](Options& o) { o.min_stable_amplitudes = 1; }},
      {"max_allowed_deviation", [](Options& o) { o.max_allowed_deviation = -1e-4; }},
      {"max_allowed_deviation", [nan](Options& o) { o.max_allowed_deviation = nan; }},
      {"max_amp_fluctuation", [](Options& o) { o.max_amp_fluctuation = 0.0; }},
      {"max_amp_fluctuation", [](Options& o) { o.max_amp_fluctuation = 1.0; }},
      {"start_analyse_at_tau", [nan](Options& o) { o.start_analyse_at_tau = nan; }},
      {"skip_until_tau", [](Options& o) { o.skip_until_tau = INFINITY; }},
      {"n_skipped_amplitudes", [](Options& o) { o.n_skipped_amplitudes = -1; }},
      {"start_attempt1", [](Options& o) { o.start_attempt1 = 1; }},
      {"start_attempt2", [](Options& o) { o.start_attempt2 = 0; }},
      {"start_attempt3", [](Options& o) { o.start_attempt3 = -5; }},
      {"stop_analysis_at", [](Options& o) { o.stop_analysis_at = 99; }},
      {"majority_fraction", [](Options& o) { o.majority_fraction = 0.4; }},
      {"majority_fraction", [](Options& o) { o.majority_fraction = 1.0; }},
      {"min_significance", [](Options& o) { o.min_significance = -1.0; }},
      {"outlier_fraction", [](Options& o) { o.outlier_fraction = 1.0; }},
      {"outlier_fraction", [](Options& o) { o.outlier_fraction = -0.1; }},
  };
  taifun::test::expect_validate_names_each_field(cases);
  for (const auto& c : cases) {
    Options o;
    c.spoil(o);
    EXPECT_THROW(Analyzer{o}, Error) << c.field;  // the Analyzer validates too
  }
}

TEST(AnalysisOptions, BoundaryValuesAreAccepted) {
  Options o;
  o.n_slopes = 1;
  o.min_stable_amplitudes = 2;
  o.stop_analysis_at = 2;
  o.max_allowed_deviation = 0.0;
  o.outlier_fraction = 0.0;  // guard off
  o.majority_fraction = 0.5;
  o.min_significance = 0.0;
  o.start_attempt1 = o.start_attempt2 = o.start_attempt3 = 2;
  o.skip_until_tau = -1.0;
  EXPECT_NO_THROW(o.validate());
}

TEST(AnalysisOptions, ClassificationNames) {
  EXPECT_EQ(to_string(Classification::Damped), "damped");
  EXPECT_EQ(to_string(Classification::Sustained), "sustained");
  EXPECT_EQ(to_string(Classification::Excited), "excited");
  EXPECT_EQ(to_string(Classification::Undetermined), "undetermined");
}

TEST(AnalysisPush, RejectsNonIncreasingTimeAndNonFiniteValues) {
  Options o;
  Analyzer an(o);
  an.push(0.0, 0.1);
  an.push(0.5, 0.2);
  try {
    an.push(0.5, 0.3);
    ADD_FAILURE() << "expected an error for a repeated tau";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(std::string(e.what()).rfind("tau: ", 0), 0u) << e.what();
  }
  EXPECT_THROW(an.push(0.4, 0.3), Error);
  EXPECT_THROW(an.push(std::nan(""), 0.3), Error);
  try {
    an.push(1.0, INFINITY);
    ADD_FAILURE() << "expected an error for w = inf";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numeric);
  }
  EXPECT_EQ(an.n_samples(), 2u);
  const std::vector<double> t = {0.0, 1.0, 2.0}, w = {0.0, 1.0};
  EXPECT_THROW(taifun::analysis::analyze(t, w, o), Error);
}

TEST(AnalysisParabola, VertexOfAParabolaIsExactOnNonUniformPoints) {
  // w = 3 - 2 (t - 0.37)^2 sampled at uneven times around the top.
  auto f = [](double t) { return 3.0 - 2.0 * (t - 0.37) * (t - 0.37); };
  const double t0 = 0.1, t1 = 0.3, t2 = 0.75;
  const auto e = refine_parabola(t0, f(t0), t1, f(t1), t2, f(t2), true);
  constexpr double kTol = 1e-13;
  EXPECT_TRUE(near_rel(e.tau, 0.37, kTol));
  EXPECT_TRUE(near_rel(e.value, 3.0, kTol));
  EXPECT_TRUE(e.is_max);
  // A minimum asked for on a maximum: no refinement, the middle sample is returned.
  const auto m = refine_parabola(t0, f(t0), t1, f(t1), t2, f(t2), false);
  EXPECT_EQ(m.tau, t1);
  EXPECT_EQ(m.value, f(t1));
  // Minimum of w = (t - 2)^2 - 1.
  auto g = [](double t) { return (t - 2.0) * (t - 2.0) - 1.0; };
  const auto n = refine_parabola(1.5, g(1.5), 1.9, g(1.9), 2.6, g(2.6), false);
  EXPECT_TRUE(near_rel(n.tau, 2.0, kTol));
  EXPECT_TRUE(near_rel(n.value, -1.0, kTol));
}
