#pragma once
// Motion classification of a panel-flutter time history: flat, buckled, limit
// cycle (lco), quasi-periodic, chaotic, diverged or undetermined, from the signal w(tau) at
// one plate point after the transient. Pure computation, no I/O. Methods, thresholds and why
// they are what they are: docs/analysis.md, "Motion classification".
//
//   1. diverged: a non-finite sample or |w| above divergence_bound anywhere in the record;
//   2. the window: the samples with tau >= skip_until_tau; too few samples or maxima there:
//      undetermined;
//   3. at rest (the motion in the last rest_part of the window is below rest_fraction of the
//      motion in the whole window) or damped by the oscillation analysis of thesis 4.4
//      (analysis.hpp): flat when the static deflection is below rest_fraction of max |w|,
//      buckled otherwise (static_deflection reported);
//   4. stationarity of the oscillation (halves of the window), else undetermined (transient);
//   5. Poincare section = the sequence of maxima (value, time to the next maximum) and of
//      minima: periodic with P maxima per period when both repeat after P maxima to
//      periodic_tolerance -> lco (amplitude, frequency, peaks_per_period);
//   6. otherwise the 0-1 test for chaos (Gottwald & Melbourne 2004, 2009: correlation
//      method, median over random c) on the sequence of maxima: K >= chaotic_k -> chaotic,
//      K <= regular_k -> quasi-periodic, in between undetermined.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"

namespace taifun::analysis {

enum class Motion { Flat, Buckled, Lco, QuasiPeriodic, Chaotic, Diverged, Undetermined };
// "flat", "buckled", "lco", "quasi-periodic", "chaotic", "diverged", "undetermined".
std::string to_string(Motion m);

struct MotionOptions {
  double skip_until_tau = 5.0;          // the transient: samples before are not classified
                                        // (taifun-analyze: the run's `Skip until tau`)
  double divergence_bound = 100.;       // |w/h| above this anywhere: diverged (the run's bound)
  int min_samples = 64;                 // fewer samples in the window: undetermined
  double rest_part = 0.1;               // last fraction of the window tested for rest
  double rest_fraction = 1e-2;          // at rest: range there <= this x range of the window;
                                        // flat: |static deflection| <= this x max |w| of the window
  double stationarity_tolerance = 0.1;  // relative change of the range of w between the
                                        // halves of the window still called stationary
  double periodic_tolerance = 1e-3;     // Poincare returns equal to this x range of w (values)
                                        // and x the period (return times)
  double min_samples_per_peak = 12;     // fewer samples between maxima: undetermined
  int max_peaks_per_period = 8;         // longest period tested, in maxima
  int min_periods = 3;                  // a period must repeat at least this often
  int min_returns = 300;                // maxima needed for the 0-1 test
  int n_c = 100;                        // random c values of the 0-1 test
  double chaotic_k = 0.7;               // median K at or above: chaotic
  double regular_k = 0.3;               // median K at or below: regular (quasi-periodic)
  std::uint64_t seed = 20091;           // of the c values (reproducible)
  Options damping{};  // the thesis 4.4 analysis used for "damped" (its skip time is replaced
                      // by skip_until_tau)

  // Throws taifun::Error(ErrorKind::Input, "<field>", "<rule>") for nonsense values.
  void validate() const;
};

struct MotionResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Motion motion = Motion::Undetermined;
  std::string reason;
  double from_tau = kNaN, to_tau = kNaN;  // the classified window
  std::size_t n_samples = 0;              // samples in the window
  std::size_t n_maxima = 0;               // maxima in the window (Poincare returns)
  double static_deflection = kNaN;        // flat, buckled: w/h of the state at rest
  double amplitude = kNaN;                // lco: half peak-to-peak of w over the window
  double max_deflection = kNaN;           // lco: max |w| over the window
  double mean = kNaN;                     // lco: (max + min) / 2 over the window
  double frequency = kNaN;                // lco: 1 / period, cycles per unit tau
  int peaks_per_period = 0;               // lco: maxima per period
  double k01 = kNaN;                      // median K of the 0-1 test (when computed)
  double diverged_at_tau = kNaN;          // diverged: first sample beyond the bound / non-finite
};

// tau strictly increasing (checked), w of the same size (checked: Error(Input)); w may hold
// non-finite values (diverged).
MotionResult classify_motion(std::span<const double> tau, std::span<const double> w,
                             const MotionOptions& options = {});

// The 0-1 test for chaos (Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009) 129-145,
// correlation method): median over n_c values c uniform in (pi/5, 4 pi/5) of the correlation
// of the modified mean-square displacement D_c(n), n = 1..N/10, with n. phi: the observable
// sequence (here the maxima). About 0 for regular, about 1 for chaotic dynamics. NaN when
// phi has fewer than 20 values.
double zero_one_test(std::span<const double> phi, int n_c, std::uint64_t seed);

}  // namespace taifun::analysis
