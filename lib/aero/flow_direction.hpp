#pragma once
// The direction of a yawed flow over the panel: `Flow angle` Lambda, degrees from the
// streamwise edge (x, the edge of length a) towards y. In the non-dimensional coordinates
// xi = x/a, eta = y/b (r = a/b) and time s = U t/a the convective derivative of the flow is
//   d/ds + cos(Lambda) d/dxi + r sin(Lambda) d/deta                 (docs/piston.md, eq. Y1)
// The legal range is [-90, 90]: a flow with cos(Lambda) < 0 runs from the edge xi = 1 to
// xi = 0, the mirror image x -> a - x of the flow at 180 - Lambda, and every edge condition
// of the panel is the same at both x edges, so the range covers every direction.
#include <Eigen/Core>

#include "modes/basis.hpp"
#include "structure/modal_system.hpp"

namespace taifun::aero {

inline constexpr double kMaxFlowAngle = 90.0;  // |Lambda| <= 90 degrees

// (cos Lambda, sin Lambda), exact at 0 and +-90 degrees (cos(pi/2) in floating point is 6e-17,
// which would put a spurious streamwise part into a spanwise flow).
struct FlowDirection {
  double c = 1.0, s = 0.0;
  bool streamwise() const { return s == 0.0; }  // Lambda = 0: today's operators, unchanged
};
// Error(Input, "Flow angle", ...) for a value that is not finite or outside [-90, 90].
FlowDirection flow_direction(double degrees);

// The slope operator along the flow, int psi_j (cos L dpsi_k/dxi + r sin L dpsi_k/deta)
// (eq. Y2 of docs/piston.md): structure::panel_operators' slope for Lambda = 0 exactly.
Eigen::MatrixXd flow_slope(const modes::Basis& basis, double degrees);
// The same from the basis's operators (structure::panel_operators) and r = a/b.
Eigen::MatrixXd flow_slope(const Eigen::MatrixXd& slope, const Eigen::MatrixXd& slope_eta,
                           double aspect_ratio, double degrees);

}  // namespace taifun::aero
