// libFuzzer harness: the bytes as an HDF5 file image (as open_input does for a pipe on stdin),
// through every reader of the library, whatever the file's kind: history (read_history, the
// case in /input, the oscillation analysis of taifun-analyze, the surface settings of
// taifun-surface), admittance (read_admittance), boundary (read_boundary_map), map point files
// (read_point_file of taifun-map), history and surface (file_kind, the text export of
// taifun-export). Analysis and study files have no reader in the library (they are read by h5py
// and xarray); their seeds exercise the refusal of the wrong kind by every reader.
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <streambuf>
#include <vector>

#include "analysis/analysis.hpp"
#include "fuzz_util.hpp"
#include "input/case.hpp"
#include "run/case_run.hpp"
#include "io/admittance_file.hpp"
#include "io/boundary_file.hpp"
#include "h5/hdf5.hpp"
#include "io/history_reader.hpp"
#include "io/map_file.hpp"
#include "io/text_export.hpp"
#include "surface/surface.hpp"

namespace {

// Discards the export's text, counting nothing: the export's reading is what is fuzzed.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

// Histories longer than this are not analysed (the analysis is linear in the length; the
// readers are what is fuzzed).
constexpr std::size_t kMaxAnalysedSteps = 100000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = taifun::io;
  using taifun::fuzz::expect_clean;
  expect_clean([&] {
    const io::File f = io::File::open_image(io::Bytes(data, data + size), "fuzz.h5");
    expect_clean([&] { (void)taifun::io::file_kind(f); });
    expect_clean([&] {
      const io::HistoryData h = io::read_history(f);
      const taifun::input::Case c = taifun::input::build_case(h.parameters);
      if (h.x.empty() || h.time.size() > kMaxAnalysedSteps) return;
      std::vector<double> w(h.time.size());
      for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.w(static_cast<Eigen::Index>(i), 0);
      (void)taifun::analysis::analyze(h.time, w, taifun::integrate::analysis_options(c));
    });
    expect_clean([&] {
      io::AdmittanceFileInfo info;
      (void)io::read_admittance(f, &info);
    });
    expect_clean([&] { (void)io::read_boundary_map(f); });
    expect_clean([&] {
      const taifun::surface::SurfaceSpec spec = taifun::surface::spec_from_history(f);
      spec.validate();
    });
    expect_clean([&] { (void)io::read_point_file(f); });
    expect_clean([&] {
      NullBuffer buffer;
      std::ostream out(&buffer);
      (void)taifun::io::export_text(f, out, {});
    });
  });
  return 0;
}
