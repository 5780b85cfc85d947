#include "jobs/run_job.hpp"

#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "io/admittance_file.hpp"
#include "h5/output.hpp"

namespace taifun::study {

namespace {

// Output options that have no effect in the combination asked for.
void note_studies(const input::Configuration& c, Log& log) {
  if (c.output.plot_admittance &&
      aero::descriptor(c.aero.kind).tables != aero::TablesNeeded::Admittance)
    log.warning("Plot adm. fcn.: there is no admittance table without 'potential' aerodynamics");
  if (c.output.plot_amplitudes && !c.analysis.enabled)
    log.warning("Plot amplitudes: the extrema table needs 'Analyse solution = .true.'");
}

}  // namespace

int run_from_file(const RunRequest& q, Log& log) {
  if (q.case_file.empty())
    throw taifun::Error(taifun::ErrorKind::Usage, "", "no input file given (see --help)");
  taifun::input::LoadOptions load = q.load;
  DriverOptions dopt = q.driver;
  integrate::CaseRunOptions& opt = dopt.run;
  const std::string& case_file = q.case_file;
  const std::string& output = q.output;
  const std::string& admittance = q.admittance;
  load.check_resources = true;
  load.output_every = opt.output_every;
  const taifun::input::LoadedCase loaded = taifun::input::load_case(case_file, load, log);
  const taifun::input::Configuration& c = loaded.config;
  log.set_stderr(!q.quiet && c.output.output_to_shell);
  opt.output = output;
  {
    // An output that is one of the inputs would replace it (the case file, the trajectory,
    // the admittance table).
    const std::string target = output.empty() ? taifun::integrate::default_output_path(c) : output;
    std::string traj, traj_beside;
    if (c.trajectory.enabled && !c.trajectory.file.empty()) {
      traj = c.trajectory.file;
      traj_beside = (std::filesystem::path(case_file).parent_path() / c.trajectory.file).string();
    }
    taifun::io::refuse_output_overwriting_input(target, {case_file, traj, traj_beside, admittance});
  }
  if (c.output.output_to_file && output != "-" && !taifun::io::is_special_target(output)) {
    const std::string target = output.empty() ? taifun::integrate::default_output_path(c) : output;
    taifun::io::create_parent_directories(target);
    log.open_file(std::filesystem::path(target).replace_extension(".log").string());
  }
  taifun::input::report_input(loaded, load, log);
  note_studies(c, log);
  opt.argc = q.argc;
  opt.argv = q.argv;
  opt.cache.enabled = q.use_cache;
  opt.cache.log = &log;
  if (!admittance.empty()) {
    taifun::io::File f = taifun::io::open_input(admittance);
    taifun::io::AdmittanceFileInfo info;
    opt.admittance = std::make_shared<const taifun::aero::AdmittanceTable>(
        taifun::io::read_admittance(f, &info));
    if (!info.checksummed)  // schema version 1: written before checksums
      log.warning(admittance +
                  ": the admittance table has no checksums (written by an older TAIFUN): its "
                  "values cannot be verified");
  }
  if (q.json && output == "-")
    throw taifun::Error(taifun::ErrorKind::Usage, "--json",
                        "stdout carries the HDF5 output with -o -; choose one");
  const auto outcome = drive(c, loaded.provenance, log, dopt);
  if (q.json) taifun::io::write_text_output("-", outcome.json + "\n");  // checked: exit 2 on loss
  return outcome.exit_code;
}

}  // namespace taifun::study
