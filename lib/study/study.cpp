#include "study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "run/case_run.hpp"

namespace taifun::study {

bool Evaluation::stable() const {
  if (status == integrate::Status::Diverged) return false;
  // A run the analysis could not classify but whose global decrement is measured sits at the
  // boundary within the analysis tolerance: its sign decides the side.
  if (classification == analysis::Classification::Undetermined && std::isfinite(log_decrement))
    return log_decrement > 0;
  return classification == analysis::Classification::Damped;
}

bool Evaluation::diverged_early() const {
  return status == integrate::Status::Diverged && lowest_period > 0 && tau_end < lowest_period &&
         !(linear_growth * tau_end >= 1.0);
}

std::string to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::Converged:
      return "converged";
    case SearchStatus::MaxSteps:
      return "max_steps";
    case SearchStatus::NoChange:
      return "no_change";
    case SearchStatus::Undetermined:
      return "undetermined";
    case SearchStatus::LowerLimit:
      return "lower_limit";
    case SearchStatus::Unstable:
      return "unstable";
  }
  return "?";
}

namespace {

std::string value_tag(double v) {
  std::string s = fmt::format("{:.10g}", v);
  for (char& ch : s)
    if (ch == '-') ch = 'm';
  return s;
}

int thread_count(const StudyOptions& o, std::size_t jobs) {
  int n = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min<int>(n, static_cast<int>(jobs)));
}

// The end rule of the study's runs, once for the study (the runs log to a quiet log).
void announce_end_rule(input::Configuration c, Log& log) {
  c.analysis.continue_past_max_tau = c.analysis.continue_past_max_tau && c.analysis.enabled;
  c.analysis.enabled = true;  // as evaluate() runs it
  if (!c.analysis_extends_run()) return;
  if (c.integrator.max_tau < c.analysis.options.start_analyse_at_tau)
    log.alert(fmt::format("Max tau: {} is before Start analyse at tau = {}: in this study {}",
                          c.integrator.max_tau, c.analysis.options.start_analyse_at_tau,
                          integrate::analysed_end_rule(c)));
  else
    log.info(fmt::format("analysis: in this study {}", integrate::analysed_end_rule(c)));
}

bool cannot_be_negative(const std::string& identifier) {
  return identifier == "Lambda" || identifier == "Density ratio" || identifier == "Aspect ratio";
}

}  // namespace

integrate::CaseRunOptions study_run_options(const StudyOptions& o, std::size_t index,
                                            double value) {
  integrate::CaseRunOptions ro = o.run;  // the whole struct: no option can be forgotten
  ro.verbose = false;
  ro.progress = false;
  ro.output.clear();
  if (!o.interim_folder.empty())
    ro.output = (std::filesystem::path(o.interim_folder) /
                 fmt::format("run_{:03d}_{}.h5", index, value_tag(value)))
                    .string();
  return ro;
}

// The single run's options (every study run gets a copy), and a thread count (0 = all
// cores; taifun-run --threads).
void StudyOptions::validate() const {
  run.validate();
  if (threads < 0)
    throw Error(ErrorKind::Input, "--threads", fmt::format("must be >= 0 (got {})", threads));
}

