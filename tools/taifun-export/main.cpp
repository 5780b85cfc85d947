// taifun-export: the legacy column text format (Tecplot / Gnuplot) of a history or surface file.
// main only parses options.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <optional>

#include "core/cli_error.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "io/output.hpp"
#include "io/text_export.hpp"
#include "taifun/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"taifun-export: Tecplot/Gnuplot column text of a TAIFUN history or surface file"};
  std::string input, output = "-";
  bool header = false, no_header = false, version = false;
  taifun::io::ExportOptions opt;
  app.add_option("file", input, "history or surface file (HDF5); '-' reads stdin");
  app.add_option("-o,--output", output, "text file (written atomically); '-' = stdout (default)");
  app.add_flag("--tecplot-header", header, "write the Tecplot header (TITLE, VARIABLES, ZONE)");
  app.add_flag("--no-tecplot-header", no_header, "plain columns only");
  app.add_option("--digits", opt.digits, "digits after the decimal point (scientific), 1..17")
      ->check(CLI::Range(1, 17));
  app.add_flag("--version", version, "print the version and exit");
  app.footer(
      "Default header: the file's /input attribute 'Write tecplot header'. history: tau, w/h at "
      "each plot point, d(w/h)/dtau at each plot point; surface: one ordered zone (x, y, w) per "
      "time step. Exit status: 0 ok, 1 input or usage error, 2 I/O error (also a full disk or a "
      "closed pipe), 4 internal error, 128+N killed by signal N.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return taifun::cli_exit(app, e, "taifun-export");
  }
  if (version) {
    std::cout << "taifun-export " << taifun::kVersion << " (" << taifun::kGitCommit << ")\n";
    return 0;
  }
  taifun::install_signal_handlers();
  try {
    if (input.empty())
      throw taifun::Error(taifun::ErrorKind::Usage, "", "no input file given (see --help)");
    taifun::io::refuse_output_overwriting_input(output, {input});
    if (header && no_header)
      throw taifun::Error(taifun::ErrorKind::Usage, "--tecplot-header",
                          "cannot be combined with --no-tecplot-header");
    if (header) opt.tecplot_header = true;
    if (no_header) opt.tecplot_header = false;
    std::ios::sync_with_stdio(false);
    const taifun::io::File f = taifun::io::open_input(input);
    taifun::io::file_kind(f);  // refuse other files before creating any output
    taifun::io::write_text_file(output,
                                [&](std::ostream& os) { taifun::io::export_text(f, os, opt); });
    return taifun::kExitOk;
  } catch (const taifun::Interrupted& e) {
    std::cerr << "taifun-export: " << e.what() << "\n";
    return taifun::interrupt_exit_code(taifun::kExitIo);
  } catch (const taifun::Error& e) {
    std::cerr << "taifun-export: " << e.what() << "\n";
    return taifun::interrupt_exit_code(taifun::exit_code(e.kind()));
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "taifun-export: " << taifun::io::filesystem_error_text(e) << "\n";
    return taifun::kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "taifun-export: internal error: " << e.what() << "\n";
    return taifun::kExitInternal;
  }
}
