#include "stability/potential.hpp"

#include <cmath>

#include "aero/potential/compressed_transform.hpp"
#include "structure/plate.hpp"

namespace taifun::stability {

using cd = std::complex<double>;

Characteristic potential_characteristic(const structure::PlateModel& plate,
                                        const aero::KernelTransform& Q, double mu,
                                        TransformForm form) {
  const Eigen::MatrixXcd M = plate.mass().cast<cd>(), K = plate.stiffness().cast<cd>(),
                         C = plate.damping().cast<cd>();
  auto build = [M, K, C, mu](const auto& Qf) {
    return [M, K, C, &Qf, mu](double lambda, cd p, Eigen::MatrixXcd& T, Eigen::MatrixXcd& dT) {
      const double c = std::sqrt(mu / lambda);  // p_s = p_tau sqrt(mu/lambda)
      thread_local Eigen::MatrixXcd q, dq;
      Qf.evaluate(p * c, q, &dq);
      T = p * p * M + p * C + K + lambda * q;
      dT = 2.0 * p * M + C + (lambda * c) * dq;
    };
  };
  if (form == TransformForm::Exact) return build(Q);
  return build(Q.compressed());
}

FlutterResult potential_flutter(const structure::PlateModel& plate, const aero::KernelTransform& Q,
                                double mu, const TrackOptions& options, TransformForm form) {
  Eigen::VectorXd w;
  Eigen::MatrixXd phi;
  natural_modes(plate, w, phi);
  return track_roots(potential_characteristic(plate, Q, mu, form), w, phi, options);
}

std::vector<cd> potential_roots(const structure::PlateModel& plate,
                                const aero::AdmittanceKernels& kernels, double lambda, double mu) {
  const aero::KernelTransform Q(kernels);
  TrackOptions o;
  o.lambda_start = std::min(1.0, 0.5 * lambda);
  o.lambda_limit = lambda;
  o.locus = {lambda};
  o.stop_at_onset = false;
  const FlutterResult r = potential_flutter(plate, Q, mu, o);
  return r.locus.p.back();
}

OnsetResult potential_flutter_onset(const structure::PlateModel& plate,
                                    const aero::AdmittanceKernels& kernels, double mu,
                                    const OnsetOptions& options) {
  const aero::KernelTransform Q(kernels);
  TrackOptions o;
  o.lambda_start = options.start > 0 ? std::min(1.0, options.start) : 1.0;
  o.onset_from = options.start;
  o.lambda_limit = options.limit;
  o.rel_tolerance = std::min(options.rel_tolerance, 1e-9);
  const FlutterResult r = potential_flutter(plate, Q, mu, o);
  OnsetResult res;
  res.found = r.found;
  res.value = r.lambda_crit;
  res.frequency = r.frequency;
  res.evaluations = r.steps;
  return res;
}

}  // namespace taifun::stability
