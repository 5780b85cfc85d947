// Automatic analysis of a panel-flutter time history (thesis 4.4). See analysis.hpp and
// docs/analysis.md.
#include "analysis/analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace taifun::analysis {

namespace {

int sgn(double x) { return (x > 0.0) - (x < 0.0); }

[[noreturn]] void bad(const char* field, const std::string& rule) {
  throw Error(ErrorKind::Input, field, rule);
}

}  // namespace

void Options::validate() const {
  if (n_slopes < 1) bad("n_slopes", fmt::format("must be >= 1 (got {})", n_slopes));
  if (min_stable_amplitudes < 2)
    bad("min_stable_amplitudes", fmt::format("must be >= 2 (got {})", min_stable_amplitudes));
  if (!(std::isfinite(max_allowed_deviation) && max_allowed_deviation >= 0.0))
    bad("max_allowed_deviation",
        fmt::format("must be finite and >= 0 (got {})", max_allowed_deviation));
  if (!(max_amp_fluctuation > 0.0 && max_amp_fluctuation < 1.0))
    bad("max_amp_fluctuation", fmt::format("must lie in (0, 1) (got {})", max_amp_fluctuation));
  if (!std::isfinite(start_analyse_at_tau))
    bad("start_analyse_at_tau", fmt::format("must be finite (got {})", start_analyse_at_tau));
  if (!std::isfinite(skip_until_tau))
    bad("skip_until_tau", fmt::format("must be finite (got {})", skip_until_tau));
  if (n_skipped_amplitudes < 0)
    bad("n_skipped_amplitudes", fmt::format("must be >= 0 (got {})", n_skipped_amplitudes));
  if (start_attempt1 < 2)
    bad("start_attempt1", fmt::format("must be >= 2 amplitudes (got {})", start_attempt1));
  if (start_attempt2 < 2)
    bad("start_attempt2", fmt::format("must be >= 2 amplitudes (got {})", start_attempt2));
  if (start_attempt3 < 2)
    bad("start_attempt3", fmt::format("must be >= 2 amplitudes (got {})", start_attempt3));
  if (stop_analysis_at < min_stable_amplitudes)
    bad("stop_analysis_at",
        fmt::format("must be >= min_stable_amplitudes = {} (got {}), otherwise a sustained "
                    "oscillation can never be declared",
                    min_stable_amplitudes, stop_analysis_at));
  if (!(majority_fraction >= 0.5 && majority_fraction < 1.0))
    bad("majority_fraction", fmt::format("must lie in [0.5, 1) (got {})", majority_fraction));
  if (!(std::isfinite(min_significance) && min_significance >= 0.0))
    bad("min_significance", fmt::format("must be finite and >= 0 (got {})", min_significance));
  if (!(outlier_fraction >= 0.0 && outlier_fraction < 1.0))
    bad("outlier_fraction", fmt::format("must lie in [0, 1) (got {})", outlier_fraction));
}

std::string to_string(Classification c) {
  switch (c) {
    case Classification::Damped:
      return "damped";
    case Classification::Sustained:
      return "sustained";
    case Classification::Excited:
      return "excited";
    case Classification::Undetermined:
      return "undetermined";
  }
  return "undetermined";
}

Extremum refine_parabola(double t0, double w0, double t1, double w1, double t2, double w2,
                         bool is_max) {
  Extremum e;
  e.tau = t1;
  e.value = w1;
  e.is_max = is_max;
  const double a = t0 - t1, c = t2 - t1;
  if (!(a < 0.0 && c > 0.0)) return e;
  // w(x) = w1 + B x + C x^2 with x = t - t1 through the three points.
  const double s0 = (w0 - w1) / a, s2 = (w2 - w1) / c;
  const double C = (s2 - s0) / (c - a);
  const double B = s2 - C * c;
  if (is_max ? !(C < 0.0) : !(C > 0.0)) return e;
  const double x = -B / (2.0 * C);
  if (!(x >= a && x <= c)) return e;
  e.tau = t1 + x;
  e.value = w1 + x * (B + C * x);
  return e;
}

// ---------------------------------------------------------------------------------------------
// Analyzer: sample processing

Analyzer::Analyzer(const Options& options) : opt_(options) { opt_.validate(); }

void Analyzer::reset() { *this = Analyzer(opt_); }

