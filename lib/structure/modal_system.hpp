#pragma once
// What the integrators and the linear stability analysis need of a structural model: the
// modal equations
//
//   M q'' + C q' + K q + f_nl(q) + f_aero = F
//
// as matrices, a load, a nonlinear force and a deflection bound (SUNDIALS/ARKODE style: the
// integrator sees the system, not the model behind it). structure::PlateModel implements it;
// another structural model (an orthotropic or laminated plate, a test oscillator) implements
// the same members and is marched (integrate::integrate), linearized (stability::eigenvalues,
// natural_frequencies) and tracked (stability::potential_flutter) unchanged. A system that is
// a panel also names its modal basis (panel_basis): the aerodynamic models read the mode
// shapes from it (aero/kinds.hpp), not from the structural model behind it.
#include <Eigen/Dense>

#include "modes/basis.hpp"

namespace taifun::structure {

class ModalSystem {
 public:
  virtual ~ModalSystem() = default;
  // Number of modal coordinates N.
  virtual int size() const = 0;
  // N x N mass, viscous damping and stiffness (pre-stress included) matrices, and the load F.
  virtual const Eigen::MatrixXd& mass() const = 0;
  virtual const Eigen::MatrixXd& damping() const = 0;
  virtual const Eigen::MatrixXd& stiffness() const = 0;
  virtual const Eigen::VectorXd& load() const = 0;
  // The stiffness without pre-stress: its lowest frequency sets the scale of the exponential
  // scheme's linear part (the floors below which a change of the aerodynamic operators does
  // not rebuild exp(h A), integrate/detail/exponential.cpp).
  virtual const Eigen::MatrixXd& reference_stiffness() const = 0;
  // The nonlinear force f_nl(q) (f resized to N; zero for a linear system). Called once or
  // more per step: must not allocate after the first call.
  virtual void nonlinear_force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const = 0;
  // An upper bound of the largest deflection |w/h| for the state q (the divergence check).
  virtual double deflection_bound(const Eigen::VectorXd& q) const = 0;
  // The modal basis of the deflection shapes on the panel, psi_k = X_m(xi) Y_n(eta) with
  // (m, n) = (basis.m_of(k), basis.n_of(k)); nullptr for a system that is no panel (a test
  // oscillator), which takes no aerodynamic model but 'none'.
  virtual const modes::Basis* panel_basis() const { return nullptr; }
};

// The surface integrals of a basis that the aerodynamics needs: the Gram matrix
// int psi_j psi_k (the mass matrix of the isotropic plate, eq. 3.22) and the slope operator
// int psi_j dpsi_k/dxi (piston theory's aerodynamic stiffness). The isotropic plate's own
// mass() and slope() are these matrices (structure::PlateModel builds them here).
// slope_eta = int psi_j dpsi_k/deta, the spanwise slope of yawed flow (aero/flow_direction.hpp;
// zero for the 2-D panel, whose Y = 1).
struct PanelOperators {
  Eigen::MatrixXd gram, slope, slope_eta;
};
PanelOperators panel_operators(const modes::Basis& basis);

}  // namespace taifun::structure
