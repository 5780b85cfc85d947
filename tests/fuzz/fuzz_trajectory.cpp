// libFuzzer harness: a trajectory file through the reader, the unit conversion and the
// interpolation (lib/trajectory). The first byte picks the layout: bits 0-3 the 1st line of data
// (1..16), bit 4 four columns (t, M, rho, p), bit 5 dimensional, bit 6 static pressure, bit 7
// Lagrange interpolation; the rest is the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.hpp"
#include "trajectory/trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned mode = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const int first_line = 1 + static_cast<int>(mode & 15u);
  const int columns = (mode & 16u) ? 4 : 3;
  taifun::fuzz::expect_clean([&] {
    namespace tr = taifun::trajectory;
    tr::Trajectory t = tr::parse(text, "fuzz.traj", first_line, columns);
    tr::Scaling s;
    // Panel data of the thesis' aluminium example (a = 0.5 m, h = 1.2 mm).
    s.dimensional = (mode & 32u) != 0 || columns == 4;
    s.static_pressure = (mode & 64u) != 0;
    s.edge_a = 0.5;
    s.bending_stiffness = 11.3;
    s.mass_per_area = 3.24;
    s.isentropic_exponent = 1.4;
    tr::apply(t, s);
    const auto kind = (mode & 128u) ? tr::Interpolation::Lagrange : tr::Interpolation::Linear;
    const double t0 = t.tau.front(), t1 = t.tau.back();
    for (int i = 0; i <= 16; ++i) {
      const double tau = t0 + (t1 - t0) * (i / 16.0);
      if (std::isfinite(tau)) (void)tr::at(t, tau, kind);
    }
  });
  return 0;
}
