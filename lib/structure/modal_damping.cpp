#include "structure/modal_damping.hpp"

#include <algorithm>
#include <cmath>

#include "core/linalg.hpp"

namespace taifun::structure {

Eigen::MatrixXd modal_damping_matrix(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M,
                                     const std::vector<double>& zeta) {
  const Eigen::Index n = K.rows();
  if (zeta.empty() || n == 0) return Eigen::MatrixXd::Zero(n, n);
  const linalg::SymmetricEigen e = linalg::generalized_symmetric_eigen(K, M);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n && k < static_cast<Eigen::Index>(zeta.size()); ++k)
    d(k) = 2.0 * zeta[static_cast<std::size_t>(k)] * std::sqrt(std::max(e.values(k), 0.0));
  const Eigen::MatrixXd MPhi = M * e.vectors;
  Eigen::MatrixXd C = MPhi * d.asDiagonal() * MPhi.transpose();
  return 0.5 * (C + C.transpose());  // symmetric to round-off
}

}  // namespace taifun::structure
