// Automatic solution analysis (thesis 4.4): synthetic signals with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/analysis.hpp"
#include "test_util.hpp"

using taifun::analysis::analyze;
using taifun::analysis::Analyzer;
using taifun::analysis::Classification;
using taifun::analysis::Options;
using taifun::analysis::Result;
using taifun::test::near_rel;
constexpr double kPi = std::numbers::pi;

namespace {

// Named tolerances.
constexpr double kDecrementTol = 1e-3;  // relative, measured vs exact log decrement
constexpr double kFrequencyTol = 1e-4;  // relative, frequency from the maxima
constexpr double kCrossingTol = 1e-3;   // relative, frequency from the mean-level crossings
constexpr double kAmplitudeTol = 1e-4;  // relative, sustained (LCO) amplitude

constexpr double kF = 1.3;  // cycles per unit tau
constexpr double kOmega = 2.0 * kPi * kF;

struct Series {
  std::vector<double> t, w;
};

Series sample(const std::function<double(double)>& f, double t_end, double dt) {
  Series s;
  for (std::size_t i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (t > t_end) break;
    s.t.push_back(t);
    s.w.push_back(f(t));
  }
  return s;
}

// Damped (zeta > 0) or growing (zeta < 0) sine: Lambda = zeta omega T = 2 pi zeta per cycle
// exactly, since w(t + T) = exp(-zeta omega T) w(t) with T = 2 pi / omega.
std::function<double(double)> decaying(double zeta, double a0 = 1.0, double offset = 0.0) {
  return
      [=](double t) { return offset + a0 * std::exp(-zeta * kOmega * t) * std::sin(kOmega * t); };
}
double exact_lambda(double zeta) { return zeta * kOmega / kF; }

Result run(const std::function<double(double)>& f, double t_end, double dt, const Options& o) {
  const Series s = sample(f, t_end, dt);
  return analyze(s.t, s.w, o);
}

void expect_decrements(const Result& r, double lambda, double tol) {
  EXPECT_TRUE(near_rel(r.log_decrement, lambda, tol)) << "global decrement";
  ASSERT_FALSE(r.local_decrements.empty());
  for (std::size_t k = 0; k < r.local_decrements.size(); ++k)
    EXPECT_TRUE(near_rel(r.local_decrements[k], lambda, tol)) << "local decrement " << k;
}

}  // namespace

class BothMethods : public ::testing::TestWithParam<bool> {
 protected:
  Options opt() const {
    Options o;
    o.compare_slopes = GetParam();
    return o;
  }
};
INSTANTIATE_TEST_SUITE_P(Analysis, BothMethods, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "slopes" : "direct"; });

TEST_P(BothMethods, DampedSineGivesItsLogDecrement) {
  const double zeta = 0.01;
  const Result r = run(decaying(zeta), 30.0, 0.002, opt());
  EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
  EXPECT_EQ(r.attempt, 1) << r.reason;
  expect_decrements(r, exact_lambda(zeta), kDecrementTol);
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
  EXPECT_TRUE(near_rel(r.frequency_crossings, kF, kCrossingTol));
  // ~ (30 - 5) tau * 1.3 cycles/tau after "Skip until tau" = 5.
  EXPECT_GE(r.amplitudes.size(), 31u);
  EXPECT_LE(r.amplitudes.size(), 33u);
  for (const auto& e : r.extrema) EXPECT_GE(e.tau, opt().skip_until_tau);
}

TEST_P(BothMethods, GrowingSineIsExcited) {
  const double zeta = -0.004;
  const Result r = run(decaying(zeta, 1e-4), 30.0, 0.002, opt());
  EXPECT_EQ(r.classification, Classification::Excited) << r.reason;
  EXPECT_EQ(r.attempt, 1) << r.reason;
  expect_decrements(r, exact_lambda(zeta), kDecrementTol);
  EXPECT_LT(r.log_decrement, 0.0);
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
}

TEST_P(BothMethods, ConstantAmplitudeSineIsSustained) {
  const double amp = 0.37;
  const Result r =
      run([=](double t) { return amp * std::sin(kOmega * t + 0.4); }, 90.0, 0.002, opt());
  EXPECT_EQ(r.classification, Classification::Sustained) << r.reason;
  EXPECT_EQ(r.attempt, 1) << r.reason;
  EXPECT_TRUE(near_rel(r.amplitude, amp, kAmplitudeTol));
  EXPECT_GE(r.n_stable, 100u);
  EXPECT_LT(std::abs(r.log_decrement), opt().max_allowed_deviation);
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
  EXPECT_TRUE(near_rel(r.frequency_crossings, kF, kCrossingTol));
}

