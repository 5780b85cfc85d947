#pragma once
// Aerodynamic models share one life cycle (OpenFAST style) so that the integrator drives any
// of them: init -> { force, commit } per step -> (output of their own data).
//
// The generalized aerodynamic force enters the modal equations as
//   M q'' + C q' + K q + f_nl(q) + f_aero = F,   f_aero = lambda Q(s)   (eq. 3.25, 3.34, 3.36)
// with Q the generalized pressure of eq. (3.34) in units of rho U^2 h / a.
#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>
#include <string_view>

namespace taifun::structure {
class ModalSystem;
}

namespace taifun::aero {

// Flow state seen by the panel; changes along a trajectory.
struct FlowState {
  double mach = 2.0;    // M [-]
  double lambda = 0.0;  // rho U^2 a^3 / D [-]
  double mu = 0.0;      // rho a / m [-]
};

class AeroModel {
 public:
  virtual ~AeroModel() = default;
  virtual std::string name() const = 0;
  // Called once before the first step with the initial state.
  virtual void init(const FlowState& flow, double tau0, const Eigen::VectorXd& q0,
                    const Eigen::VectorXd& qdot0) = 0;
  // New flow conditions (time-variable flow); the default keeps the model as initialised.
  virtual void set_flow(const FlowState& flow) = 0;
  virtual const FlowState& flow() const = 0;
  // f_aero at time tau for the current state (qdot = dq/dtau); memory models include their
  // stored past states. Must not allocate.
  virtual void force(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     Eigen::VectorXd& f) = 0;
  // The state at tau is accepted (end of a step); memory models store it.
  virtual void commit(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) = 0;
  // Instantaneous linear part f = Ks q + Cs qdot (exact for piston theory), for eigenvalues.
  virtual void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const = 0;
  // One line on what the model did during the run (for the log); "" when nothing to say.
  virtual std::string summary() const { return {}; }
};

// No aerodynamic load ('none'), for a system of system.size() modes.
std::unique_ptr<AeroModel> make_no_aero(const structure::ModalSystem& system);

// Piston theory, three forms (docs/piston.md). With V = W_xi + sqrt(mu/lambda) W_tau
// (= (a/h) (w_x + w_t/U)) and beta = sqrt(M^2 - 1):
//  Classical (thesis eq. 3.33): Delta p = rho U^2/M (w_x + w_t/U), generalized
//    f = lambda/M (S q + sqrt(mu/lambda) D q'),  S = int psi_j psi_k,xi,  D = int psi_j psi_k
//    (eq. 3.37, 3.38 without the 1/M that is kept in front).
//  Supersonic (quasi-steady supersonic theory, Dowell): Delta p = rho U^2/beta (w_x
//    + (M^2-2)/(M^2-1) w_t/U):  f = lambda/beta (S q + (M^2-2)/(M^2-1) sqrt(mu/lambda) D q').
//  ThirdOrder (Lighthill; Ashley-Zartarian): Delta p = rho U^2/M [v/U + (g+1)/4 M (v/U)^2
//    + (g+1)/12 M^2 (v/U)^3], v = U w_x + w_t, g the ratio of specific heats:
//    f = lambda/M int psi_j [V + (g+1)/4 M eps V^2 + (g+1)/12 M^2 eps^2 V^3],  eps = h/a.
//    Its linearization (linearization()) is the classical one; the rest is a force.
// Supersonic and ThirdOrder need M > 1 (Error(Input) naming `Piston theory`).
enum class PistonTheory { Classical, Supersonic, ThirdOrder };
// Every value, in the order of the input's `Piston theory` words.
inline constexpr std::array<PistonTheory, 3> kPistonTheories = {
    PistonTheory::Classical, PistonTheory::Supersonic, PistonTheory::ThirdOrder};
// "classical", "supersonic", "third-order" (the input's words; a switch without default).
std::string_view to_string(PistonTheory theory);

struct PistonOptions {
  PistonTheory theory = PistonTheory::Classical;
  double gamma = 1.4;            // ratio of specific heats (ThirdOrder)
  double thickness_ratio = 0.0;  // h/a (ThirdOrder: the nonlinear terms scale with w/a)
  // Flow angle Lambda, degrees in [-90, 90] from the x edge towards y (aero/flow_direction.hpp):
  // every form differentiates along the flow, W_xi -> cos L W_xi + r sin L W_eta (eq. Y1).
  double flow_angle = 0.0;
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// The linear coefficients (ks, cs) of f = ks S q + cs D q' at the flow (for all three forms,
// the third-order one's linear part). Error(Input) for M <= 1 with Supersonic / ThirdOrder.
void piston_coefficients(const PistonOptions& o, const FlowState& flow, double& ks, double& cs);

// Third-order pressure (Delta p / (rho U^2)) for a given v/U and M: the direct formula.
double third_order_pressure(double v_over_u, double mach, double gamma);

// Piston theory on the modal basis of a panel (structure::ModalSystem::panel_basis; its
// operators: structure::panel_operators). Error(Input) for a system that is no panel.
std::unique_ptr<AeroModel> make_piston(const structure::ModalSystem& system,
                                       const PistonOptions& options = {});

}  // namespace taifun::aero
