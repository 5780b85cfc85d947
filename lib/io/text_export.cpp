#include "io/text_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

#include "core/error.hpp"
#include "core/signals.hpp"
#include "h5/output.hpp"
#include "io/detail/layout_check.hpp"
#include "io/history_check.hpp"

namespace taifun::io {

namespace {

constexpr std::uint64_t kBlock = 1024;

std::string title_of(const File& f, const char* what) {
  return fmt::format("TAIFUN {} ({})", what, f.file_name());
}

void require(const File& f, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (!f.exists(n))
      throw Error(ErrorKind::Input, f.file_name() + ":/" + n, "missing in the file");
}

std::uint64_t export_history(const File& f, std::ostream& out, bool header, int digits) {
  require(f, {"time", "x", "w", "wdot"});
  check_history(f);  // the validation of every history reader
  const Dataset time = f.open_dataset("time"), w = f.open_dataset("w"), wd = f.open_dataset("wdot");
  const std::vector<double> x = f.open_dataset("x").read_doubles();
  const std::uint64_t rows = time.dims().at(0), P = x.size();
  const Dims wdims = w.dims(), wddims = wd.dims();
  if (wdims.size() != 2 || wdims[1] != P || wdims[0] < rows || wddims != wdims)
    throw Error(ErrorKind::Input, f.file_name() + ":/w", "expected w and wdot of [time, x]");
  fmt::memory_buffer buf;
  if (header) {
    fmt::format_to(std::back_inserter(buf), "TITLE = \"{}\"\nVARIABLES = \"tau\"",
                   title_of(f, "time history"));
    for (std::uint64_t i = 0; i < P; ++i)
      fmt::format_to(std::back_inserter(buf), ", \"w/h(xi={:.4g})\"", x[i]);
    for (std::uint64_t i = 0; i < P; ++i)
      fmt::format_to(std::back_inserter(buf), ", \"dw/dtau(xi={:.4g})\"", x[i]);
    fmt::format_to(std::back_inserter(buf), "\nZONE T = \"history\", I = {}, F = POINT\n", rows);
  }
  for (std::uint64_t first = 0; first < rows; first += kBlock) {
    const std::uint64_t n = std::min(kBlock, rows - first);
    const std::vector<double> t = time.read_rows(first, n), wv = w.read_rows(first, n),
                              wdv = wd.read_rows(first, n);
    for (std::uint64_t r = 0; r < n; ++r) {
      fmt::format_to(std::back_inserter(buf), "{:.{}e}", t[r], digits);
      for (std::uint64_t i = 0; i < P; ++i)
        fmt::format_to(std::back_inserter(buf), " {:.{}e}", wv[r * P + i], digits);
      for (std::uint64_t i = 0; i < P; ++i)
        fmt::format_to(std::back_inserter(buf), " {:.{}e}", wdv[r * P + i], digits);
      buf.push_back('\n');
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
    if (!out) break;  // a write error (full disk, closed pipe): reported by the writer
    throw_if_interrupted();
  }
  return rows;
}

std::uint64_t export_surface(const File& f, std::ostream& out, bool header, int digits) {
  require(f, {"time", "x", "y", "w"});
  check_dimensions(f, surface_layout());
  const Dataset time = f.open_dataset("time"), w = f.open_dataset("w");
  const std::vector<double> x = f.open_dataset("x").read_doubles(),
                            y = f.open_dataset("y").read_doubles();
  const std::uint64_t frames = time.dims().at(0), nx = x.size(), ny = y.size();
  const Dims wdims = w.dims();
  if (wdims.size() != 3 || wdims[1] != ny || wdims[2] != nx || wdims[0] < frames)
    throw Error(ErrorKind::Input, f.file_name() + ":/w", "expected w of [time, y, x]");
  fmt::memory_buffer buf;
  if (header)
    fmt::format_to(std::back_inserter(buf), "TITLE = \"{}\"\nVARIABLES = \"x\", \"y\", \"w\"\n",
                   title_of(f, "surface deflection"));
  const std::uint64_t block =
      std::max<std::uint64_t>(1, kBlock * 64 / std::max<std::uint64_t>(1, nx * ny));
  std::uint64_t rows = 0;
  for (std::uint64_t first = 0; first < frames; first += block) {
    const std::uint64_t n = std::min(block, frames - first);
    const std::vector<double> t = time.read_rows(first, n), wv = w.read_rows(first, n);
    for (std::uint64_t r = 0; r < n; ++r) {
      if (header)
        fmt::format_to(
            std::back_inserter(buf),
            "ZONE T = \"tau = {:.8g}\", I = {}, J = {}, F = POINT, SOLUTIONTIME = {:.17g}\n", t[r],
            nx, ny, t[r]);
      else if (first + r > 0)
        buf.append(std::string_view("\n\n"));
      const double* frame = wv.data() + r * nx * ny;
      for (std::uint64_t j = 0; j < ny; ++j) {
        if (!header && j > 0) buf.push_back('\n');
        for (std::uint64_t i = 0; i < nx; ++i)
          fmt::format_to(std::back_inserter(buf), "{:.{}e} {:.{}e} {:.{}e}\n", x[i], digits, y[j],
                         digits, frame[j * nx + i], digits);
      }
      rows += nx * ny;
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
      if (!out) return rows;  // a write error: reported by the writer
    }
    throw_if_interrupted();
  }
  return rows;
}

}  // namespace

std::string file_kind(const File& f) {
  const std::string kind = f.has_attr("taifun_file_kind") ? f.string_attr("taifun_file_kind") : "";
  if (kind != "history" && kind != "surface")
    throw Error(ErrorKind::Input, f.file_name(),
                kind.empty()
                    ? std::string("not a TAIFUN history or surface file (no taifun_file_kind)")
                    : fmt::format("not a TAIFUN history or surface file (taifun_file_kind = '{}')",
                                  kind));
  return kind;
}

bool tecplot_header(const File& f, const ExportOptions& options) {
  if (options.tecplot_header) return *options.tecplot_header;
  if (f.exists("input")) {
    const Group in = f.open_group("input");
    if (in.has_attr("Write tecplot header"))
      return in.string_attr("Write tecplot header") != ".false.";
  }
  return true;
}

// 17 digits after the point already hold every double exactly (round trip); 0 would print the
// mantissa's leading digit only.
void ExportOptions::validate() const {
  if (digits < 1 || digits > 17)
    throw Error(ErrorKind::Input, "--digits", fmt::format("must be 1..17 (got {})", digits));
}

std::uint64_t export_text(const File& f, std::ostream& out, const ExportOptions& options) {
  options.validate();
  const std::string kind = file_kind(f);
  const bool header = tecplot_header(f, options);
  const int digits = options.digits;
  return kind == "history" ? export_history(f, out, header, digits)
                           : export_surface(f, out, header, digits);
}

void write_text_file(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicTextOutput out(path);
  write(out.stream());
  out.commit();
}

}  // namespace taifun::io
