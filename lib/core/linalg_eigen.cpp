#include <Eigen/Eigenvalues>

#include "core/linalg.hpp"

namespace taifun::linalg {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  return es.eigenvalues();
}

RealEigen real_eigen(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
  return {es.eigenvalues(), es.eigenvectors()};
}

ComplexEigen complex_eigen(const Eigen::MatrixXcd& A, bool vectors) {
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(A, vectors);
  ComplexEigen r;
  r.values = es.eigenvalues();
  if (vectors) r.vectors = es.eigenvectors();
  return r;
}

SymmetricEigen generalized_symmetric_eigen(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  return {es.eigenvalues(), es.eigenvectors()};
}

}  // namespace taifun::linalg
