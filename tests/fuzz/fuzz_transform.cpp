// libFuzzer harness: the transform cache's reader (a kernel-transform file, transform-<key>.h5 of
// the cache). The bytes as an HDF5 image through io::read_transform (kind, schema version, the
// key text and its hash, the descriptive attributes against the key, both forms with their
// checksums and sizes) and, for the forms it accepts, what a cache hit then does with them
// (cache/policy.cpp): aero::CompressedTransform's constructor (its own
// consistency checks) and one evaluation of Q^(p) and dQ^/dp.
#include <complex>
#include <cstddef>
#include <cstdint>

#include "aero/potential/compressed_transform.hpp"
#include "fuzz_util.hpp"
#include "h5/hdf5.hpp"
#include "io/transform_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = taifun::io;
  taifun::fuzz::bound_hdf5(4.0 * 1024 * 1024);
  taifun::fuzz::expect_clean([&] {
    const io::File f = io::File::open_image(io::Bytes(data, data + size), "fuzz.h5");
    std::string text;
    const io::TransformForms forms = io::read_transform(f, &text);
    for (const taifun::aero::CompressedForm* form : {&forms.coarse, &forms.fine}) {
      const taifun::aero::CompressedTransform t(*form);
      // One evaluation costs n^2 rank + rank coefficients: bounded (the reader allows 1024
      // modes; the seeds have 2 and 4).
      const double n = t.n_modes();
      if (n * n * t.rank() + double(t.rank()) * t.coefficients() > 1e6) continue;
      Eigen::MatrixXcd q, dq;
      t.evaluate({0.05, 1.0}, q, &dq);
      (void)t.error_bound({0.05, 1.0});
    }
  });
  return 0;
}