std::vector<Evaluation> evaluate(const input::ParameterSet& base, const std::string& raw_input,
                                 const std::string& identifier, const std::vector<double>& values,
                                 Log& log, const StudyOptions& o, StudyWarnings* warnings) {
  o.validate();
  std::vector<Evaluation> out(values.size());
  StudyWarnings own;
  StudyWarnings& warned = warnings ? *warnings : own;
  // Build (and so validate) every case up front: an invalid value stops the study before any
  // run starts.
  std::vector<input::ParameterSet> sets(values.size(), base);
  std::vector<input::Configuration> cases;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sets[i].set_number(identifier, values[i]);
    input::Configuration c = input::configure(sets[i]);
    // A study classifies every run; a run the user did not ask to analyse still ends at Max
    // tau (only an analysed run goes on until the motion is identified).
    c.analysis.continue_past_max_tau = c.analysis.continue_past_max_tau && c.analysis.enabled;
    c.analysis.enabled = true;
    c.study.iteration.enabled = false;
    c.study.adjustment.enabled = false;
    c.output.plot_solution = !o.interim_folder.empty();
    // Surfaces only beside kept interim histories (their paths are unique per run; without
    // them all runs would share <Output folder>/surface.h5).
    c.output.plot_surface = c.output.plot_surface && c.output.plot_solution;
    cases.push_back(std::move(c));
  }
  if (!o.interim_folder.empty()) std::filesystem::create_directories(o.interim_folder);
  std::mutex logm;  // the failure, the warnings said so far
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t i = next++; i < values.size(); i = next++) {
      try {
        integrate::CaseRunOptions ro = study_run_options(o, i, values[i]);
        Log quiet("taifun-run", false);
        const integrate::CaseRunResult r =
            integrate::run_case(cases[i], input::Provenance{sets[i], raw_input}, quiet, ro);
        Evaluation& e = out[i];
        e.value = values[i];
        e.classification = r.analysis.classification;
        e.attempt = r.analysis.attempt;
        e.log_decrement = r.analysis.log_decrement;
        e.amplitude = r.analysis.amplitude;
        e.frequency = r.analysis.frequency;
        e.status = r.summary.status;
        e.tau_end = r.summary.tau_end;
        e.steps = r.summary.steps;
        e.wall_seconds = r.wall_seconds;
        e.history = r.output_path;
        e.reason =
            r.summary.status == integrate::Status::Diverged ? r.summary.message : r.analysis.reason;
        e.lowest_period = r.lowest_period;
        e.linear_growth = r.linear_growth;
        std::lock_guard<std::mutex> lk(logm);
        for (const std::string& w : r.warnings) {
          const std::string kind = w.substr(0, w.find(':'));
          if (std::find(warned.kinds.begin(), warned.kinds.end(), kind) != warned.kinds.end())
            continue;
          warned.kinds.push_back(kind);
          warned.texts.push_back(w);
          log.warning(
              fmt::format("{} = {:.8g}: {} (said once for the study)", identifier, values[i], w));
        }
        log.info(fmt::format("  {} = {:.8g}: {} (tau {:.4g}, {:.1f} s)", identifier, values[i],
                             analysis::brief(r.analysis, e.status == integrate::Status::Diverged),
                             e.tau_end, e.wall_seconds));
      } catch (...) {
        std::lock_guard<std::mutex> lk(logm);
        if (!failure) failure = std::current_exception();
        next = values.size();
      }
    }
  };
  const int nt = thread_count(o, values.size());
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

std::vector<double> iteration_values(double start, const input::IterationOptions& it) {
  std::vector<double> v;
  const double tol = 1e-9 * std::max(1.0, std::abs(it.limit));
  const bool up = it.multiply ? (it.increment > 1.0) == (start > 0) : it.increment > 0;
  double x = start;
  for (int i = 0; i < 100000; ++i) {
    if (up ? x > it.limit + tol : x < it.limit - tol) break;
    v.push_back(x);
    x = it.multiply ? start * std::pow(it.increment, i + 1) : start + (i + 1) * it.increment;
  }
  return v;
}

IterationResult run_iteration(const input::ParameterSet& base, const input::Configuration& c,
                              const std::string& raw_input, Log& log, const StudyOptions& o) {
  o.validate();
  const input::IterationOptions& it = c.study.iteration;
  IterationResult res;
  res.parameter = it.parameter;
  const double start = base.get(res.parameter).number();
  const std::vector<double> values = iteration_values(start, it);
  if (values.empty())
    throw Error(ErrorKind::Input, "Iteration limit",
                fmt::format("the iteration from {} by {} never reaches {}", start, it.increment,
                            it.limit));
  log.info(fmt::format("parameter iteration: {} from {} to {} ({} runs)", res.parameter,
                       values.front(), values.back(), values.size()));
  announce_end_rule(c, log);
  res.runs = evaluate(base, raw_input, res.parameter, values, log, o);
  return res;
}