std::size_t Analyzer::extrema_cap() const {
  // Extrema beyond this cannot enter the analysed amplitudes (the verdict is final); the two
  // extra ones keep the last analysed pair safe from a same-type replacement.
  return 2 * static_cast<std::size_t>(opt_.n_skipped_amplitudes + opt_.stop_analysis_at) + 2;
}

double Analyzer::reference() const {
  if (!opt_.about_mean) return 0.0;
  return have_mid_ ? mid_ : mean_;
}

void Analyzer::push(double tau, double w) {
  if (!std::isfinite(tau))
    throw Error(ErrorKind::Input, "tau", fmt::format("non-finite value at sample {}", n_pushed_));
  if (!(tau > last_tau_))
    throw Error(
        ErrorKind::Input, "tau",
        fmt::format("must increase strictly (sample {}: {} after {})", n_pushed_, tau, last_tau_));
  if (!std::isfinite(w))
    throw Error(ErrorKind::Numeric, "w", fmt::format("non-finite value at tau = {}", tau));
  last_tau_ = tau;
  const Sample s{tau, w, n_pushed_++};
  if (tau < opt_.skip_until_tau) return;
  if (extrema_.size() >= extrema_cap()) return;
  analyse_sample(s);
}

void Analyzer::analyse_sample(const Sample& s) {
  if (n_analysed_ == 0) {
    first_index_ = s.index;
    mean_t0_ = s.tau;
    mean_ = s.w;
  } else {
    mean_integral_ += 0.5 * (s.w + prev_.w) * (s.tau - prev_.tau);
    mean_ = mean_integral_ / (s.tau - mean_t0_);
  }
  const double r = reference();
  const double d = s.w - r;
  const int side = sgn(d);
  if (opt_.compare_slopes) {
    if (n_analysed_ > 0 && side != 0 && prev_side_ != 0 && side != prev_side_) {
      const double tc = prev_.tau + prev_res_ / (prev_res_ - d) * (s.tau - prev_.tau);
      note_crossing(tc, side);
    }
    slope_step(s);
  } else {
    direct_step(s, d, side);
  }
  if (side != 0) prev_side_ = side;
  prev_ = s;
  prev_res_ = s.w - reference();
  ++n_analysed_;
}

void Analyzer::note_crossing(double tau, int direction) {
  last_cross_tau_[direction > 0 ? 1 : 0] = tau;
  if (armed_ == direction && tau > armed_after_ && (have_mid_ || !opt_.about_mean)) {
    crossings_.push_back(tau);
    armed_ = 0;
  }
}

// Fig. 4.5 b: largest |w| of each half-wave about the reference r, saved when the signal
// crosses r. The sample is chosen by its raw value (sign * w), so that a reference moving
// inside the half-wave (running mean at the start) cannot displace it.
void Analyzer::direct_step(const Sample& s, double d, int side) {
  auto start = [&](int sign) {
    hw_sign_ = sign;
    hw_best_ = s;
    hw_prev_ = prev_;
    hw_has_next_ = false;
  };
  if (hw_sign_ == 0) {
    if (side != 0) start(side);
    return;
  }
  if (side == -hw_sign_) {
    double tc = prev_.tau;
    if (prev_res_ * d <= 0.0 && prev_res_ != d)
      tc = prev_.tau + prev_res_ / (prev_res_ - d) * (s.tau - prev_.tau);
    finish_half_wave(s, tc);  // never moves the reference across s
    start(side);
    return;
  }
  if (hw_sign_ * s.w > hw_sign_ * hw_best_.w) {
    hw_best_ = s;
    hw_prev_ = prev_;
    hw_has_next_ = false;
  } else if (!hw_has_next_) {
    hw_next_ = s;
    hw_has_next_ = true;
  }
}

void Analyzer::finish_half_wave(const Sample& s, double cross_tau) {
  const bool is_max = hw_sign_ > 0;
  // A half-wave cut by the start of the analysed data with its largest value on the first
  // sample is no extremum.
  if (hw_best_.index == first_index_) return;
  const double mag = hw_sign_ * (hw_best_.w - reference());
  if (!(mag > 0.0)) return;
  if (have_kept_mag_ && !(mag > opt_.outlier_fraction * last_kept_mag_)) {
    ++n_rejected_;  // outlier guard (thesis 4.4)
    return;
  }
  const Sample& nx = hw_has_next_ ? hw_next_ : s;
  Extremum e =
      refine_parabola(hw_prev_.tau, hw_prev_.w, hw_best_.tau, hw_best_.w, nx.tau, nx.w, is_max);
  e.index = hw_best_.index;
  const std::size_t before = extrema_.size();
  const bool replaced = !extrema_.empty() && extrema_.back().is_max == is_max;
  keep(e, mag, s);
  if (extrema_.size() > before) {
    if (have_mid_ || !opt_.about_mean) crossings_.push_back(cross_tau);
  } else if (replaced && extrema_.back().index == e.index && !crossings_.empty()) {
    crossings_.back() = cross_tau;
  }
}