TEST_P(BothMethods, SustainedNeedsMinStableAmplitudes) {
  // 40 cycles of a constant sine: the decrements are zero, but 100 stable amplitudes are
  // required ("Min. stable amplitudes"), so no verdict yet.
  const Result r = run([](double t) { return 0.5 * std::sin(kOmega * t); }, 36.0, 0.002, opt());
  EXPECT_EQ(r.classification, Classification::Undetermined) << r.reason;
  EXPECT_EQ(r.attempt, 0);
  EXPECT_LT(r.amplitudes.size(), 100u);
  EXPECT_NE(r.reason.find("stable"), std::string::npos) << r.reason;
  Options o = opt();
  o.min_stable_amplitudes = 20;
  const Result s = run([](double t) { return 0.5 * std::sin(kOmega * t); }, 36.0, 0.002, o);
  EXPECT_EQ(s.classification, Classification::Sustained) << s.reason;
}

TEST_P(BothMethods, StaticDeflectionDoesNotBiasTheDecrement) {
  const double zeta = 0.01;
  const Result r = run(decaying(zeta, 0.2, 1.5), 30.0, 0.002, opt());
  EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
  expect_decrements(r, exact_lambda(zeta), kDecrementTol);
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
  EXPECT_TRUE(near_rel(r.frequency_crossings, kF, kCrossingTol));
}

TEST(AnalysisDirect, AboutZeroFindsNothingWhenTheSignalNeverCrossesZero) {
  // The thesis' x-axis variant (about_mean = false) cannot see a deflected oscillation.
  Options o;
  o.about_mean = false;
  const Result r = run(decaying(0.01, 0.2, 1.5), 30.0, 0.002, o);
  EXPECT_EQ(r.extrema.size(), 0u);
  EXPECT_EQ(r.classification, Classification::Undetermined);
  o.about_mean = true;
  EXPECT_GT(run(decaying(0.01, 0.2, 1.5), 30.0, 0.002, o).extrema.size(), 60u);
}

TEST_P(BothMethods, NonUniformSampling) {
  const double zeta = 0.01;
  std::mt19937 gen(20240611);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  Series s;
  for (double t = 0.0; t <= 30.0; t += 0.002 * u(gen)) {
    s.t.push_back(t);
    s.w.push_back(decaying(zeta)(t));
  }
  const Result r = analyze(s.t, s.w, opt());
  EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
  expect_decrements(r, exact_lambda(zeta), kDecrementTol);
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
}

TEST_P(BothMethods, FrequencyOfANonRoundValue) {
  const double f = 3.71;
  Options o = opt();
  const Result r = run([=](double t) { return std::sin(2 * kPi * f * t + 1.0); }, 40.0, 0.001, o);
  EXPECT_TRUE(near_rel(r.frequency, f, kFrequencyTol));
  EXPECT_TRUE(near_rel(r.frequency_crossings, f, kCrossingTol));
}

TEST(AnalysisRefinement, CoarseSamplingIsRescuedByTheParabola) {
  // 12.37 samples per period (incommensurate, so every extremum falls elsewhere between
  // samples). The raw samples miss the peaks by up to 1 - cos(pi / 12.37) = 3.1 %; the
  // parabola through the three samples around each peak must be 15 times better (its error
  // is about h^4 / 40 with h = 2 pi / 12.37), and the decrement must stay within 1e-3.
  const double zeta = 0.01, sigma = zeta * kOmega;
  const double dt = 1.0 / (12.37 * kF);
  Options o;
  o.n_slopes = 2;  // a half-period has only ~6 samples
  for (bool slopes : {false, true}) {
    o.compare_slopes = slopes;
    const Result r = run(decaying(zeta), 30.0, dt, o);
    ASSERT_GE(r.extrema.size(), 60u);
    const double t0 = std::atan(kOmega / sigma) / kOmega;  // first maximum
    double worst_refined = 0.0, worst_raw = 0.0;
    for (const auto& e : r.extrema) {
      const double k = std::round((e.tau - t0) / (0.5 / kF));
      const double te = t0 + k * 0.5 / kF;
      const double exact = decaying(zeta)(te);
      const double raw = decaying(zeta)(static_cast<double>(e.index) * dt);
      worst_refined = std::max(worst_refined, std::abs(e.value / exact - 1.0));
      worst_raw = std::max(worst_raw, std::abs(raw / exact - 1.0));
      EXPECT_EQ(e.is_max, exact > 0.0);
    }
    constexpr double kRefinedTol = 2e-3;  // 15 x better than the worst raw sample
    EXPECT_GT(worst_raw, 0.02) << "the test must sample coarsely";
    EXPECT_LT(worst_refined, kRefinedTol) << "expected < " << kRefinedTol << ", actual "
                                          << worst_refined << " (raw " << worst_raw << ")";
    EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
    EXPECT_TRUE(near_rel(r.log_decrement, exact_lambda(zeta), kDecrementTol));
    EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
  }
}

