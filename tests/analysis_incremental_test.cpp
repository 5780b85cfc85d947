// Automatic solution analysis (thesis 4.4): the incremental Analyzer used during a run.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "test_util.hpp"

using taifun::analysis::analyze;
using taifun::analysis::Analyzer;
using taifun::analysis::Classification;
using taifun::analysis::Options;
using taifun::analysis::Result;
constexpr double kPi = std::numbers::pi;

namespace {

constexpr double kOmega = 2.0 * kPi * 1.3;

struct Series {
  std::vector<double> t, w;
};

Series sample(const std::function<double(double)>& f, double t_end, double dt, bool jitter) {
  Series s;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.6, 1.4);
  double tj = 0.0;
  for (std::size_t i = 0;; ++i) {
    const double t = jitter ? tj : static_cast<double>(i) * dt;
    if (t > t_end) break;
    s.t.push_back(t);
    s.w.push_back(f(t));
    tj += dt * u(gen);
  }
  return s;
}

// Bitwise comparison of two results, with a message naming the first difference.
::testing::AssertionResult same(const Result& a, const Result& b) {
  auto fail = [](const std::string& what) {
    return ::testing::AssertionFailure() << "results differ in " << what;
  };
  auto eq = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  if (a.classification != b.classification)
    return fail("classification: " + to_string(a.classification) + " vs " +
                to_string(b.classification));
  if (a.attempt != b.attempt) return fail("attempt");
  if (a.final != b.final) return fail("final");
  if (!eq(a.log_decrement, b.log_decrement)) return fail("log_decrement");
  if (!eq(a.growth_decrement, b.growth_decrement)) return fail("growth_decrement");
  if (!eq(a.amplitude, b.amplitude)) return fail("amplitude");
  if (!eq(a.frequency, b.frequency)) return fail("frequency");
  if (!eq(a.frequency_crossings, b.frequency_crossings)) return fail("frequency_crossings");
  if (a.n_stable != b.n_stable || a.n_rejected != b.n_rejected) return fail("counts");
  if (a.extrema.size() != b.extrema.size())
    return fail("number of extrema " + std::to_string(a.extrema.size()) + " vs " +
                std::to_string(b.extrema.size()));
  for (std::size_t k = 0; k < a.extrema.size(); ++k)
    if (a.extrema[k].tau != b.extrema[k].tau || a.extrema[k].value != b.extrema[k].value ||
        a.extrema[k].is_max != b.extrema[k].is_max || a.extrema[k].index != b.extrema[k].index)
      return fail("extremum " + std::to_string(k));
  if (a.amplitudes.size() != b.amplitudes.size()) return fail("number of amplitudes");
  for (std::size_t k = 0; k < a.amplitudes.size(); ++k)
    if (a.amplitudes[k].value != b.amplitudes[k].value)
      return fail("amplitude " + std::to_string(k));
  if (a.local_decrements != b.local_decrements) return fail("local decrements");
  if (a.reason != b.reason) return fail("reason: '" + a.reason + "' vs '" + b.reason + "'");
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(AnalysisIncremental, SameResultAsTheBatchCall) {
  struct Case {
    const char* name;
    std::function<double(double)> f;
    bool jitter;
  };
  const std::vector<Case> cases = {
      {"damped", [](double t) { return std::exp(-0.05 * t) * std::sin(kOmega * t); }, false},
      {"growing", [](double t) { return 1e-3 * std::exp(0.05 * t) * std::sin(kOmega * t); }, true},
      {"offset sine", [](double t) { return 0.7 + 0.3 * std::sin(kOmega * t); }, false},
      {"beating", [](double t) { return std::sin(kOmega * t) + 0.3 * std::sin(1.1 * kOmega * t); },
       true},
  };
  for (const auto& c : cases)
    for (bool slopes : {false, true}) {
      Options o;
      o.compare_slopes = slopes;
      const Series s = sample(c.f, 60.0, 0.002, c.jitter);
      const Result batch = analyze(s.t, s.w, o);
      Analyzer an(o);
      for (std::size_t i = 0; i < s.t.size(); ++i) {
        an.push(s.t[i], s.w[i]);
        if (i % 37 == 0) (void)an.check();  // checking must not disturb the analysis
      }
      EXPECT_TRUE(same(an.check(), batch)) << c.name << (slopes ? " (slopes)" : " (direct)");
      EXPECT_EQ(an.n_samples(), s.t.size());
      an.reset();
      EXPECT_EQ(an.n_samples(), 0u);
      EXPECT_EQ(an.check().reason, "no samples");
      for (std::size_t i = 0; i < s.t.size(); ++i) an.push(s.t[i], s.w[i]);
      EXPECT_TRUE(same(an.check(), batch)) << c.name << " after reset";
    }
}

TEST(AnalysisIncremental, DecidesEarlyForAClearlyGrowingSignal) {
  // Lambda = -0.063 per cycle, checked every 500 steps ("Analysis increment" = 500) of
  // dtau = 0.002, i.e. once per unit tau. The verdict may come at "Start analyse at tau" = 15
  // already; the run would go on to tau = 100 otherwise.
  const double dt = 0.002;
  auto f = [](double t) { return 1e-4 * std::exp(0.01 * kOmega * t) * std::sin(kOmega * t); };
  const Options o;
  Analyzer an(o);
  Result r;
  double t = 0.0;
  for (std::size_t i = 0; i <= 50000; ++i) {
    t = static_cast<double>(i) * dt;
    an.push(t, f(t));
    if (i % 500 == 0 && (r = an.check()).done()) break;
  }
  EXPECT_EQ(r.classification, Classification::Excited) << r.reason;
  EXPECT_EQ(r.attempt, 1) << r.reason;
  EXPECT_FALSE(r.final);
  constexpr double kLatestDecision = 16.0;
  EXPECT_LE(t, kLatestDecision) << "expected a decision by tau = " << kLatestDecision
                                << ", actual tau = " << t;
  EXPECT_GE(t, o.start_analyse_at_tau);
  EXPECT_GE(r.amplitudes.size(), static_cast<std::size_t>(o.start_attempt1));
  // The verdict at that moment is the batch verdict of the history so far.
  const Series s = sample(f, t + dt / 2, dt, false);
  EXPECT_TRUE(same(r, analyze(s.t, s.w, o)));
}

TEST(AnalysisIncremental, NoVerdictBeforeStartAnalyseAtTau) {
  Options o;
  Analyzer an(o);
  const double dt = 0.002;
  for (std::size_t i = 0; static_cast<double>(i) * dt < 14.9; ++i) {
    const double t = static_cast<double>(i) * dt;
    an.push(t, std::exp(0.1 * t) * std::sin(kOmega * t));
  }
  const Result r = an.check();
  EXPECT_EQ(r.classification, Classification::Undetermined);
  EXPECT_GT(r.amplitudes.size(), static_cast<std::size_t>(o.start_attempt1))
      << "enough amplitudes, only the time is missing";
  EXPECT_EQ(r.reason.rfind("waiting", 0), 0u) << r.reason;
}

TEST(AnalysisIncremental, VerdictIsFinalAfterStopAnalysisAt) {
  // 30 stable cycles, then growth: with "Stop analysis at" = 20 amplitudes the later growth
  // must not change the (sustained) verdict.
  Options o;
  o.skip_until_tau = 0.0;
  o.start_analyse_at_tau = 0.0;
  o.min_stable_amplitudes = 15;
  o.stop_analysis_at = 20;
  auto f = [](double t) {
    const double env = t < 25.0 ? 1.0 : std::exp(0.2 * (t - 25.0));
    return env * std::sin(kOmega * t);
  };
  Analyzer an(o);
  const double dt = 0.002;
  Result at_stop;
  for (std::size_t i = 0; static_cast<double>(i) * dt <= 40.0; ++i) {
    const double t = static_cast<double>(i) * dt;
    an.push(t, f(t));
    if (!at_stop.final) at_stop = an.check();
  }
  ASSERT_TRUE(at_stop.final);
  EXPECT_EQ(at_stop.classification, Classification::Sustained) << at_stop.reason;
  const Result later = an.check();
  EXPECT_EQ(later.classification, at_stop.classification);
  EXPECT_EQ(later.attempt, at_stop.attempt);
  EXPECT_EQ(later.log_decrement, at_stop.log_decrement);
  EXPECT_EQ(later.amplitude, at_stop.amplitude);
  EXPECT_EQ(later.frequency, at_stop.frequency);
  EXPECT_EQ(later.reason, at_stop.reason);
  EXPECT_EQ(later.amplitudes.size(), 20u);
  EXPECT_LE(later.extrema.size(), 42u) << "extrema beyond the analysed ones are not kept";
}
