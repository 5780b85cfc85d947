#pragma once
// Galerkin model of the von Kármán plate (thesis 3.1, eq. 3.4–3.25) in non-dimensional form:
//
//   M q'' + C q' + K q + f_nl(q) + f_aero = F                       (modal form of eq. 3.19)
//
// with xi = x/a, eta = y/b, r = a/b, W = w/h = sum_k q_k psi_k(xi, eta), tau = t sqrt(D/(m a^4)).
// Non-dimensional plate equation (multiply eq. 3.4 by a^4/(D h)):
//   W_xixixixi + 2 r^2 W_xixietaeta + r^4 W_etaetaetaeta + W_tautau + g W_tau
//     - [n_x W_xixi + r^2 n_y W_etaeta + 2 r n_xy W_xieta] + lambda P_aero = P_static
// where n_x = N_x a^2/D, n_y = N_y a^2/D, n_xy = N_xy a^2/D are the in-plane stress resultants.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "modes/basis.hpp"
#include "modes/beam_functions.hpp"

namespace taifun::structure {

// The basis (modes/basis.hpp: edges, r = a/b with exactly 0 the 2-D panel, modes_x, modes_y),
// by default 6 pinned streamwise modes of the 2-D panel, and the plate's own data.
struct PlateSpec : modes::Basis {
  PlateSpec() : modes::Basis{modes::Edge::Pinned, 0.0, 6, 1} {}
  double poisson = 0.33;                    // nu [-] (thesis appendix D)
  bool nonlinear = true;                    // von Kármán membrane forces
  bool immovable_edges = true;              // in-plane edge displacement zero in the mean
  double prestress_x = 0.0;                 // R_x = N_x0 a^2 / D [-], tension positive
  double prestress_y = 0.0;                 // R_y = N_y0 a^2 / D [-], tension positive
  double pressure = 0.0;                    // P = dp a^4/(D h) [-], positive pushes +w
  double damping = 0.0;                     // g: viscous term g W_tau, i.e. C = g M [-]
  int stress_terms_x = 0;                   // Airy basis size in xi (0 = automatic)
  int stress_terms_y = 0;                   // Airy basis size in eta (0 = automatic)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") naming the first bad field: the
  // basis (modes::Basis::validate), poisson in (-1, 0.5), every load and coefficient finite,
  // stress terms >= 0.
  void validate() const;
};

// The bending stiffness D = E h^3 / (12 (1 - nu^2)) [N m] of the isotropic plate (eq. 3.5),
// from Young's modulus E [Pa], the thickness h [m] and Poisson's ratio nu.
double bending_stiffness(double youngs_modulus, double thickness, double poisson);

// A bound of the plate's longest natural period without pre-stress, per unit tau: 2 pi over
// the lowest pinned bending frequency pi^2 (1 + r^2) of the isotropic plate (clamped edges
// only raise it). The analysed run's cap counts its `Stop analysis at` cycles in it.
double longest_period_bound(const PlateSpec& spec);

struct ModeIndex {
  int m;  // streamwise index (1-based)
  int n;  // spanwise index (1-based)
};

class PlateModel {
 public:
  explicit PlateModel(const PlateSpec& spec);

  const PlateSpec& spec() const { return spec_; }
  int size() const { return static_cast<int>(index_.size()); }
  // Global ordering: k = (n-1) * modes_x + (m-1), streamwise index fastest.
  const std::vector<ModeIndex>& index() const { return index_; }
  modes::Family family_x() const { return fx_; }
  modes::Family family_y() const { return fy_; }

  // Linear operators (row = test function j, column = mode k).
  const Eigen::MatrixXd& mass() const { return M_; }  // int psi_j psi_k       (eq. 3.22)
  const Eigen::MatrixXd& stiffness() const {
    return K_;
  }  // int psi_j del^4 psi_k (eq. 3.23)
     //   + pre-stress terms
  const Eigen::MatrixXd& bending_stiffness() const { return Kb_; }  // without pre-stress
  const Eigen::MatrixXd& damping() const { return C_; }             // g M
  const Eigen::VectorXd& load() const { return F_; }                // P int psi_j
  // int psi_j d(psi_k)/dxi: the slope operator of piston theory (eq. 3.37 without 1/M).
  const Eigen::MatrixXd& slope() const { return A_; }
  // int psi_j,xi psi_k,xi and int psi_j,eta psi_k,eta (membrane stretching, pre-stress).
  const Eigen::MatrixXd& stretch_x() const { return Gx_; }
  const Eigen::MatrixXd& stretch_y() const { return Gy_; }

  // Cubic membrane force f_j = sum_{m, k<=l} T(j*N+m, pair(k,l)) q_m q_k q_l.
  bool has_nonlinear() const { return spec_.nonlinear && T_.size() > 0; }
  void nonlinear_force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const;
  const Eigen::MatrixXd& nonlinear_tensor() const { return T_; }
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  int stress_terms_x() const { return sx_; }
  int stress_terms_y() const { return sy_; }

  // Deflection w/h at (xi, eta) for modal coordinates q.
  double deflection(const Eigen::VectorXd& q, double xi, double eta) const;
  // Row vector phi with w/h = phi . q at (xi, eta).
  Eigen::RowVectorXd shape_row(double xi, double eta) const;
  // sum_k |q_k| max|psi_k|: an upper bound of max |w/h| over the panel.
  double deflection_bound(const Eigen::VectorXd& q) const;

 private:
  void build_linear();
  void build_nonlinear();

  PlateSpec spec_;
  modes::Family fx_, fy_;
  std::vector<ModeIndex> index_;
  Eigen::MatrixXd M_, K_, Kb_, C_, A_, Gx_, Gy_;
  Eigen::VectorXd F_;
  Eigen::VectorXd maxabs_;
  Eigen::MatrixXd T_;  // (N*N) x npairs
  std::vector<std::pair<int, int>> pairs_;
  int sx_ = 0, sy_ = 0;
  // per-call work buffers (nonlinear_force is called once per step)
  mutable Eigen::VectorXd pq_, tq_;
};

}  // namespace taifun::structure
