// taifun-run: march one panel-flutter case from a legacy input file and write its time
// history (HDF5). main only parses options and wires library stages.
#include <fmt/format.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "input/case.hpp"
#include "input/parameters.hpp"
#include "integrate/case_run.hpp"
#include "io/admittance_file.hpp"
#include "io/output.hpp"
#include "study/driver.hpp"
#include "taifun/version.hpp"

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw taifun::Error(taifun::ErrorKind::Io, path, "cannot read the input file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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
  CLI::App app{"taifun-run: nonlinear panel flutter of one case (thesis input format, appendix D)"};
  std::string case_file, output;
  std::vector<std::string> sets;
  taifun::study::DriverOptions dopt;
  taifun::integrate::CaseRunOptions& opt = dopt.run;
  bool quiet = false, version = false, json = false;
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
  app.add_flag("-q,--quiet", quiet, "no log on stderr (overrides Output to shell)");
  app.add_flag("--version", version, "print the version and exit");
  app.footer(
      "Studies: with 'Iteration status' or 'Automatic adjustment' the output (-o) is the study "
      "file; interim histories go to <study>_runs/ when 'Keep interim solutions'.\n"
      "Exit status: 0 completed, 1 input or usage error, 2 I/O error, 3 diverged (the history up "
      "to the divergence is kept), 4 internal error, 5 critical-value search not converged, "
      "128+N interrupted by signal N (SIGINT, SIGTERM, SIGHUP; a single run's history is kept "
      "with status 'interrupted').");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : taifun::kExitInput;
  }
  if (version) {
    std::cout << "taifun-run " << taifun::kVersion << " (" << taifun::kGitCommit << ")\n";
    return 0;
  }
  if (case_file.empty()) {
    std::cerr << "taifun-run: no input file given (see --help)\n";
    return taifun::kExitInput;
  }

  taifun::Log log("taifun-run", !quiet);
  taifun::install_signal_handlers();
  try {
    const std::string raw = read_text(case_file);
    taifun::input::ParameterSet params = taifun::input::ParameterSet::parse(raw, case_file);
    for (const std::string& s : sets) params.apply_override(s);
    const taifun::input::Case c = taifun::input::build_case_located(params, case_file);
    log.set_stderr(!quiet && c.output_to_shell);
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
    log.block(params.report());
    for (const auto& d : c.diagnostics) log.warning(d.to_string());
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
  } catch (const taifun::Interrupted& e) {
    log.error(e.what());
    return taifun::interrupt_exit_code(taifun::kExitIo);
  } catch (const taifun::Error& e) {
    log.error(e.what());
    return taifun::interrupt_exit_code(taifun::exit_code(e.kind()));
  } catch (const std::filesystem::filesystem_error& e) {
    log.error(taifun::io::filesystem_error_text(e));
    return taifun::kExitIo;
  } catch (const std::exception& e) {
    log.error(std::string("internal error: ") + e.what());
    return taifun::kExitInternal;
  }
}