TEST(AnalysisOutliers, DirectMethodGuardDropsSpikesAtTheCrossings) {
  // Every third cycle, one sample right after the down-crossing is replaced by +0.2 (a
  // numerical outlier crossing back over the axis): two spurious half-waves of magnitude
  // <= 0.2, below outlier_fraction = 0.5 of the last kept extremum (~0.4).
  const double amp = 0.4, dt = 0.002;
  Series clean = sample([=](double t) { return amp * std::sin(kOmega * t); }, 40.0, dt);
  Series spiky = clean;
  std::size_t n_spikes = 0;
  for (std::size_t i = 1; i < spiky.w.size(); ++i) {
    const double phase = std::fmod(kF * spiky.t[i], 3.0);  // cycles, modulo 3
    if (clean.w[i - 1] >= 0.0 && clean.w[i] < 0.0 && phase < 1.0 && spiky.t[i] > 6.0 &&
        i + 2 < spiky.w.size()) {
      spiky.w[i + 2] = 0.2;
      ++n_spikes;
    }
  }
  ASSERT_GE(n_spikes, 10u);
  Options o;
  const Result rc = analyze(clean.t, clean.w, o);
  const Result rs = analyze(spiky.t, spiky.w, o);
  EXPECT_EQ(rs.extrema.size(), rc.extrema.size())
      << "expected the clean count " << rc.extrema.size() << ", actual " << rs.extrema.size();
  EXPECT_GE(rs.n_rejected, 2 * n_spikes);
  EXPECT_EQ(rc.n_rejected, 0u);
  ASSERT_EQ(rs.amplitudes.size(), rc.amplitudes.size());
  for (std::size_t k = 0; k < rs.amplitudes.size(); ++k)
    EXPECT_TRUE(near_rel(rs.amplitudes[k].value, rc.amplitudes[k].value, 1e-12)) << k;
  // Without the guard the spikes become extrema (this is what the guard is for).
  o.outlier_fraction = 0.0;
  const Result rn = analyze(spiky.t, spiky.w, o);
  EXPECT_GT(rn.extrema.size(), rc.extrema.size());
}

TEST(AnalysisOutliers, SlopeMethodNeedsAgreeingSlopesOnBothSides) {
  // Single-sample spikes of 0.3 on the rising flank (phase 0): a sign change of the slope
  // with one slope on either side, rejected by "No. of values to comp." = 5.
  const double amp = 0.4, dt = 0.002;
  Series clean = sample([=](double t) { return amp * std::sin(kOmega * t); }, 40.0, dt);
  Series spiky = clean;
  std::size_t n_spikes = 0;
  for (std::size_t i = 1; i + 1 < spiky.w.size(); ++i)
    if (clean.w[i - 1] < 0.0 && clean.w[i] >= 0.0 && spiky.t[i] > 6.0) {
      spiky.w[i] = 0.3;
      ++n_spikes;
    }
  ASSERT_GE(n_spikes, 30u);
  Options o;
  o.compare_slopes = true;
  const Result rc = analyze(clean.t, clean.w, o);
  const Result rs = analyze(spiky.t, spiky.w, o);
  EXPECT_EQ(rs.extrema.size(), rc.extrema.size())
      << "expected the clean count " << rc.extrema.size() << ", actual " << rs.extrema.size();
  EXPECT_EQ(rs.classification, rc.classification);
  o.n_slopes = 1;
  const Result r1 = analyze(spiky.t, spiky.w, o);
  EXPECT_GT(r1.extrema.size(), rc.extrema.size());
}