AdjustmentResult run_adjustment(const input::ParameterSet& base, const input::Configuration& c,
                                const std::string& raw_input, Log& log, const StudyOptions& o) {
  o.validate();
  AdjustmentResult res;
  const input::AdjustmentOptions& a = c.study.adjustment;
  res.parameter = a.parameter;
  double lo = a.lower, hi = a.upper;
  int budget = a.max_steps;
  log.info(fmt::format("critical-value search: {} in [{}, {}] to {} (at most {} runs)", a.parameter,
                       lo, hi, a.precision, a.max_steps));
  announce_end_rule(c, log);
  StudyWarnings warned;  // each kind of warning once for the whole search
  auto eval = [&](std::vector<double> vals) {
    if (static_cast<int>(vals.size()) > budget) vals.resize(std::max(0, budget));
    budget -= static_cast<int>(vals.size());
    std::vector<Evaluation> ev = evaluate(base, raw_input, a.parameter, vals, log, o, &warned);
    res.runs.insert(res.runs.end(), ev.begin(), ev.end());
    return ev;
  };
  auto undetermined = [&](const Evaluation& e) {
    return e.status != integrate::Status::Diverged &&
           e.classification == analysis::Classification::Undetermined &&
           !std::isfinite(e.log_decrement);
  };
  auto finish = [&](SearchStatus s, std::string msg) {
    res.status = s;
    res.lower = lo;
    res.upper = hi;
    res.critical = 0.5 * (lo + hi);
    res.message = std::move(msg);
    return res;
  };
  // Every run so far diverged before one period of the lowest mode: expanding further only
  // repeats the numerical instability (it walked down to Lambda < 0 in 50 runs before).
  auto unstable = [&]() -> std::optional<AdjustmentResult> {
    if (res.runs.empty()) return std::nullopt;
    double tau_max = 0;
    std::string where;
    for (const Evaluation& e : res.runs) {
      if (!e.diverged_early()) return std::nullopt;
      tau_max = std::max(tau_max, e.tau_end);
      where += fmt::format("{}{:.8g}", where.empty() ? "" : ", ", e.value);
    }
    const bool ab =
        std::find(warned.kinds.begin(), warned.kinds.end(), "Delta tau") != warned.kinds.end();
    return finish(SearchStatus::Unstable,
                  fmt::format("Delta tau: every run so far ({} = {}) diverged by tau = {:.4g}, "
                              "before one period of the lowest natural mode (2 pi/omega_1 = "
                              "{:.4g}); a flutter motion grows over many cycles, so this is "
                              "numerical instability of the time integration, not flutter: try a "
                              "smaller Delta tau{}",
                              a.parameter, where, tau_max, res.runs.front().lowest_period,
                              ab ? " (see the Adams-Bashforth step-size warning above) or "
                                   "Integration method = 'exponential'"
                                 : ""));
  };
  // Whether the case is valid at `v` (a clipped end may not be: Density ratio = 0 with
  // potential flow).
  auto invalid_at = [&](double v) -> std::string {
    try {
      input::ParameterSet q = base;
      q.set_number(a.parameter, v);
      (void)input::configure(q);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  const bool nonnegative = cannot_be_negative(a.parameter);
  // Both ends, expanding until the range contains the change.
  std::vector<Evaluation> ends = eval({lo, hi});
  while (true) {
    if (auto u = unstable()) return *u;
    if (ends.size() < 2)
      return finish(SearchStatus::MaxSteps, "run budget used up while bracketing");
    for (const Evaluation& e : ends)
      if (undetermined(e))
        return finish(SearchStatus::Undetermined,
                      fmt::format("the run at {} = {} could not be classified ({}); {}",
                                  a.parameter, e.value, e.reason,
                                  c.analysis_extends_run()
                                      ? "raise Stop analysis at or relax the analysis tolerances"
                                      : "lengthen Max tau or relax the analysis tolerances"));
    const bool lo_stable = ends[0].stable(), hi_stable = ends[1].stable();
    if (lo_stable && !hi_stable) break;
    if (a.expand_upper_by <= 0)
      return finish(SearchStatus::NoChange,
                    fmt::format("[{}, {}] does not contain the change from damped to excited and "
                                "Expand upper range by = 0",
                                lo, hi));
    if (lo_stable && hi_stable) {  // boundary above: move up
      lo = hi;
      hi += a.expand_upper_by;
      log.info(fmt::format("  upper end damped: range expanded to [{}, {}]", lo, hi));
      std::vector<Evaluation> e = eval({hi});
      if (e.empty()) return finish(SearchStatus::MaxSteps, "run budget used up while expanding");
      ends = {ends[1], e[0]};
    } else if (!lo_stable) {  // boundary below (lower end not damped): move down
      if (nonnegative && lo <= 0)
        return finish(SearchStatus::LowerLimit,
                      fmt::format("{}: the lower end {} = 0 is not damped and {} cannot be "
                                  "negative: the search does not expand below 0 (no change from "
                                  "damped to excited in [0, {}])",
                                  a.parameter, a.parameter, a.parameter, hi));
      double next = lo - a.expand_upper_by;
      const bool clipped = nonnegative && next < 0;
      if (clipped) next = 0;
      if (clipped) {
        const std::string why = invalid_at(next);
        if (!why.empty())
          return finish(SearchStatus::LowerLimit,
                        fmt::format("{}: the lower end {} = {} is not damped and the range cannot "
                                    "be expanded to 0 ({})",
                                    a.parameter, a.parameter, lo, why));
      }
      hi = lo;
      lo = next;
      log.info(fmt::format(
          "  lower end not damped: range expanded to [{}, {}]{}", lo, hi,
          clipped ? fmt::format(" (clipped at 0: {} cannot be negative)", a.parameter) : ""));
      std::vector<Evaluation> e = eval({lo});
      if (e.empty()) return finish(SearchStatus::MaxSteps, "run budget used up while expanding");
      ends = {e[0], ends[0]};
    }
  }
  // Bisection; with k threads the bracket is split into k+1 parts per round.
  const int k = thread_count(o, 2);
  while (hi - lo > a.precision) {
    if (budget <= 0)
      return finish(SearchStatus::MaxSteps,
                    fmt::format("Max. adjustment steps = {} reached", a.max_steps));
    std::vector<double> pts;
    for (int i = 1; i <= k; ++i) pts.push_back(lo + (hi - lo) * i / (k + 1));
    std::vector<Evaluation> ev = eval(pts);
    double new_lo = lo, new_hi = hi;
    for (const Evaluation& e : ev) {
      if (undetermined(e))
        return finish(SearchStatus::Undetermined,
                      fmt::format("the run at {} = {} could not be classified ({})", a.parameter,
                                  e.value, e.reason));
    }
    // The bracket: the highest damped point below the lowest non-damped point.
    for (const Evaluation& e : ev)
      if (!e.stable()) new_hi = std::min(new_hi, e.value);
    for (const Evaluation& e : ev)
      if (e.stable() && e.value < new_hi) new_lo = std::max(new_lo, e.value);
    lo = new_lo;
    hi = new_hi;
    log.info(fmt::format("  bracket [{:.8g}, {:.8g}]", lo, hi));
  }
  return finish(SearchStatus::Converged, fmt::format("critical {} = {:.8g} in [{:.8g}, {:.8g}]",
                                                     a.parameter, 0.5 * (lo + hi), lo, hi));
}

double time_resolution_index(double coarse, double fine, double fs, double r, double p) {
  const double eps = (coarse - fine) / fine;
  const double rp = std::pow(r, p);
  return 100.0 * fs * std::abs(eps) * rp / (rp - 1.0);
}

}  // namespace taifun::study
