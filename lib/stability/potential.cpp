#include "stability/potential.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "structure/plate.hpp"

namespace taifun::stability {

using cd = std::complex<double>;

std::vector<cd> potential_roots(const structure::PlateModel& plate,
                                const aero::AdmittanceKernels& kernels, double lambda, double mu) {
  const int n = plate.size();
  const Eigen::MatrixXcd Minv = plate.mass().inverse().cast<cd>();
  const Eigen::MatrixXcd K = plate.stiffness().cast<cd>(), C = plate.damping().cast<cd>();
  const double c = std::sqrt(mu / lambda);  // p_s = p_tau sqrt(mu/lambda)
  const Eigen::VectorXd w = natural_frequencies(plate);
  std::vector<cd> roots;
  for (int k = 0; k < n; ++k) {
    cd p(0.0, w(k));
    for (int it = 0; it < 300; ++it) {
      // Freeze Q^ and the damping at p: p^2 + A = 0 with A = M^-1 (K + p C + lambda Q^).
      const Eigen::MatrixXcd A = Minv * (K + p * C + lambda * kernels.laplace(p * c));
      Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(A, false);
      cd best = p;
      double bd = 1e300;
      for (int j = 0; j < n; ++j)
        for (double sg : {1.0, -1.0}) {
          const cd r = cd(0, sg) * std::sqrt(es.eigenvalues()(j));
          if (std::abs(r - p) < bd) bd = std::abs(r - p), best = r;
        }
      const bool done = std::abs(best - p) < 1e-12 * std::abs(p);
      p = done ? best : 0.5 * (p + best);  // damped update: the map is only locally contracting
      if (done) break;
    }
    roots.push_back(p);
  }
  return roots;
}

OnsetResult potential_flutter_onset(const structure::PlateModel& plate,
                                    const aero::AdmittanceKernels& kernels, double mu,
                                    const OnsetOptions& options) {
  auto growth = [&](double lambda, double* freq) {
    const std::vector<cd> r = potential_roots(plate, kernels, lambda, mu);
    double g = -1e300;
    for (const cd& p : r)
      if (p.real() > g) g = p.real(), *freq = std::abs(p.imag());
    return g;
  };
  return find_onset(growth, options);
}

}  // namespace taifun::stability