TEST(AnalysisBeating, StationaryEnvelopeIsNeverCalledDampedOrExcited) {
  // w = sin(omega t) + 0.3 sin(1.1 omega t + phi): the envelope swings between 0.7 and 1.3
  // with a beat period of 10 cycles, without any trend. Documented limit: attempts 1 and 2
  // see a trend in any window shorter than about 1.5 beat periods, so the attempts start
  // at 30 / 60 / 90 amplitudes here (with the defaults 5 / 10 / 15 they would answer
  // "damped" or "excited" after half a beat). Every check of an incremental run must be
  // undetermined; the band max_amp_fluctuation is never met, so it stays undetermined.
  for (bool slopes : {false, true})
    for (double phi : {0.0, 1.0, 2.0}) {
      Options o;
      o.compare_slopes = slopes;
      o.start_attempt1 = 30;
      o.start_attempt2 = 60;
      o.start_attempt3 = 90;
      o.stop_analysis_at = 250;
      Analyzer an(o);
      const double dt = 0.002;
      Result r;
      for (std::size_t i = 0;; ++i) {
        const double t = static_cast<double>(i) * dt;
        an.push(t, std::sin(kOmega * t) + 0.3 * std::sin(1.1 * kOmega * t + phi));
        if (i % 100 != 0) continue;
        r = an.check();
        ASSERT_EQ(r.classification, Classification::Undetermined)
            << "slopes " << slopes << " phi " << phi << " tau " << t << ": " << r.reason;
        if (r.done()) break;
      }
      EXPECT_TRUE(r.final) << r.reason;
      EXPECT_EQ(r.amplitudes.size(), 250u);
    }
}

TEST(AnalysisBeating, TrendUnderABeatIsStillFound) {
  // The same beat on a damped carrier (Lambda = 0.0628 per cycle) and on a growing one.
  Options o;
  o.start_attempt1 = 30;
  o.start_attempt2 = 60;
  o.start_attempt3 = 90;
  for (double zeta : {0.01, -0.01}) {
    auto f = [=](double t) {
      return std::exp(-zeta * kOmega * t) *
             (std::sin(kOmega * t) + 0.3 * std::sin(1.1 * kOmega * t));
    };
    const Result r = run(f, 120.0, 0.002, o);
    EXPECT_EQ(r.classification, zeta > 0 ? Classification::Damped : Classification::Excited)
        << r.reason;
    EXPECT_TRUE(near_rel(r.log_decrement, exact_lambda(zeta), 0.05));
  }
}

TEST(AnalysisSkip, SkipOptionsAreHonoured) {
  const auto f = decaying(0.005);
  const Series s = sample(f, 40.0, 0.002);
  Options o;
  o.skip_until_tau = 0.0;
  o.start_analyse_at_tau = 0.0;
  const Result r0 = analyze(s.t, s.w, o);

  // Skip until tau: no extremum before it, the same extrema after it.
  o.skip_until_tau = 10.0;
  const Result r1 = analyze(s.t, s.w, o);
  ASSERT_FALSE(r1.extrema.empty());
  EXPECT_GE(r1.extrema.front().tau, 10.0);
  EXPECT_GE(s.t[r1.extrema.front().index], 10.0);
  std::size_t first = 0;
  while (r0.extrema[first].tau < 10.0) ++first;
  EXPECT_NEAR(r1.extrema.front().tau, r0.extrema[first].tau, 1e-12);
  EXPECT_EQ(r1.extrema.front().index, r0.extrema[first].index);

  // Nr. of skipped amp.: the first three amplitudes are not analysed.
  o.skip_until_tau = 0.0;
  o.n_skipped_amplitudes = 3;
  const Result r2 = analyze(s.t, s.w, o);
  ASSERT_EQ(r2.amplitudes.size() + 3, r0.amplitudes.size());
  EXPECT_EQ(r2.amplitudes.front().value, r0.amplitudes[3].value);
  EXPECT_EQ(r2.local_decrements.size() + 3, r0.local_decrements.size());

  // Start analyse at tau: no verdict before it.
  o.n_skipped_amplitudes = 0;
  o.start_analyse_at_tau = 41.0;
  const Result r3 = analyze(s.t, s.w, o);
  EXPECT_EQ(r3.classification, Classification::Undetermined);
  EXPECT_EQ(r3.reason.rfind("waiting", 0), 0u) << r3.reason;
  EXPECT_EQ(r3.amplitudes.size(), r0.amplitudes.size());  // everything else is there
  EXPECT_EQ(r0.classification, Classification::Damped) << r0.reason;

  // Start 1st attempt at: with 1000 required, attempt 2 decides.
  o.start_analyse_at_tau = 0.0;
  o.start_attempt1 = 1000;
  const Result r4 = analyze(s.t, s.w, o);
  EXPECT_EQ(r4.classification, Classification::Damped) << r4.reason;
  EXPECT_EQ(r4.attempt, 2) << r4.reason;
  o.start_attempt2 = 1000;
  const Result r5 = analyze(s.t, s.w, o);
  EXPECT_EQ(r5.attempt, 3) << r5.reason;
  o.start_attempt3 = 1000;
  const Result r6 = analyze(s.t, s.w, o);
  EXPECT_EQ(r6.classification, Classification::Undetermined) << r6.reason;

  // Stop analysis at: at most that many amplitudes, and the verdict is final.
  o = Options{};
  o.skip_until_tau = 0.0;
  o.start_analyse_at_tau = 0.0;
  o.min_stable_amplitudes = 5;
  o.stop_analysis_at = 8;
  const Result r7 = analyze(s.t, s.w, o);
  EXPECT_EQ(r7.amplitudes.size(), 8u);
  EXPECT_TRUE(r7.final);
  EXPECT_TRUE(r7.done());
  EXPECT_EQ(r7.amplitudes.back().value, r0.amplitudes[7].value);
}

