// taifun-run: march one panel-flutter case from a legacy input file and write its time
// history (HDF5). main only parses options and wires library stages.
#include <fmt/format.h>
#include <malloc.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/tool.hpp"
#include "input/case.hpp"
#include "input/cli_options.hpp"
#include "input/load_case.hpp"
#include "input/parameters.hpp"
#include "integrate/case_run.hpp"
#include "io/admittance_file.hpp"
#include "io/output.hpp"
#include "study/driver.hpp"

namespace {

// Output options that have no effect in the combination asked for.
void note_studies(const taifun::input::Case& c, taifun::Log& log) {
  if (c.plot_admittance && c.aero != taifun::input::AeroModelKind::Potential)
    log.warning("Plot adm. fcn.: there is no admittance table without 'potential' aerodynamics");
  if (c.plot_amplitudes && !c.analysis.enabled)
    log.warning("Plot amplitudes: the extrema table needs 'Analyse solution = .true.'");
}

}  // namespace

int main(int argc, char** argv) {
  // Compression allocates per chunk; keep glibc from returning memory to the system each time
  // (it cost seconds of system time on surface output).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  taifun::Tool tool(
      "taifun-run",
      "taifun-run: nonlinear panel flutter of one case (thesis input format, appendix D)");
  CLI::App& app = tool.app();
  std::string case_file, output;
  taifun::input::LoadOptions load;
  std::vector<std::string>& sets = load.sets;
  taifun::study::DriverOptions dopt;
  taifun::integrate::CaseRunOptions& opt = dopt.run;
  bool json = false;
  app.add_option("case", case_file, "input file (thesis appendix D format)");
  app.add_option("--set", sets, "override an input line, e.g. --set 'Lambda = 300' (repeatable)");
  app.add_option("-o,--output", output,
                 "history file (HDF5); '-' writes to stdout; default <Output folder>/history.h5");
  app.add_option("--output-every", opt.output_every, "write every n-th time step")
      ->check(CLI::PositiveNumber);
  app.add_option("--divergence-bound", opt.divergence_bound,
                 "stop as diverged when the bound of |w/h| exceeds this")
      ->check(CLI::PositiveNumber);
  std::string admittance;
  bool no_cache = false;
  app.add_option("--admittance", admittance,
                 "admittance table (HDF5 from taifun-admittance) for potential flow; '-' = stdin");
  app.add_flag("--no-cache", no_cache, "do not read or store admittance tables in the cache");
  app.add_option(
      "--cache-dir", opt.cache.dir,
      "admittance cache (default ${TAIFUN_CACHE_DIR:-${XDG_CACHE_HOME:-~/.cache}/taifun})");
  app.add_flag("--json", json,
               "print a one-object JSON summary on stdout (critical value, analysis)");
  app.add_option("--threads", dopt.threads, "parallel runs of a study (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  tool.add_quiet_flag(nullptr,
                      "no log on stderr (overrides Output to shell); errors and warnings about "
                      "ignored input are still shown");
  taifun::input::add_input_policy_flags(app, load);
  taifun::input::ResourceLimits& lim = load.limits;
  app.add_option("--max-steps", lim.max_steps, "refuse a run of more time steps (default 1e9)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-output-bytes", lim.max_output_bytes,
                 "refuse a case that would write more (history, surface, kept study runs; "
                 "default 16 GiB = 17179869184)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-memory", lim.max_memory_bytes,
                 "refuse a run that needs more memory, in bytes (default 4 GiB = 4294967296)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-runs", lim.max_runs,
                 "refuse a parameter iteration of more runs (default 1000)")
      ->check(CLI::PositiveNumber);
  app.footer(
      "Studies: with 'Iteration status' or 'Automatic adjustment' the output (-o) is the study "
      "file; interim histories go to <study>_runs/ when 'Keep interim solutions'.\n"
      "Exit status: 0 completed, 1 input or usage error, 2 I/O error, 3 diverged (the history up "
      "to the divergence is kept), 4 internal error, 5 critical-value search not converged, 6 "
      "numerical failure, "
      "128+N interrupted by signal N (SIGINT, SIGTERM, SIGHUP; a single run's history is kept "
      "with status 'interrupted').");
  return tool.run(argc, argv, [&](taifun::Log& log) {
    if (case_file.empty())
      throw taifun::Error(taifun::ErrorKind::Usage, "", "no input file given (see --help)");
    load.check_resources = true;
    load.output_every = opt.output_every;
    const taifun::input::LoadedCase loaded = taifun::input::load_case(case_file, load, log);
    const std::string& raw = loaded.raw;
    const taifun::input::ParameterSet& params = loaded.parameters;
    const taifun::input::Case& c = loaded.c;
    log.set_stderr(!tool.quiet() && c.output_to_shell);
    opt.output = output;
    {
      // An output that is one of the inputs would replace it (the case file, the trajectory,
      // the admittance table).
      const std::string target =
          output.empty() ? taifun::integrate::default_output_path(c) : output;
      std::string traj, traj_beside;
      if (c.trajectory.enabled && !c.trajectory.file.empty()) {
        traj = c.trajectory.file;
        traj_beside = (std::filesystem::path(case_file).parent_path() / c.trajectory.file).string();
      }
      taifun::io::refuse_output_overwriting_input(target,
                                                  {case_file, traj, traj_beside, admittance});
    }
    if (c.output_to_file && output != "-" && !taifun::io::is_special_target(output)) {
      const std::string target =
          output.empty() ? taifun::integrate::default_output_path(c) : output;
      taifun::io::create_parent_directories(target);
      log.open_file(std::filesystem::path(target).replace_extension(".log").string());
    }
    taifun::input::report_input(loaded, load, log);
    note_studies(c, log);
    opt.argc = argc;
    opt.argv = argv;
    opt.cache.enabled = !no_cache;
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
    if (json && output == "-")
      throw taifun::Error(taifun::ErrorKind::Usage, "--json",
                          "stdout carries the HDF5 output with -o -; choose one");
    const auto outcome = taifun::study::drive(params, c, raw, log, dopt);
    if (json) taifun::io::write_text_output("-", outcome.json + "\n");  // checked: exit 2 on loss
    return outcome.exit_code;
  });
}
