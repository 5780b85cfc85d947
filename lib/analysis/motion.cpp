// Motion classification. See motion.hpp and docs/analysis.md.
#include "analysis/motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/error.hpp"

namespace taifun::analysis {

namespace {

[[noreturn]] void bad(const char* field, const std::string& rule) {
  throw Error(ErrorKind::Input, field, rule);
}

struct Peak {
  double tau = 0.0;
  double value = 0.0;
};

// Local maxima (is_max) or minima of the samples [i0, n), refined by the parabola through the
// extreme sample and its neighbours (analysis.hpp). A plateau counts once, at its first sample.
std::vector<Peak> peaks(std::span<const double> tau, std::span<const double> w, std::size_t i0,
                        bool is_max) {
  std::vector<Peak> out;
  const double s = is_max ? 1.0 : -1.0;
  for (std::size_t i = i0 + 1; i + 1 < w.size(); ++i) {
    if (!(s * w[i] > s * w[i - 1] && s * w[i] >= s * w[i + 1])) continue;
    // The end of a plateau: the next sample that differs must go back down.
    std::size_t k = i + 1;
    while (k + 1 < w.size() && w[k] == w[i]) ++k;
    if (w[k] == w[i] || s * w[k] > s * w[i]) continue;
    const Extremum e =
        refine_parabola(tau[i - 1], w[i - 1], tau[i], w[i], tau[i + 1], w[i + 1], is_max);
    out.push_back({e.tau, e.value});
  }
  return out;
}

// True when the returns repeat after P of them: every value within tol_v of the value of the
// same phase in the last P returns (not only of the previous period: a quasi-periodic drift
// then accumulates over the record instead of hiding below the tolerance from one period to
// the next), and the times between returns i and i + P within tol_t times their mean.
bool repeats(const std::vector<Peak>& p, std::size_t P, double tol_v, double tol_t) {
  const std::size_t m = p.size() - P;
  double mean_T = 0.0;
  for (std::size_t i = 0; i < m; ++i) mean_T += p[i + P].tau - p[i].tau;
  mean_T /= static_cast<double>(m);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t ref = m + (i + P - m % P) % P;  // same phase, last period
    if (std::abs(p[i].value - p[ref].value) > tol_v) return false;
    if (i < m && std::abs(p[i + P].tau - p[i].tau - mean_T) > tol_t * mean_T) return false;
  }
  return true;
}

double range_of(std::span<const double> w) {
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  return *hi - *lo;
}

}  // namespace

std::string to_string(Motion m) {
  switch (m) {
    case Motion::Flat:
      return "flat";
    case Motion::Buckled:
      return "buckled";
    case Motion::Lco:
      return "lco";
    case Motion::QuasiPeriodic:
      return "quasi-periodic";
    case Motion::Chaotic:
      return "chaotic";
    case Motion::Diverged:
      return "diverged";
    case Motion::Undetermined:
      return "undetermined";
  }
  return "undetermined";
}

void MotionOptions::validate() const {
  if (!std::isfinite(skip_until_tau))
    bad("skip_until_tau", fmt::format("must be finite (got {})", skip_until_tau));
  if (!(divergence_bound > 0.0))
    bad("divergence_bound", fmt::format("must be > 0 (got {})", divergence_bound));
  if (min_samples < 8) bad("min_samples", fmt::format("must be >= 8 (got {})", min_samples));
  if (!(rest_part > 0.0 && rest_part <= 0.5))
    bad("rest_part", fmt::format("must lie in (0, 0.5] (got {})", rest_part));
  if (!(rest_fraction > 0.0 && rest_fraction < 1.0))
    bad("rest_fraction", fmt::format("must lie in (0, 1) (got {})", rest_fraction));
  if (!(stationarity_tolerance > 0.0 && stationarity_tolerance < 1.0))
    bad("stationarity_tolerance",
        fmt::format("must lie in (0, 1) (got {})", stationarity_tolerance));
  if (!(periodic_tolerance > 0.0 && periodic_tolerance < 1.0))
    bad("periodic_tolerance", fmt::format("must lie in (0, 1) (got {})", periodic_tolerance));
  if (max_peaks_per_period < 1)
    bad("max_peaks_per_period", fmt::format("must be >= 1 (got {})", max_peaks_per_period));
  if (min_periods < 2) bad("min_periods", fmt::format("must be >= 2 (got {})", min_periods));
  if (!(min_samples_per_peak >= 3.0))
    bad("min_samples_per_peak", fmt::format("must be >= 3 (got {})", min_samples_per_peak));
  if (min_returns < 20) bad("min_returns", fmt::format("must be >= 20 (got {})", min_returns));
  if (n_c < 1) bad("n_c", fmt::format("must be >= 1 (got {})", n_c));
  if (!(regular_k >= 0.0 && regular_k <= chaotic_k && chaotic_k <= 1.0))
    bad("chaotic_k",
        fmt::format("need 0 <= regular_k <= chaotic_k <= 1 (got {} and {})", regular_k, chaotic_k));
  damping.validate();
}

