#pragma once
// Eigen's dense decompositions, each instantiated once in lib/core/linalg_*.cpp instead of in
// every file that uses one. Their templates are the costliest code TAIFUN compiles (BDCSVD alone
// took ~3 min per file under ASan + UBSan), and in the checked builds they are compiled without
// sanitizer instrumentation (CMakeLists.txt): Eigen's internals are not what those builds check,
// and the callers' own accesses to the results stay instrumented. Each function runs the same
// Eigen algorithm with the same options as the code it replaced, so results are bit-identical.
#include <Eigen/Core>

namespace taifun::linalg {

// A = U diag(singular_values) V^T with thin U (rows x k) and V (cols x k), k = min(rows, cols),
// singular values non-increasing (Eigen::BDCSVD, ComputeThinU | ComputeThinV).
struct ThinSvd {
  Eigen::MatrixXd U;
  Eigen::VectorXd singular_values;
  Eigen::MatrixXd V;
};
ThinSvd thin_svd(const Eigen::MatrixXd& A);

// The same for a complex matrix: A = U diag(singular_values) V^H (Eigen::JacobiSVD,
// ComputeThinU | ComputeThinV; small matrices: the moments of a contour integral).
struct ComplexThinSvd {
  Eigen::MatrixXcd U;
  Eigen::VectorXd singular_values;
  Eigen::MatrixXcd V;
};
ComplexThinSvd complex_thin_svd(const Eigen::MatrixXcd& A);

// Eigenvalues of a real square matrix, in Eigen::EigenSolver's order (no eigenvectors).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A);

// Eigenvalues and unit eigenvectors (columns) of a real square matrix (Eigen::EigenSolver with
// eigenvectors; the same eigenvalues, in the same order, as eigenvalues(A)).
struct RealEigen {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
RealEigen real_eigen(const Eigen::MatrixXd& A);

// Eigenvalues (and, with vectors, unit eigenvectors as columns) of a complex square matrix
// (Eigen::ComplexEigenSolver; `vectors` empty when not asked for).
struct ComplexEigen {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
ComplexEigen complex_eigen(const Eigen::MatrixXcd& A, bool vectors = true);

// K x = lambda M x with K symmetric and M symmetric positive definite: eigenvalues ascending,
// eigenvectors M-orthonormal as columns (Eigen::GeneralizedSelfAdjointEigenSolver, Ax_lBx).
struct SymmetricEigen {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};
SymmetricEigen generalized_symmetric_eigen(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M);

}  // namespace taifun::linalg
