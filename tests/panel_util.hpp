#pragma once
// The plate of most tests: one spanwise mode (the 2-D panel when r = 0), nx streamwise modes.
#include "structure/plate.hpp"

namespace taifun::test {

inline structure::PlateSpec panel_spec(modes::Edge edges, double r, int nx, bool nonlinear) {
  structure::PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = edges;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = 1;
  s.nonlinear = nonlinear;
  return s;
}

}  // namespace taifun::test