double zero_one_test(std::span<const double> phi, int n_c, std::uint64_t seed) {
  const std::size_t N = phi.size();
  if (N < 20 || n_c < 1) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n_cut = N / 10;
  const std::size_t n_avg = N - n_cut;  // the same number of terms for every n
  double E = 0.0;
  for (double v : phi) E += v;
  E /= static_cast<double>(N);
  // mt19937_64's output sequence is fixed by the standard (unlike the distributions), so the
  // c values and K are the same on every platform.
  std::mt19937_64 gen(seed);
  constexpr double pi = std::numbers::pi;
  std::vector<double> K;
  std::vector<double> p(N + 1), q(N + 1), D(n_cut);
  for (int k = 0; k < n_c; ++k) {
    const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
    const double c = pi / 5.0 + u * 3.0 * pi / 5.0;
    p[0] = q[0] = 0.0;
    for (std::size_t j = 0; j < N; ++j) {
      const double jc = static_cast<double>(j + 1) * c;
      p[j + 1] = p[j] + phi[j] * std::cos(jc);
      q[j + 1] = q[j] + phi[j] * std::sin(jc);
    }
    for (std::size_t n = 1; n <= n_cut; ++n) {
      double M = 0.0;
      for (std::size_t j = 0; j < n_avg; ++j) {
        const double dp = p[j + n] - p[j], dq = q[j + n] - q[j];
        M += dp * dp + dq * dq;
      }
      M /= static_cast<double>(n_avg);
      // Modified mean-square displacement (GM 2009, eq. 5.4): the oscillating term of a
      // non-zero mean removed, which improves the convergence of K.
      const double nc = static_cast<double>(n) * c;
      D[n - 1] = M - E * E * (1.0 - std::cos(nc)) / (1.0 - std::cos(c));
    }
    // K_c = correlation of D(n) with n.
    const double nn = static_cast<double>(n_cut);
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < n_cut; ++i) {
      sx += static_cast<double>(i + 1);
      sy += D[i];
    }
    const double mx = sx / nn, my = sy / nn;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < n_cut; ++i) {
      const double dx = static_cast<double>(i + 1) - mx, dy = D[i] - my;
      sxy += dx * dy;
      sxx += dx * dx;
      syy += dy * dy;
    }
    K.push_back(syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0);
  }
  std::sort(K.begin(), K.end());
  const std::size_t m = K.size();
  return m % 2 == 1 ? K[m / 2] : 0.5 * (K[m / 2 - 1] + K[m / 2]);
}

