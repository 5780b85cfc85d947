// libFuzzer harness: the boundary-file reader (the HDF5 output of taifun-boundary,
// schemas/boundary.json: a boundary map over any grid, flutter modes, mode shapes, the root
// locus). The bytes as an HDF5 image through io::read_boundary_map (kind, map dimensions, every
// variable against its dimensions, then the values).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "io/boundary_file.hpp"
#include "h5/hdf5.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = taifun::io;
  taifun::fuzz::bound_hdf5(4.0 * 1024 * 1024);
  taifun::fuzz::expect_clean([&] {
    const io::File f = io::File::open_image(io::Bytes(data, data + size), "fuzz.h5");
    (void)io::read_boundary_map(f);
  });
  return 0;
}
