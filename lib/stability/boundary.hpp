#pragma once
// The linear flutter boundary lambda_crit(M) of a case (the lambda_crit* curves of thesis
// Fig. 5.17-5.21): for each Mach number the smallest lambda at which the linearized panel
// (membrane forces off) has a growing root, with the case's aerodynamic model --
// eigenvalues for piston theory (stability/linear.hpp), the p-method with the exact kernels
// for potential flow (stability/potential.hpp). Structural damping, pre-stress and aspect
// ratio are the case's; mu is the case's (or `mu` per point).
#include <vector>

#include "input/case.hpp"

namespace taifun::stability {

struct BoundaryPoint {
  double mach = 0;
  double lambda_crit = 0;  // 0 when not found below the limit
  double frequency = 0;    // |Im p| of the critical root (rad per unit tau)
  bool found = false;
  // p-method root iterations that ran away (|p| > 10 x the highest natural frequency, or not
  // finite) during the scan; such roots are left out of the growth rate, so a point with
  // failures is a lower confidence result (the tool warns).
  int root_failures = 0;
};

struct BoundaryOptions {
  double lambda_start = 1.0;    // first lambda of the scan (must be stable)
  double growth_factor = 1.15;  // geometric scan: lambda x this until a root grows
  double lambda_limit = 1e5;    // give up above
  double rel_tolerance = 1e-4;  // bisection tolerance on lambda (relative)
  // Mach numbers after the first start their scan at 1/1.3 of the previous boundary (going
  // down while that is unstable): the smallest boundary above that start is found.
};

// Error(Input) for aerodynamic model 'none' or M <= 1 with potential flow (naming the value).
std::vector<BoundaryPoint> flutter_boundary(const input::Case& c, const std::vector<double>& machs,
                                            const BoundaryOptions& options = {});

}  // namespace taifun::stability
