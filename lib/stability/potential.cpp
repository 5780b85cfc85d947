#include "stability/potential.hpp"

#include <cmath>

#include "aero/potential/compressed_transform.hpp"
#include "structure/modal_system.hpp"

namespace taifun::stability {

using cd = std::complex<double>;


Characteristic potential_characteristic(const structure::ModalSystem& plate,
                                        const aero::KernelTransform& Q, double mu,
                                        TransformForm form, double accuracy) {
  // Real structural matrices: complex scalar x real matrix costs half of complex x complex.
  const Eigen::MatrixXd M = plate.mass(), K = plate.stiffness(), C = plate.damping();
  if (form == TransformForm::Exact)
    return [M, K, C, &Q, mu](double lambda, cd p, Eigen::MatrixXcd& T, Eigen::MatrixXcd& dT) {
      const double c = std::sqrt(mu / lambda);  // p_s = p_tau sqrt(mu/lambda)
      thread_local Eigen::MatrixXcd q, dq;
      Q.evaluate(p * c, q, &dq);
      T = p * p * M + p * C + K + lambda * q;
      dT = 2.0 * p * M + C + (lambda * c) * dq;
    };
  const aero::CompressedTransform& Qc = Q.compressed();
  return [M, K, C, &Q, &Qc, mu, accuracy](double lambda, cd p, Eigen::MatrixXcd& T,
                                          Eigen::MatrixXcd& dT) {
    const double c = std::sqrt(mu / lambda);
    thread_local Eigen::MatrixXcd q, dq;
    Qc.evaluate(p * c, q, &dq);
    // Error control: the compressed form only where its bound is below `accuracy` of |Q^|
    // (1e-8 by default: the exact form's own accuracy); elsewhere the fine compressed form (100 x tighter
    // tolerance, built on first need) where its bound is, and the exact node sum where neither
    // is. The bound grows like e^{|Re p| s_max}: strongly damped roots at low supersonic Mach
    // numbers (s_max = 21 at M = 1.05, where the 2-D kernels' s_max singularity also makes the
    // bound loose) get the exact form, most evaluations of the other cases the coarse one. The
    // fine form keeps the rest off the exact form, whose rule for a new |Im p| costs 40 ms of
    // kernel evaluations (appendix D: one scout iterate at p_s = -1.55 + 111 i).
    const double limit = accuracy * q.norm();
    if (Qc.error_bound(p * c) > limit) {
      const aero::CompressedTransform& Qf = Q.compressed_fine();
      if (Qf.error_bound(p * c) <= limit)
        Qf.evaluate(p * c, q, &dq);
      else
        Q.evaluate(p * c, q, &dq);
    }
    T = p * p * M + p * C + K + lambda * q;
    dT = 2.0 * p * M + C + (lambda * c) * dq;
  };
}

bool compressed_transform_holds(const aero::KernelTransform& Q, cd q, double accuracy) {
  const aero::CompressedTransform& Qc = Q.compressed();
  thread_local Eigen::MatrixXcd v;
  Qc.evaluate(q, v, nullptr);
  const double limit = accuracy * v.norm();
  return Qc.error_bound(q) <= limit || Q.compressed_fine().error_bound(q) <= limit;
}

FlutterResult potential_flutter(const structure::ModalSystem& plate, const aero::KernelTransform& Q,
                                double mu, const TrackOptions& options, TransformForm form) {
  Eigen::VectorXd w;
  Eigen::MatrixXd phi;
  natural_modes(plate, w, phi);
  // Scouts also from the memory's own roots: a finite memory of length s_max has roots near
  // p_s = 2 pi k i / s_max (one oscillation per memory length), p_tau = p_s / sqrt(mu/lambda).
  // The transonic dip's flutter is the first of them (2-D pinned, mu = 0.1: p_s s_max = 6.2,
  // 6.5, 6.7 at M = 1.05, 1.03, 1.02, frequencies 4.18, 2.45, 1.52 in tau, far below omega_1 =
  // 9.87); from the natural modes alone the scouts found it only along some continuation paths
  // (M = 1.05: from 1 of 5 lambda_start values; M = 1.03: from none, the onset 195.5 instead of
  // 16.57; StabilityPmethod.OnsetDoesNotDependOnTheStart, docs/boundary.md).
  TrackOptions o = options;
  const double s_max = Q.memory_length(), wmax = w.maxCoeff();
  o.scout_frequencies = [s_max, mu, wmax](double lambda) {
    constexpr double kTwoPi = 6.283185307179586;
    std::vector<double> f;
    if (const double om = kTwoPi / (s_max * std::sqrt(mu / lambda)); om < wmax) f.push_back(om);
    return f;
  };
  return track_roots(potential_characteristic(plate, Q, mu, form), w, phi, o);
}

std::vector<cd> potential_roots(const structure::ModalSystem& plate,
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

OnsetResult potential_flutter_onset(const structure::ModalSystem& plate,
                                    const aero::AdmittanceKernels& kernels, double mu,
                                    const OnsetOptions& options) {
  options.validate();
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