TEST(AnalysisLco, GrowthIntoALimitCycle) {
  // Landau envelope a' = sigma a (1 - a^2 / A^2): exponential growth from 1e-3 that
  // saturates at the LCO amplitude A = 0.8 (the typical nonlinear flutter history).
  const double A = 0.8, a0 = 1e-3, sigma = 0.3;
  auto f = [=](double t) {
    const double env = A / std::sqrt(1.0 + (A * A / (a0 * a0) - 1.0) * std::exp(-2 * sigma * t));
    return env * std::sin(kOmega * t);
  };
  const Series s = sample(f, 150.0, 0.002);
  // A run checked every 500 steps ("Analysis increment") with the defaults sees the growth
  // first and stops early: excited.
  {
    Analyzer an{Options{}};
    Result g;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      an.push(s.t[i], s.w[i]);
      if (i % 500 == 0 && (g = an.check()).done()) break;
    }
    EXPECT_EQ(g.classification, Classification::Excited) << g.reason;
    EXPECT_LT(an.n_samples(), 10000u) << "decided at tau = " << s.t[an.n_samples() - 1];
  }
  // Analysed after the transient, the limit cycle and its amplitude.
  Options o;
  o.skip_until_tau = 60.0;
  const Result r = analyze(s.t, s.w, o);
  EXPECT_EQ(r.classification, Classification::Sustained) << r.reason;
  EXPECT_TRUE(near_rel(r.amplitude, A, kAmplitudeTol));
  EXPECT_TRUE(near_rel(r.frequency, kF, kFrequencyTol));
}

TEST_P(BothMethods, ASignalStartingAtAPeakHasNoExtremumAtItsFirstSample) {
  // w = cos: the first sample is the largest of the first (cut) half-wave, but it is no
  // extremum; the first extremum is the minimum half a period later.
  Options o = opt();
  o.skip_until_tau = 0.0;
  o.start_analyse_at_tau = 0.0;
  const Result r =
      run([](double t) { return std::exp(-0.05 * t) * std::cos(kOmega * t); }, 20.0, 0.002, o);
  ASSERT_FALSE(r.extrema.empty());
  EXPECT_FALSE(r.extrema.front().is_max);
  EXPECT_NEAR(r.extrema.front().tau, 0.5 / kF, 0.01);
  EXPECT_GT(r.extrema.front().index, 0u);
  EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
}