// Fig. 4.5 a: the trend of the slopes changes when n_slopes consecutive slopes agree on the
// new sign; the extremum is the most extreme sample since the previous change (a wiggle of
// fewer than n_slopes slopes near the peak neither ends the trend nor hides the peak).
void Analyzer::slope_step(const Sample& s) {
  if (n_analysed_ == 0) {
    tail_.push_back(s);
    return;
  }
  if (have_ext_ && trend_ * s.w > trend_ * ext_.w) {
    ext_prev_ = tail_.empty() ? ext_ : tail_.back();
    ext_has_prev_ = true;
    ext_ = s;
    tail_.clear();
  } else {
    tail_.push_back(s);
    if (tail_.size() > kMaxTail) tail_.pop_front();
  }
  const int sg = sgn(s.w - prev_.w);
  if (sg == 0) return;  // a flat step neither continues nor breaks a run
  if (sg == run_sign_) {
    ++run_len_;
  } else {
    run_sign_ = sg;
    run_len_ = 1;
  }
  if (run_len_ < opt_.n_slopes || run_sign_ == trend_) return;
  // The trend reverses (or is established for the first time).
  if (have_ext_ && ext_.index != first_index_ && !tail_.empty()) {
    const bool is_max = trend_ > 0;
    Extremum e;
    if (ext_has_prev_) {
      e = refine_parabola(ext_prev_.tau, ext_prev_.w, ext_.tau, ext_.w, tail_.front().tau,
                          tail_.front().w, is_max);
    } else {
      e.tau = ext_.tau;
      e.value = ext_.w;
      e.is_max = is_max;
    }
    e.index = ext_.index;
    keep(e, std::abs(ext_.w - reference()), s);
  }
  trend_ = run_sign_;
  if (tail_.empty()) {  // cannot happen (s moved against the old trend), kept for safety
    ext_prev_ = prev_;
    ext_has_prev_ = true;
    ext_ = s;
    have_ext_ = true;
    return;
  }
  std::size_t best = 0;
  for (std::size_t k = 1; k < tail_.size(); ++k)
    if (trend_ * tail_[k].w > trend_ * tail_[best].w) best = k;
  if (best > 0) {
    ext_prev_ = tail_[best - 1];
    ext_has_prev_ = true;
  } else {
    ext_prev_ = ext_;
    ext_has_prev_ = have_ext_;
  }
  ext_ = tail_[best];
  have_ext_ = true;
  tail_.erase(tail_.begin(), tail_.begin() + static_cast<std::ptrdiff_t>(best) + 1);
}

