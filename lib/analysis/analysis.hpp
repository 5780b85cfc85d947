#pragma once
// Automatic analysis of a panel-flutter time history (thesis 4.4, Fig. 4.4/4.5, eq. 4.4 and
// the "Solution analysis" section of appendix D). Pure computation, no I/O.
//
// Input: samples (tau_i, w_i) of w/h at one plate point, tau strictly increasing (uniform or
// not). Output: the extrema (Fig. 4.5 a or b), the amplitude series, the local logarithmic
// decrements Lambda_k = ln(a_k / a_{k+1}) (eq. 4.4, positive = damped), and a verdict
// damped / sustained / excited found by the three attempts of 4.4. See docs/analysis.md for
// the algorithm and every choice made.
//
// Two entry points giving identical results for identical data:
//   * `analyze(tau, w, options)`: batch call on a whole history;
//   * `Analyzer`: incremental; `push` every accepted step, `check` whenever wanted (e.g. every
//     `Analysis increment` steps). `push` is O(1) amortised and keeps no history, only the
//     extrema found so far (and, for the slope method, the samples since the last turning
//     point); `check` is O(number of extrema), never a re-scan of the history.
#include <cstddef>
#include <deque>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace taifun::analysis {

// Every "Solution analysis" parameter of appendix D that concerns the analysis itself
// (`Analyse solution`, `Analyse sol. at point` and `Analysis increment` belong to the caller),
// with the defaults of the example file, plus four additions (outlier_fraction,
// majority_fraction, min_significance, about_mean) documented in docs/analysis.md.
struct Options {
  bool compare_slopes = false;           // Compare slopes: true = Fig. 4.5 a, false = 4.5 b
  int n_slopes = 5;                      // No. of values to comp.: slopes agreeing on each side
  int min_stable_amplitudes = 100;       // Min. stable amplitudes: needed to declare sustained
  double max_allowed_deviation = 5e-4;   // Max. allowed deviation: |Lambda| <= this is "zero"
  double max_amp_fluctuation = 1e-3;     // Max. amp. fluctuation: relative band of stable amps
  double start_analyse_at_tau = 15.0;    // Start analyse at tau: no verdict before this tau
  double skip_until_tau = 5.0;           // Skip until tau: samples before are ignored
  int n_skipped_amplitudes = 0;          // Nr. of skipped amp.: first amplitudes excluded
  int start_attempt1 = 5;                // Start 1st attempt at: min. amplitudes, attempt 1
  int start_attempt2 = 10;               // Start 2nd attempt at: min. amplitudes, attempt 2
  int start_attempt3 = 15;               // Start 3rd attempt at: min. amplitudes, attempt 3
  int stop_analysis_at = 500;            // Stop analysis at: amplitudes after which it is final
  double outlier_fraction = 0.5;         // direct method: keep an extremum only if its
                                         // magnitude > this fraction of the previous kept one
                                         // (0 disables the guard)
  double majority_fraction = 2.0 / 3.0;  // attempt 2: a class decides when more than this
                                         // fraction of the local decrements belong to it
  double min_significance = 2.0;         // attempts 2, 3: the global decrement counts as a
                                         // trend only if |Lambda| > this many standard
                                         // errors of the fit as well (0 disables)
  bool about_mean = true;                // direct method: half-waves about the running mean
                                         // level (true) or about w = 0 (false, as the thesis)

  // Throws taifun::Error(ErrorKind::Input, "<field>", "<rule>") for nonsense values.
  void validate() const;
};

enum class Classification { Damped, Sustained, Excited, Undetermined };
// "damped", "sustained", "excited", "undetermined".
std::string to_string(Classification c);

struct Extremum {
  double tau = 0.0;       // time of the extremum (parabolic refinement)
  double value = 0.0;     // w at the extremum (parabolic refinement)
  bool is_max = false;    // maximum (true) or minimum (false)
  std::size_t index = 0;  // index of the extreme sample in the pushed sequence (0-based,
                          // counting skipped samples too)
};

// One amplitude per cycle: half the peak-to-peak of extrema[first] and extrema[first + 1].
struct Amplitude {
  double tau = 0.0;       // mean time of the two extrema
  double value = 0.0;     // |extrema[first].value - extrema[first + 1].value| / 2
  std::size_t first = 0;  // index into Result::extrema
};

struct Result {
  Classification classification = Classification::Undetermined;
  int attempt = 0;     // attempt (1..3) that decided; 0 = none
  bool final = false;  // stop_analysis_at amplitudes reached: the verdict will not change
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double log_decrement = kNaN;           // global decrement per cycle (least squares of ln a_k over
                                         // k, negated), positive = damped
  double log_decrement_se = kNaN;        // standard error of log_decrement (fit residuals)
  double growth_decrement = kNaN;        // per-cycle decrement from the means of the first and the
                                         // second half of the amplitudes (attempt 3)
  double amplitude = kNaN;               // sustained: mean of the trailing stable amplitudes (LCO
                                         // amplitude); otherwise the last amplitude
  double frequency = kNaN;               // cycles per unit tau, from the mean period of maxima
  double frequency_crossings = kNaN;     // cross-check from the mean-level crossings
  std::size_t n_stable = 0;              // trailing amplitudes within max_amp_fluctuation
  std::size_t n_rejected = 0;            // extrema discarded (outlier guard, same-type merge)
  std::vector<Extremum> extrema;         // alternating max/min, after skip_until_tau
  std::vector<Amplitude> amplitudes;     // analysed amplitudes (after n_skipped_amplitudes,
                                         // at most stop_analysis_at)
  std::vector<double> local_decrements;  // ln(a_k / a_{k+1}), size amplitudes.size() - 1
  std::string reason;                    // short human-readable explanation
  // The history diverged (analyze_finite: a non-finite w, or the caller knows the run ended
  // diverged): only the samples before diverged_at_tau were analysed.
  bool diverged = false;
  double diverged_at_tau = kNaN;  // time of the first non-finite sample (NaN: all finite)

