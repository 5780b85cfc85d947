#pragma once
// Legacy column text (Tecplot / Gnuplot) of a history or a surface file (taifun-export).
//  history: one row per stored step: tau, w/h at each plot point, d(w/h)/dtau at each plot point;
//           with a header: TITLE, VARIABLES and one ZONE (I = steps, F = POINT).
//  surface: per frame an ordered zone of Nx x Ny rows "x y w" (x fastest; xi, eta in [0, 1]);
//           with a header: TITLE, VARIABLES = "x", "y", "w" and per frame
//           ZONE T = "tau = ...", I = Nx, J = Ny, F = POINT, SOLUTIONTIME = tau; without it the
//           frames are separated by two blank lines and the grid rows by one (gnuplot splot).
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "h5/hdf5.hpp"

namespace taifun::io {

struct ExportOptions {
  // Tecplot header: nullopt = the file's /input attribute "Write tecplot header" (default true).
  std::optional<bool> tecplot_header;
  int digits = 10;  // significant digits after the point (scientific notation)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// The kind of a TAIFUN file ("history", "surface"); throws Error(Input) for other files.
std::string file_kind(const File& f);
// Whether the header is written: the option, else /input "Write tecplot header", else true.
bool tecplot_header(const File& f, const ExportOptions& options);
// Writes the text of `f` to `out`; returns the number of data rows written.
std::uint64_t export_text(const File& f, std::ostream& out, const ExportOptions& options);

// Writes `path` through AtomicTextOutput (atomic, checked; "-" = stdout): `write` fills the
// stream; any lost byte is an Error(Io), the temporary is removed on failure.
void write_text_file(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace taifun::io