void Analyzer::keep(const Extremum& e, double magnitude, const Sample& current) {
  if (!extrema_.empty() && extrema_.back().is_max == e.is_max) {
    // Two extrema of one type in a row: keep the more extreme one.
    Extremum& b = extrema_.back();
    ++n_rejected_;
    const bool more = e.is_max ? e.value > b.value : e.value < b.value;
    if (!more) return;
    b = e;
  } else {
    extrema_.push_back(e);
  }
  have_kept_mag_ = true;
  last_kept_mag_ = magnitude;
  if (e.is_max) {
    have_max_ = true;
    last_max_ = e.value;
  } else {
    have_min_ = true;
    last_min_ = e.value;
  }
  if (opt_.about_mean && have_max_ && have_min_) {
    const double r_new = 0.5 * (last_max_ + last_min_);
    const int heading = e.is_max ? -1 : 1;  // after a maximum the signal goes down
    // Direct method: move the reference only if the current sample stays on the side of the
    // new half-wave, so that moving it cannot create a crossing by itself.
    if (opt_.compare_slopes || sgn(current.w - r_new) == heading) {
      mid_ = r_new;
      have_mid_ = true;
    }
  }
  if (opt_.compare_slopes) {
    const int dir = e.is_max ? -1 : 1;
    armed_ = dir;
    armed_after_ = e.tau;
    const double last = last_cross_tau_[dir > 0 ? 1 : 0];
    if (last > e.tau && (have_mid_ || !opt_.about_mean)) {  // crossed before confirmation
      crossings_.push_back(last);
      armed_ = 0;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Analyzer: verdict

namespace {

double mean_of(const std::vector<Amplitude>& a, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t k = from; k < to; ++k) s += a[k].value;
  return s / static_cast<double>(to - from);
}

// Mean frequency from the times of successive events of one kind (1 event per period).
double frequency_of(const std::vector<double>& t, double events_per_period) {
  if (t.size() < 2 || !(t.back() > t.front())) return Result::kNaN;
  return static_cast<double>(t.size() - 1) / (events_per_period * (t.back() - t.front()));
}

// Amplitudes: half peak-to-peak of successive (e_0, e_1), (e_2, e_3), ...; the first
// n_skipped_amplitudes are dropped and at most stop_analysis_at are kept.
std::vector<Amplitude> analysed_amplitudes(const std::vector<Extremum>& extrema,
                                           const Options& opt) {
  std::vector<Amplitude> all;
  for (std::size_t k = 0; k + 1 < extrema.size(); k += 2) {
    Amplitude a;
    a.first = k;
    a.tau = 0.5 * (extrema[k].tau + extrema[k + 1].tau);
    a.value = 0.5 * std::abs(extrema[k].value - extrema[k + 1].value);
    if (a.value > 0.0) all.push_back(a);
  }
  const auto skip = static_cast<std::size_t>(opt.n_skipped_amplitudes);
  const auto stop = static_cast<std::size_t>(opt.stop_analysis_at);
  if (all.size() <= skip) return {};
  const std::size_t end = std::min(all.size(), skip + stop);
  return {all.begin() + static_cast<std::ptrdiff_t>(skip),
          all.begin() + static_cast<std::ptrdiff_t>(end)};
}

// The local decrements ln(a_k / a_{k+1}) (eq. 4.4), the global decrement (least squares of
// ln a_k over k) with its standard error, and the growth decrement of the half means.
void fit_decrements(Result& res) {
  const std::vector<Amplitude>& a = res.amplitudes;
  const std::size_t n = a.size();
  for (std::size_t k = 0; k + 1 < n; ++k)
    res.local_decrements.push_back(std::log(a[k].value / a[k + 1].value));
  if (n < 2) return;
  // Least squares of ln a_k over k: slope = -Lambda.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k), y = std::log(a[k].value);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double nn = static_cast<double>(n);
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  const double icpt = (sy - slope * sx) / nn;
  res.log_decrement = -slope;
  if (n >= 3) {
    // Standard error of the slope from the residuals, inflated for their lag-1
    // autocorrelation rho (n_eff = n (1 - rho) / (1 + rho)): the residuals of a beat are
    // smooth and far from independent, those of noise are not.
    std::vector<double> e(n);
    double ss = 0.0, s1 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      e[k] = std::log(a[k].value) - (icpt + slope * static_cast<double>(k));
      ss += e[k] * e[k];
      if (k > 0) s1 += e[k] * e[k - 1];
    }
    const double rho = ss > 0.0 ? std::clamp(s1 / ss, 0.0, 0.999) : 0.0;
    res.log_decrement_se =
        std::sqrt(ss / (nn - 2.0) / (sxx - sx * sx / nn) * (1.0 + rho) / (1.0 - rho));
  }
  // Growth between the means of the first and the second half (centres n - h apart).
  const std::size_t h = n / 2;
  const double m1 = mean_of(a, 0, h), m2 = mean_of(a, n - h, n);
  res.growth_decrement = -std::log(m2 / m1) / static_cast<double>(n - h);
}

// Trailing amplitudes inside the relative band `band` (max_amp_fluctuation) about their mean.
void count_stable_amplitudes(Result& res, double band) {
  const std::vector<Amplitude>& a = res.amplitudes;
  const std::size_t n = a.size();
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    sum += a[k].value;
    lo = std::min(lo, a[k].value);
    hi = std::max(hi, a[k].value);
    const double mean = sum / static_cast<double>(n - k);
    if (hi / mean - 1.0 > band || 1.0 - lo / mean > band) break;
    res.n_stable = n - k;
  }
}

// Frequency from the maxima (else minima) of the analysed range, cross-checked with the
// reference crossings inside the same range.
void measure_frequency(Result& res, const std::vector<Extremum>& extrema,
                       const std::vector<double>& crossings) {
  const std::vector<Amplitude>& a = res.amplitudes;
  std::size_t e0 = 0, e1 = extrema.size();
  if (!a.empty()) {
    e0 = a.front().first;
    e1 = a.back().first + 2;
  }
  std::vector<double> tmax, tmin;
  for (std::size_t k = e0; k < e1 && k < extrema.size(); ++k)
    (extrema[k].is_max ? tmax : tmin).push_back(extrema[k].tau);
  res.frequency = frequency_of(tmax.size() >= 2 ? tmax : tmin, 1.0);
  if (e1 > e0 && e1 <= extrema.size()) {
    const double t0 = extrema[e0].tau, t1 = extrema[e1 - 1].tau;
    std::vector<double> tc;
    for (double t : crossings)
      if (t >= t0 && t <= t1) tc.push_back(t);
    // An even number of half-periods, so that alternating crossing levels cancel.
    if (tc.size() >= 3 && tc.size() % 2 == 0) tc.pop_back();
    res.frequency_crossings = frequency_of(tc, 2.0);
  }
}

// The three attempts of thesis 4.4 on the decrements of `res`; each either decides (and sets
// classification, attempt and reason) or adds a note saying why not.
class Verdict {
 public:
  Verdict(Result& res, const Options& opt)
      : res_(res), opt_(opt), n_(res.amplitudes.size()), m_(res.local_decrements.size()) {
    // A damped/excited global decrement must stand out of the scatter of ln a_k about the fit.
    cg_ = cls(res.log_decrement);
    weak_ = cg_ != 0 && n_ >= 3 &&
            !(std::abs(res.log_decrement) > opt.min_significance * res.log_decrement_se);
    weak_note_ = fmt::format("global decrement {:.3e} within {:g} standard errors ({:.3e})",
                             res.log_decrement, opt.min_significance, res.log_decrement_se);
  }

  // Attempt 1: every local decrement in the same class.
  bool all_local_decrements_agree() {
    if (!reached(opt_.start_attempt1)) return false;
    const std::vector<double>& L = res_.local_decrements;
    const int c = cls(L[0]);
    bool same = true;
    for (double l : L) same = same && cls(l) == c;
    if (!same) {
      notes_ += "attempt 1: local decrements disagree; ";
      return false;
    }
    return decide(c, 1, fmt::format("all {} local decrements {} (|dev| {:g})", m_, word(c), dev()));
  }

  // Attempt 2: a main fraction of the local decrements, agreeing with the global trend.
  bool main_fraction_of_local_decrements() {
    if (!reached(opt_.start_attempt2)) return false;
    std::size_t count[3] = {0, 0, 0};  // excited, zero, damped
    for (double l : res_.local_decrements) ++count[cls(l) + 1];
    int c = 2;
    for (int k = 0; k < 3; ++k)
      if (static_cast<double>(count[k]) > opt_.majority_fraction * static_cast<double>(m_))
        c = k - 1;
    if (c == 2) {
      notes_ += fmt::format("attempt 2: no main fraction ({} damped, {} zero, {} excited of {}); ",
                            count[2], count[1], count[0], m_);
      return false;
    }
    if (c != 0 && (cg_ != c || weak_)) {
      // A trend of the majority must be the trend of the whole series as well.
      notes_ += fmt::format(
          "attempt 2: {} of {} local decrements {}, but {}; ", count[c + 1], m_, word(c),
          weak_ ? weak_note_
                : fmt::format("global decrement {:.3e} is {}", res_.log_decrement, word(cg_)));
      return false;
    }
    return decide(c, 2, fmt::format("{} of {} local decrements {}", count[c + 1], m_, word(c)));
  }

  // Attempt 3: the global decrement and the growth of the half means agree.
  bool global_and_growth_decrements_agree() {
    if (!reached(opt_.start_attempt3)) return false;
    const int ch = cls(res_.growth_decrement);
    if (weak_) {
      notes_ += "attempt 3: " + weak_note_ + "; ";
      return false;
    }
    if (cg_ != ch) {
      notes_ += fmt::format(
          "attempt 3: global decrement {:.3e} ({}) and growth {:.3e} ({}) "
          "disagree; ",
          res_.log_decrement, word(cg_), res_.growth_decrement, word(ch));
      return false;
    }
    return decide(cg_, 3,
                  fmt::format("global decrement {:.3e} and half-mean growth decrement {:.3e} "
                              "both {}",
                              res_.log_decrement, res_.growth_decrement, word(cg_)));
  }

  // No attempt decided: the reason is the notes.
  void undecided() {
    if (notes_.empty())
      notes_ = fmt::format("{} amplitudes, attempt 1 needs {}; ", n_, opt_.start_attempt1);
    if (res_.final) notes_ += fmt::format("analysis stopped at {} amplitudes; ", n_);
    notes_.resize(notes_.size() - 2);
    res_.reason = notes_;
  }

 private:
  double dev() const { return opt_.max_allowed_deviation; }
  int cls(double lam) const { return lam > dev() ? 1 : (lam < -dev() ? -1 : 0); }
  static const char* word(int c) { return c > 0 ? "damped" : (c < 0 ? "excited" : "zero"); }
  bool reached(int start_attempt) const {
    return n_ >= 2 && n_ >= static_cast<std::size_t>(start_attempt);
  }
  bool decide(int c, int attempt, const std::string& why) {
    if (c != 0) {
      res_.classification = c > 0 ? Classification::Damped : Classification::Excited;
    } else if (res_.n_stable >= static_cast<std::size_t>(opt_.min_stable_amplitudes)) {
      res_.classification = Classification::Sustained;
      res_.amplitude = mean_of(res_.amplitudes, n_ - res_.n_stable, n_);
    } else {
      notes_ += fmt::format("attempt {}: {}, but only {} of {} amplitudes stable; ", attempt, why,
                            res_.n_stable, opt_.min_stable_amplitudes);
      return false;
    }
    res_.attempt = attempt;
    res_.reason = fmt::format("attempt {}: {} -> {}", attempt, why, to_string(res_.classification));
    return true;
  }

  Result& res_;
  const Options& opt_;
  std::size_t n_, m_;
  int cg_ = 0;
  bool weak_ = false;
  std::string weak_note_, notes_;
};

}  // namespace

