#pragma once
// Modal damping: a damping ratio zeta_k for each natural mode of the panel (docs/input.md,
// "Damping"), the viscous matrix that gives exactly that ratio to every mode,
//   C = M Phi diag(2 zeta_k w_k) Phi^T M,   K Phi = M Phi diag(w_k^2),  Phi^T M Phi = I,
// so that Phi^T C Phi = diag(2 zeta_k w_k): the modal equation of mode k is
// eta'' + 2 zeta_k w_k eta' + w_k^2 eta = ..., the root of the free mode -zeta_k w_k +- i w_k
// sqrt(1 - zeta_k^2). NASTRAN's structural damping g (TABDMP1 TYPE G) is g = 2 zeta at resonance.
// K is the panel's linear stiffness with the pre-stress (the flat state); a mode with w_k^2 <= 0
// (statically unstable: beyond buckling) is not oscillatory and gets no modal damping.
#include <Eigen/Dense>
#include <vector>

namespace taifun::structure {

// zeta[k] for natural mode k + 1 (ascending frequency); modes beyond zeta.size() get none.
Eigen::MatrixXd modal_damping_matrix(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass,
                                     const std::vector<double>& zeta);

}  // namespace taifun::structure
