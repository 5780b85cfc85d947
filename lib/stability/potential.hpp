#pragma once
// Linear stability with the exact potential-flow aerodynamics in the Laplace domain (the
// p-method): roots p of det(p^2 M + p C + K + lambda Q^(p sqrt(mu/lambda))) = 0, with
// Q^ the generalized aerodynamic force of docs/potential-flow.md for q(s) = e^{ps}. This is
// independent of the time-domain convolution and is used to cross-check it.
//
// Q^ comes from aero::KernelTransform (the kernels evaluated once at the Gauss nodes), the
// roots from stability/tracking.hpp: each branch followed from i omega_k along lambda by a
// predictor-corrector continuation with Newton's method (docs/boundary.md).
#include <complex>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "stability/linear.hpp"
#include "stability/tracking.hpp"

namespace taifun::structure {
class ModalSystem;
}

namespace taifun::stability {

// Which form of Q^ the p-method evaluates: the compressed one (aero::CompressedTransform,
// Q.compressed(): a few microseconds per p, error bound stated there) or the exact node sum
// of KernelTransform (0.3-0.7 ms per p; kept for comparison: bench/stability_bench.cpp).
enum class TransformForm { Compressed, Exact };

// T(p; lambda) = p^2 M + p C + K + lambda Q^(p c), c = sqrt(mu/lambda), and dT/dp. The
// plate and the transform must outlive the returned function.
// `accuracy`: the compressed form serves where its error bound is below accuracy |Q^| (1e-8:
// the exact form's own accuracy, what Newton's method on a root needs; the certified onset's
// root counts need far less).
Characteristic potential_characteristic(const structure::ModalSystem& system,
                                        const aero::KernelTransform& Q, double mu,
                                        TransformForm form = TransformForm::Compressed,
                                        double accuracy = 1e-8);

// Whether potential_characteristic(..., Compressed, accuracy) serves Q^(q) from a compressed
// form (its error control: the coarse or the fine form's bound below accuracy |Q^|) rather than
// from the exact node sum. Builds the fine form on first need, as the characteristic does.
bool compressed_transform_holds(const aero::KernelTransform& Q, std::complex<double> q,
                                double accuracy = 1e-8);

// All branches tracked from options.lambda_start; the first onset above options.onset_from.
FlutterResult potential_flutter(const structure::ModalSystem& system,
                                const aero::KernelTransform& Q, double mu,
                                const TrackOptions& options,
                                TransformForm form = TransformForm::Compressed);

// One root per structural mode at lambda, ordered like the natural frequencies (branch k
// started from i omega_k, tracked from lambda = min(1, lambda/2) up to lambda).
std::vector<std::complex<double>> potential_roots(const structure::ModalSystem& system,
                                                  const aero::AdmittanceKernels& kernels,
                                                  double lambda, double mu);

// Smallest lambda >= options.start where the largest real part of the roots turns positive
// (options.start itself when it is unstable there).
OnsetResult potential_flutter_onset(const structure::ModalSystem& system,
                                    const aero::AdmittanceKernels& kernels, double mu,
                                    const OnsetOptions& options);

}  // namespace taifun::stability