MotionResult classify_motion(std::span<const double> tau, std::span<const double> w,
                             const MotionOptions& opt) {
  opt.validate();
  if (tau.size() != w.size())
    throw Error(ErrorKind::Input, "w", fmt::format("{} values for {} times", w.size(), tau.size()));
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (!std::isfinite(tau[i]) || (i > 0 && !(tau[i] > tau[i - 1])))
      throw Error(
          ErrorKind::Input, "tau",
          fmt::format("must be finite and strictly increasing (got {} at sample {})", tau[i], i));
  MotionResult r;
  // 1. Divergence anywhere in the record (also inside the skipped transient).
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (!std::isfinite(w[i]) || std::abs(w[i]) > opt.divergence_bound) {
      r.motion = Motion::Diverged;
      r.diverged_at_tau = tau[i];
      r.reason = std::isfinite(w[i]) ? fmt::format("|w/h| = {:.4g} > {:g} at tau = {:g}",
                                                   std::abs(w[i]), opt.divergence_bound, tau[i])
                                     : fmt::format("w is not finite from tau = {:g} on", tau[i]);
      return r;
    }
  }
  // 2. The window after the transient.
  const std::size_t i0 = static_cast<std::size_t>(
      std::lower_bound(tau.begin(), tau.end(), opt.skip_until_tau) - tau.begin());
  const std::size_t n = w.size() - i0;
  r.n_samples = n;
  if (n < static_cast<std::size_t>(opt.min_samples)) {
    r.reason = fmt::format("{} samples after tau = {:g} (skip time), at least {} needed", n,
                           opt.skip_until_tau, opt.min_samples);
    return r;
  }
  const auto tw = tau.subspan(i0), ww = w.subspan(i0);
  r.from_tau = tw.front();
  r.to_tau = tw.back();
  const double R = range_of(ww);
  double maxabs = 0.0;
  for (double v : ww) maxabs = std::max(maxabs, std::abs(v));
  const std::vector<Peak> mx = peaks(tau, w, i0, true), mn = peaks(tau, w, i0, false);
  r.n_maxima = mx.size();

  auto settle = [&](double d, const std::string& how) {
    r.static_deflection = d;
    const bool flat = std::abs(d) <= opt.rest_fraction * maxabs;
    r.motion = flat ? Motion::Flat : Motion::Buckled;
    r.reason = fmt::format("{}; static deflection {:.4g} {} {:g} x max |w| = {:.4g}", how, d,
                           flat ? "<=" : ">", opt.rest_fraction, maxabs);
    return r;
  };
  // 3a. At rest at the end of the window.
  const std::size_t n_rest =
      std::max<std::size_t>(2, static_cast<std::size_t>(opt.rest_part * static_cast<double>(n)));
  const auto rest = ww.last(n_rest);
  const double R_rest = range_of(rest);
  if (R_rest <= opt.rest_fraction * R) {
    double d = 0.0;
    for (double v : rest) d += v;
    d /= static_cast<double>(n_rest);
    return settle(d, fmt::format("at rest: range {:.3g} in the last {:g} of the window <= {:g} x "
                                 "range {:.3g} of the window",
                                 R_rest, opt.rest_part, opt.rest_fraction, R));
  }
  // The halves of the window: stationary, decaying or growing.
  const double R1 = range_of(ww.first(n / 2)), R2 = range_of(ww.last(n - n / 2));
  const double change = R1 > 0.0 ? R2 / R1 - 1.0 : std::numeric_limits<double>::infinity();
  // 3b. A decaying oscillation not yet at rest: damped by the analysis of thesis 4.4 (a
  // significant trend of the amplitudes), and the range shrinks between the halves.
  if (change < -opt.stationarity_tolerance) {
    Options a = opt.damping;
    a.skip_until_tau = opt.skip_until_tau;
    a.start_analyse_at_tau = std::min(a.start_analyse_at_tau, tau.back());
    const Result ar = analyze(tau, w, a);
    if (ar.classification == Classification::Damped && ar.extrema.size() >= 2) {
      const auto& e = ar.extrema;
      const double d = 0.5 * (e[e.size() - 1].value + e[e.size() - 2].value);
      return settle(d, fmt::format("damped (log decrement {:.3g} per cycle, {}), not yet at "
                                   "rest; deflection from the midpoint of the last extrema",
                                   ar.log_decrement, ar.reason));
    }
  }
  if (std::abs(change) > opt.stationarity_tolerance) {
    r.reason = fmt::format(
        "not stationary: the range of w changes by {:+.1f}% between the halves of the window "
        "(tolerance {:g}%): a transient, use a longer record or a later skip time",
        100.0 * change, 100.0 * opt.stationarity_tolerance);
    return r;
  }
  // 5. Periodicity from the Poincare returns (maxima and minima).
  const auto P_min = static_cast<std::size_t>(opt.min_periods);
  if (mx.size() < P_min + 1 || mn.size() < P_min + 1) {
    r.reason = fmt::format("{} maxima in the window, at least {} needed", mx.size(), P_min + 1);
    return r;
  }
  // Coarse sampling: the parabola through three samples misses a peak by about h^4 / 40 of the
  // amplitude (h = 2 pi / samples per period, docs/analysis.md), 1e-3 at 10 samples; with fewer
  // the returns scatter with the sampling phase or repeat with it (a sine at 10 samples per
  // period was found "periodic" after 8 maxima).
  {
    const double per_peak = (mx.back().tau - mx.front().tau) / static_cast<double>(mx.size() - 1) /
                            ((r.to_tau - r.from_tau) / static_cast<double>(n - 1));
    if (per_peak < opt.min_samples_per_peak) {
      r.reason = fmt::format(
          "{:.1f} samples between maxima on average, at least {:g} needed (write every step or "
          "a finer output)",
          per_peak, opt.min_samples_per_peak);
      return r;
    }
  }
  // The whole window first; then its second half, since a slow approach to a periodic orbit
  // (observed: a period-3 orbit of the buckled plate still converging 100 tau after the
  // start) is not periodic over the whole window but is in its later part.
  for (const bool half : {false, true}) {
    const double t_half = 0.5 * (r.from_tau + r.to_tau);
    std::vector<Peak> hx, hn;
    for (const Peak& e : mx)
      if (!half || e.tau >= t_half) hx.push_back(e);
    for (const Peak& e : mn)
      if (!half || e.tau >= t_half) hn.push_back(e);
    for (std::size_t P = 1; P <= static_cast<std::size_t>(opt.max_peaks_per_period); ++P) {
      if (hx.size() < P_min * P + 1 || hn.size() < P_min * P + 1) break;
      if (!repeats(hx, P, opt.periodic_tolerance * R, opt.periodic_tolerance) ||
          !repeats(hn, P, opt.periodic_tolerance * R, opt.periodic_tolerance))
        continue;
      const std::size_t k = (hx.size() - 1) / P;  // whole periods between maxima
      r.motion = Motion::Lco;
      r.peaks_per_period = static_cast<int>(P);
      r.frequency = static_cast<double>(k) / (hx[k * P].tau - hx[0].tau);
      // Extremes of the refined peaks (between the samples), or of the samples if larger.
      const auto part = half ? ww.subspan(static_cast<std::size_t>(
                                   std::lower_bound(tw.begin(), tw.end(), t_half) - tw.begin()))
                             : ww;
      const auto [lo_s, hi_s] = std::minmax_element(part.begin(), part.end());
      double lo = *lo_s, hi = *hi_s;
      for (const Peak& e : hx) hi = std::max(hi, e.value);
      for (const Peak& e : hn) lo = std::min(lo, e.value);
      r.amplitude = 0.5 * (hi - lo);
      r.mean = 0.5 * (lo + hi);
      r.max_deflection = std::max(std::abs(lo), std::abs(hi));
      r.reason = fmt::format(
          "periodic{}: maxima and minima repeat after {} maxima ({} periods) within {:g} of the "
          "range and of the period",
          half ? fmt::format(" from tau = {:g} (the first half of the window still converging)",
                             t_half)
               : "",
          P, k, opt.periodic_tolerance);
      return r;
    }
  }
  // 6. Not periodic: the 0-1 test on the sequence of maxima.
  if (mx.size() < static_cast<std::size_t>(opt.min_returns)) {
    r.reason = fmt::format(
        "not periodic with up to {} maxima per period; {} maxima, the 0-1 test needs {}",
        opt.max_peaks_per_period, mx.size(), opt.min_returns);
    return r;
  }
  std::vector<double> phi(mx.size());
  for (std::size_t i = 0; i < mx.size(); ++i) phi[i] = mx[i].value;
  r.k01 = zero_one_test(phi, opt.n_c, opt.seed);
  const std::string test =
      fmt::format("not periodic with up to {} maxima per period; 0-1 test on {} maxima: K = {:.3f}",
                  opt.max_peaks_per_period, mx.size(), r.k01);
  if (r.k01 >= opt.chaotic_k) {
    r.motion = Motion::Chaotic;
    r.reason = fmt::format("{} >= {:g}", test, opt.chaotic_k);
  } else if (r.k01 <= opt.regular_k) {
    r.motion = Motion::QuasiPeriodic;
    r.reason = fmt::format("{} <= {:g} (regular)", test, opt.regular_k);
  } else {
    r.reason = fmt::format("{} between {:g} and {:g}", test, opt.regular_k, opt.chaotic_k);
  }
  return r;
}

}  // namespace taifun::analysis