  bool decided() const { return classification != Classification::Undetermined; }
  // The caller may stop the run: the state is identified or the analysis gave up.
  bool done() const { return decided() || final; }
};

// Vertex of the parabola through three points (t0 < t1 < t2, uniform or not). When the
// parabola has no interior extremum of the type asked for (is_max: curvature < 0), or the
// vertex lies outside [t0, t2], returns the middle sample unchanged.
Extremum refine_parabola(double t0, double w0, double t1, double w1, double t2, double w2,
                         bool is_max);

class Analyzer {
 public:
  explicit Analyzer(const Options& options = {});  // validates the options

  // Adds one sample. Throws Error(Input, "tau", ...) unless tau is finite and strictly
  // increasing, Error(Numeric, "w", ...) if w is not finite.
  void push(double tau, double w);
  // Current result (classification Undetermined until enough data).
  Result check() const;

  const Options& options() const { return opt_; }
  std::size_t n_samples() const { return n_pushed_; }
  void reset();

 private:
  struct Sample {
    double tau = 0.0;
    double w = 0.0;
    std::size_t index = 0;
  };
  void analyse_sample(const Sample& s);
  void slope_step(const Sample& s);
  void direct_step(const Sample& s, double d, int side);
  void finish_half_wave(const Sample& s, double cross_tau);
  void keep(const Extremum& e, double magnitude, const Sample& current);
  void note_crossing(double tau, int direction);
  double reference() const;
  std::size_t extrema_cap() const;

  Options opt_;
  std::size_t n_pushed_ = 0;
  double last_tau_ = -std::numeric_limits<double>::infinity();
  // analysed samples (tau >= skip_until_tau)
  std::size_t n_analysed_ = 0;
  std::size_t first_index_ = 0;
  Sample prev_{};
  double prev_res_ = 0.0;  // w - reference of the previous sample
  // reference level: time-weighted running mean until a max and a min exist, then their
  // midpoint
  double mean_integral_ = 0.0, mean_t0_ = 0.0, mean_ = 0.0;
  bool have_mid_ = false;
  double mid_ = 0.0;
  bool have_max_ = false, have_min_ = false;
  double last_max_ = 0.0, last_min_ = 0.0;
  // kept extrema
  std::vector<Extremum> extrema_;
  std::size_t n_rejected_ = 0;
  bool have_kept_mag_ = false;
  double last_kept_mag_ = 0.0;
  // mean-level crossings (frequency cross-check)
  std::vector<double> crossings_;
  int prev_side_ = 0;  // side of the previous sample w.r.t. the reference
  double last_cross_tau_[2] = {-std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};  // [down, up]
  int armed_ = 0;             // slope method: direction of the crossing awaited
  double armed_after_ = 0.0;  // ... after this time
  // direct method: current half-wave
  int hw_sign_ = 0;
  Sample hw_prev_{}, hw_best_{}, hw_next_{};
  bool hw_has_next_ = false;
  // slope method: runs of equal slope sign
  // slope method: trend of the slopes, run of equal signs, extreme sample of the trend and
  // the samples after it (at most one half-wave, capped at kMaxTail)
  static constexpr std::size_t kMaxTail = std::size_t{1} << 18;
  int trend_ = 0, run_sign_ = 0, run_len_ = 0;
  bool have_ext_ = false, ext_has_prev_ = false;
  Sample ext_{}, ext_prev_{};
  std::deque<Sample> tail_;
};

// Batch analysis of a whole history: equivalent to pushing every sample into an Analyzer and
// calling check() once. Throws Error(Input, "w", ...) if the sizes differ.
Result analyze(std::span<const double> tau, std::span<const double> w, const Options& options = {});

// Batch analysis of a history that may end in a divergence (a run that diverged to NaN or
// infinity keeps the non-finite states it reached): the samples before the first non-finite w
// are analysed as by analyze(), and Result::diverged / diverged_at_tau report the cut (the
// reason says so). A non-finite or non-increasing tau is still an error (Error(Input)).
Result analyze_finite(std::span<const double> tau, std::span<const double> w,
                      const Options& options = {});

// The one-line report of a result, the same in every tool, study and log:
// "damped (attempt 2), log decrement 0.0123, amplitude 0.456, frequency 1.23" (", diverged"
// after the classification when r.diverged or `run_diverged`); the reason is not included.
std::string brief(const Result& r, bool run_diverged = false);

}  // namespace taifun::analysis
