// libFuzzer harness: the map-point reader (a point file of taifun-map, DIR/KEY.h5, read by
// `taifun-map gather` and `run` to reuse a point). The bytes as an HDF5 image through
// io::read_point_file, then what gather does with a point it read: its motion and status
// codes for the map's flag variables.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "h5/hdf5.hpp"
#include "io/map_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = taifun::io;
  taifun::fuzz::bound_hdf5(1.0 * 1024 * 1024);
  taifun::fuzz::expect_clean([&] {
    const io::File f = io::File::open_image(io::Bytes(data, data + size), "fuzz.h5");
    const io::PointResult r = io::read_point_file(f);
    (void)io::motion_code(r.motion);
    (void)io::status_code(r.status);
    (void)io::motion_from_code(io::motion_code(r.motion));
  });
  return 0;
}
