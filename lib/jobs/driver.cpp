#include "jobs/driver.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "core/error.hpp"
#include "io/analysis_file.hpp"
#include "io/history.hpp"
#include "h5/output.hpp"
#include "io/study_file.hpp"
#include "study/study.hpp"

namespace taifun::study {

namespace {

std::string study_path(const input::Configuration& c, const std::string& output) {
  if (!output.empty()) return output;
  return (std::filesystem::path(c.output.output_folder.empty() ? "." : c.output.output_folder) / "study.h5")
      .string();
}

// Interim histories go beside the study file: <stem>_runs/.
std::string interim_folder(const input::Configuration& c, const std::string& path) {
  if (!c.study.adjustment.keep_interim) return "";
  if (path == "-")
    return (std::filesystem::path(c.output.output_folder.empty() ? "." : c.output.output_folder) / "runs")
        .string();
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "_runs")).string();
}

template <class WriteBody>
void write_study_file(const std::string& path, const input::Provenance& provenance,
                      const input::Configuration& c, const DriverOptions& o,
                      WriteBody body) {
  if (path != "-") {
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
  }
  io::AtomicOutput out(path);
  io::write_provenance(out.file(), o.run.tool, o.run.argc, o.run.argv, "TAIFUN parameter study");
  body(out.file());
  io::write_case_metadata(out.file(), provenance, c);
  out.commit();
}

// A run and a search as the study file stores them (io/study_file.hpp).
io::StudyRun study_run(const Evaluation& e) {
  io::StudyRun r;
  r.value = e.value;
  r.classification = e.classification;
  r.diverged = e.status == integrate::Status::Diverged;
  r.attempt = e.attempt;
  r.log_decrement = e.log_decrement;
  r.amplitude = e.amplitude;
  r.frequency = e.frequency;
  r.tau_end = e.tau_end;
  r.steps = e.steps;
  r.wall_seconds = e.wall_seconds;
  r.history = e.history;
  r.reason = e.reason;
  return r;
}

std::vector<io::StudyRun> study_runs(const std::vector<Evaluation>& runs) {
  std::vector<io::StudyRun> out;
  out.reserve(runs.size());
  for (const Evaluation& e : runs) out.push_back(study_run(e));
  return out;
}

io::StudySearch study_search(const AdjustmentResult& a) {
  io::StudySearch s;
  s.parameter = a.parameter;
  s.status = to_string(a.status);
  s.lower = a.lower;
  s.upper = a.upper;
  s.critical = a.critical;
  s.message = a.message;
  s.runs = study_runs(a.runs);
  return s;
}

}  // namespace

// The single run's options, and a thread count (0 = all cores).
void DriverOptions::validate() const {
  run.validate();
  if (threads < 0)
    throw Error(ErrorKind::Input, "--threads", fmt::format("must be >= 0 (got {})", threads));
}

DriverOutcome drive(const input::Configuration& c, const input::Provenance& provenance, Log& log,
                    const DriverOptions& o) {
  const input::ParameterSet& parameters = provenance.parameters;
  const std::string& raw_input = provenance.raw;
  o.validate();
  DriverOutcome outcome;
  StudyOptions so;
  so.run = o.run;  // every option of the single run (only the output path is the study's)
  so.threads = o.threads;

  if (c.study.iteration.enabled) {
    const std::string path = study_path(c, o.run.output);
    so.interim_folder = interim_folder(c, path);
    const IterationResult r = run_iteration(parameters, c, raw_input, log, so);
    write_study_file(path, provenance, c, o, [&](const io::Group& root) {
      io::write_study_runs(root, "iteration", r.parameter, study_runs(r.runs));
    });
    log.info(fmt::format("iteration: {} runs, study file {}", r.runs.size(), path));
    outcome.json =
        fmt::format("{{\"iteration\": {{\"parameter\": {}, \"runs\": {}}}, \"evaluations\": {}}}",
                    io::json_quote(r.parameter), r.runs.size(), io::runs_json(study_runs(r.runs)));
    return outcome;
  }
  // The critical-value search classifies its runs by the oscillation analysis; the thesis
  // couples it to "Analyse solution" (appendix D asks for the search with the analysis off,
  // which runs the single case).
  if (c.study.adjustment.enabled && !c.analysis.enabled)
    log.warning(
        "Automatic adjustment needs 'Analyse solution = .true.' to classify its runs; "
        "running the single case as given");
  if (c.study.adjustment.enabled && c.analysis.enabled) {
    const std::string path = study_path(c, o.run.output);
    so.interim_folder = interim_folder(c, path);
    const AdjustmentResult r = run_adjustment(parameters, c, raw_input, log, so);
    write_study_file(path, provenance, c, o,
                     [&](const io::Group& root) { io::write_adjustment(root, study_search(r)); });
    if (r.status == SearchStatus::Converged)
      log.info(
          fmt::format("critical value: {} = {:.8g} (bracket [{:.8g}, {:.8g}], {} runs), study "
                      "file {}",
                      r.parameter, r.critical, r.lower, r.upper, r.runs.size(), path));
    else if (r.status == SearchStatus::Unstable)
      log.error(fmt::format("critical-value search stopped ({}): {}; study file {}",
                            to_string(r.status), r.message, path));
    else
      log.warning(fmt::format("critical-value search ended without convergence ({}): {}",
                              to_string(r.status), r.message));
    outcome.json = io::adjustment_json(study_search(r));
    // Unstable: the step of the input cannot run this case (all runs diverged at once):
    // an input problem, exit 1, with the study file of those runs kept.
    outcome.exit_code = r.status == SearchStatus::Converged  ? kExitOk
                        : r.status == SearchStatus::Unstable ? kExitInput
                                                             : kExitNotConverged;
    return outcome;
  }
  const integrate::CaseRunResult r = integrate::run_case(c, provenance, log, o.run);
  outcome.json = fmt::format(
      "{{\"status\": {}, \"steps\": {}, \"tau_end\": {}, \"history\": {}, \"analysis\": {}}}",
      io::json_quote(integrate::to_string(r.summary.status)), r.summary.steps, r.summary.tau_end,
      io::json_quote(r.output_path),
      r.analysed ? io::analysis_json(r.analysis, c.analysis.point,
                                     static_cast<double>(c.analysis.point) / (c.output.plot_points + 1))
                 : "null");
  if (r.summary.status == integrate::Status::Diverged) {
    log.error(fmt::format("diverged: {}", r.summary.message));
    outcome.exit_code = kExitDiverged;
  }
  return outcome;
}

}  // namespace taifun::study
