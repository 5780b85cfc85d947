#pragma once
// Linear stability with the exact potential-flow aerodynamics in the Laplace domain (the
// p-method): roots p of det(p^2 M + p C + K + lambda Q^(p sqrt(mu/lambda))) = 0, with
// Q^ the generalized aerodynamic force of docs/potential-flow.md for q(s) = e^{ps}. This is
// independent of the time-domain convolution and is used to cross-check it.
#include <complex>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "stability/linear.hpp"

namespace taifun::structure {
class PlateModel;
}

namespace taifun::stability {

// One root per structural mode, followed from p = i omega_k by fixed-point iteration on the
// aerodynamic matrix; ordered like the natural frequencies.
std::vector<std::complex<double>> potential_roots(const structure::PlateModel& plate,
                                                  const aero::AdmittanceKernels& kernels,
                                                  double lambda, double mu);

// Smallest lambda >= options.start where the largest real part of the roots turns positive.
OnsetResult potential_flutter_onset(const structure::PlateModel& plate,
                                    const aero::AdmittanceKernels& kernels, double mu,
                                    const OnsetOptions& options);

}  // namespace taifun::stability