Result Analyzer::check() const {
  Result res;
  res.extrema = extrema_;
  res.n_rejected = n_rejected_;
  res.amplitudes = analysed_amplitudes(extrema_, opt_);
  res.final = res.amplitudes.size() >= static_cast<std::size_t>(opt_.stop_analysis_at);
  fit_decrements(res);
  count_stable_amplitudes(res, opt_.max_amp_fluctuation);
  if (!res.amplitudes.empty()) res.amplitude = res.amplitudes.back().value;
  measure_frequency(res, extrema_, crossings_);

  if (n_pushed_ == 0) {
    res.reason = "no samples";
    return res;
  }
  if (last_tau_ < opt_.start_analyse_at_tau) {
    res.reason = fmt::format("waiting: tau = {:g} < start_analyse_at_tau = {:g}", last_tau_,
                             opt_.start_analyse_at_tau);
    return res;
  }
  Verdict verdict(res, opt_);
  if (verdict.all_local_decrements_agree() || verdict.main_fraction_of_local_decrements() ||
      verdict.global_and_growth_decrements_agree())
    return res;
  verdict.undecided();
  return res;
}

std::string brief(const Result& r, bool run_diverged) {
  return fmt::format("{}{} (attempt {}), log decrement {:.4g}, amplitude {:.4g}, frequency {:.4g}",
                     to_string(r.classification), r.diverged || run_diverged ? ", diverged" : "",
                     r.attempt, r.log_decrement, r.amplitude, r.frequency);
}

Result analyze(std::span<const double> tau, std::span<const double> w, const Options& options) {
  if (tau.size() != w.size())
    throw Error(ErrorKind::Input, "w", fmt::format("{} values for {} times", w.size(), tau.size()));
  Analyzer an(options);
  for (std::size_t i = 0; i < tau.size(); ++i) an.push(tau[i], w[i]);
  return an.check();
}

Result analyze_finite(std::span<const double> tau, std::span<const double> w,
                      const Options& options) {
  if (tau.size() != w.size())
    throw Error(ErrorKind::Input, "w", fmt::format("{} values for {} times", w.size(), tau.size()));
  std::size_t n = 0;
  while (n < w.size() && std::isfinite(w[n])) ++n;
  Result r = analyze(tau.first(n), w.first(n), options);
  if (n < w.size()) {
    r.diverged = true;
    r.diverged_at_tau = tau[n];
    r.reason += fmt::format(
        "; diverged: w is not finite from tau = {} on (sample {} of {}), the {} "
        "samples before were analysed",
        tau[n], n, w.size(), n);
  }
  return r;
}

}  // namespace taifun::analysis
