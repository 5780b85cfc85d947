#include "aero/flow_direction.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace taifun::aero {

FlowDirection flow_direction(double degrees) {
  if (!(std::isfinite(degrees) && std::abs(degrees) <= kMaxFlowAngle))
    throw Error(ErrorKind::Input, "Flow angle",
                fmt::format("must be in [-90, 90] degrees from the streamwise edge (got {})",
                            degrees));
  if (degrees == 0.0) return {1.0, 0.0};
  if (std::abs(degrees) == 90.0) return {0.0, std::copysign(1.0, degrees)};
  const double t = degrees * std::numbers::pi / 180.0;
  return {std::cos(t), std::sin(t)};
}

Eigen::MatrixXd flow_slope(const Eigen::MatrixXd& slope, const Eigen::MatrixXd& slope_eta,
                           double aspect_ratio, double degrees) {
  const FlowDirection d = flow_direction(degrees);
  if (d.streamwise()) return slope;
  // eq. Y2; the 2-D panel's slope_eta is zero (Y = 1, r = 0): the streamwise part remains.
  return d.c * slope + (aspect_ratio * d.s) * slope_eta;
}

Eigen::MatrixXd flow_slope(const modes::Basis& basis, double degrees) {
  const structure::PanelOperators ops = structure::panel_operators(basis);
  return flow_slope(ops.slope, ops.slope_eta, basis.aspect_ratio, degrees);
}

}  // namespace taifun::aero
