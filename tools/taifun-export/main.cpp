// taifun-export: the legacy column text format (Tecplot / Gnuplot) of a history or surface file.
// main only declares options.
#include <iostream>

#include "core/error.hpp"
#include "core/tool.hpp"
#include "h5/output.hpp"
#include "io/text_export.hpp"

int main(int argc, char** argv) {
  taifun::Tool tool(
      "taifun-export",
      "taifun-export: Tecplot/Gnuplot column text of a TAIFUN history or surface file");
  CLI::App& app = tool.app();
  std::string input, output = "-";
  bool header = false, no_header = false;
  taifun::io::ExportOptions opt;
  app.add_option("file", input, "history or surface file (HDF5); '-' reads stdin");
  app.add_option("-o,--output", output, "text file (written atomically); '-' = stdout (default)");
  app.add_flag("--tecplot-header", header, "write the Tecplot header (TITLE, VARIABLES, ZONE)");
  app.add_flag("--no-tecplot-header", no_header, "plain columns only");
  app.add_option("--digits", opt.digits, "digits after the decimal point (scientific), 1..17")
      ->check(CLI::Range(1, 17));
  tool.add_resource_options();
  app.footer(
      "Default header: the file's /input attribute 'Write tecplot header'. history: tau, w/h at "
      "each plot point, d(w/h)/dtau at each plot point; surface: one ordered zone (x, y, w) per "
      "time step. Exit status: 0 ok, 1 input or usage error, 2 I/O error (also a full disk or a "
      "closed pipe), 4 internal error, 128+N killed by signal N.");
  return tool.run(argc, argv, [&](taifun::Log&) {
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
  });
}