TEST(AnalysisBeating, SweepOfBeatsWithAttemptsStartingAfterOneBeatPeriod) {
  // Stationary beats of 3 to 50 cycles, depths 0.1 and 0.3, six phases; all attempts start
  // after 1.2 beat periods (at least the default 5). Checked every 100 steps up to 150
  // amplitudes, none may be called damped or excited. (Below one beat period no analysis
  // can tell a beat from a trend; that is what the start attempts are for.)
  struct Beat {
    double ratio;
    int start;
  };
  for (const Beat b : {Beat{4.0 / 3.0, 5}, Beat{1.1, 12}, Beat{1.05, 24}, Beat{1.02, 60}})
    for (double depth : {0.1, 0.3})
      for (int phase = 0; phase < 6; ++phase) {
        Options o;
        o.skip_until_tau = 0.0;
        o.start_analyse_at_tau = 0.0;
        o.start_attempt1 = o.start_attempt2 = o.start_attempt3 = b.start;
        o.stop_analysis_at = 150;
        Analyzer an(o);
        const double dt = 0.004;
        for (std::size_t i = 0;; ++i) {
          const double t = static_cast<double>(i) * dt;
          an.push(t, std::sin(kOmega * t) + depth * std::sin(b.ratio * kOmega * t + phase));
          if (i % 100 != 0) continue;
          const Result r = an.check();
          ASSERT_EQ(r.classification, Classification::Undetermined)
              << "ratio " << b.ratio << " depth " << depth << " phase " << phase << " at "
              << r.amplitudes.size() << " amplitudes: " << r.reason;
          if (r.done()) break;
        }
      }
}

TEST(AnalysisNoise, NoisyDampedSineIsStillDamped) {
  // Lambda = 0.0628 per cycle with Gaussian noise of 0.1 % of the initial amplitude (1 % of
  // the final one). Picking the largest noisy sample biases each amplitude up by about one
  // noise deviation, more so for the small late amplitudes, hence the 3 % tolerance.
  // The slope method needs the slope to beat the noise from sample to sample, so it gets
  // every fifth sample (77 per period) and n_slopes = 3.
  const double zeta = 0.01;
  for (bool slopes : {false, true}) {
    std::mt19937 gen(42);
    std::normal_distribution<double> noise(0.0, 1e-3);
    Series s = sample(decaying(zeta), 40.0, slopes ? 0.01 : 0.002);
    for (double& w : s.w) w += noise(gen);
    Options o;
    o.compare_slopes = slopes;
    o.n_slopes = 3;
    const Result r = analyze(s.t, s.w, o);
    EXPECT_EQ(r.classification, Classification::Damped) << r.reason;
    EXPECT_TRUE(near_rel(r.log_decrement, exact_lambda(zeta), 0.03)) << r.reason;
  }
}

TEST(AnalysisNoise, NoisyLimitCycleIsSustained) {
  // Constant amplitude 1 with Gaussian noise of 3e-4: local decrements scatter by ~5e-4,
  // some beyond max_allowed_deviation, but the amplitudes stay in the 1e-3 band.
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, 3e-4);
  Series s = sample([](double t) { return std::sin(kOmega * t); }, 100.0, 0.002);
  for (double& w : s.w) w += noise(gen);
  const Result r = analyze(s.t, s.w, Options{});
  EXPECT_EQ(r.classification, Classification::Sustained) << r.reason;
  EXPECT_GE(r.attempt, 2) << "the noise should defeat attempt 1: " << r.reason;
  EXPECT_TRUE(near_rel(r.amplitude, 1.0, 1e-3));
}

TEST(AnalysisOutliers, SlopeMethodRidesOverWigglesNearThePeaks) {
  // A small fast ripple (0.2 % at 40 times the frequency) makes the slope change sign a few
  // times around every peak, in runs shorter than n_slopes = 8. Each peak must still be found
  // once: same extrema count as the clean signal and the decrement of the carrier.
  const double zeta = 0.01;
  auto clean = decaying(zeta);
  auto rippled = [&](double t) { return clean(t) + 0.002 * std::sin(40.0 * kOmega * t); };
  Options o;
  o.compare_slopes = true;
  o.n_slopes = 8;
  const Result rc = run(clean, 30.0, 0.002, o);
  const Result rr = run(rippled, 30.0, 0.002, o);
  EXPECT_EQ(rr.extrema.size(), rc.extrema.size())
      << "expected the clean count " << rc.extrema.size() << ", actual " << rr.extrema.size();
  EXPECT_EQ(rr.classification, Classification::Damped) << rr.reason;
  EXPECT_TRUE(near_rel(rr.log_decrement, exact_lambda(zeta), 0.02));
  EXPECT_TRUE(near_rel(rr.frequency, kF, 1e-3));
}
