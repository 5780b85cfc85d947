#pragma once
// The certified flutter onset (docs/boundary-method.md): the smallest lambda at which the
// linearized panel
//     T(p; lambda) x = 0,   T = p^2 M + p C + K + A(p; lambda)
// has a root with Re p > 0, found from EVERY root in a region at each lambda instead of by
// continuing the roots one by one:
//  - polynomial forms (piston theory, potential flow with mu = 0: A = Ka(lambda) + p Ca(lambda)):
//    the companion linearization and a dense eigen-solve give all 2n roots, exactly, without
//    iteration (with C = beta M, as for every plate here, the n x n eigenvalues z of
//    M^-1 (K + Ka) give them as the roots of p^2 + beta p + z);
//  - potential flow (A = lambda Q^(p sqrt(mu/lambda)), entire in p since the memory is finite):
//    the roots in Omega = {Re p > -sigma, |p| < R} are found by Newton's method from the last
//    lambda's roots and, where the count says some are missing, by Beyn's contour integrals on
//    sub-boxes; the argument principle (det T with the known roots divided out) counts them, and
//    the count must match: no root of Omega is unknown. R is a growth bound: outside the circle
//    |p| = R no root has Re p > -sigma (docs/boundary-method.md, "The region").
// The onset is bracketed on a lambda scan whose steps are limited by the roots' motion (so that a
// root cannot reach the axis, nor two roots meet, unseen within a step), then refined (Newton on
// the crossing root, or bisection on the count) and certified: no root in Re p > floor just
// below, at least one just above. Branch labels follow the eigenvectors (an assignment on the
// MAC matrix between lambdas), so a frequency crossing does not swap labels and a degenerate
// pair keeps two.
#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "stability/tracking.hpp"

namespace taifun::aero {
class KernelTransform;
}
namespace taifun::structure {
class ModalSystem;
}

namespace taifun::stability {

// What goes unstable at the onset: a complex pair (flutter), a real root through p = 0
// (divergence: static), or a root that grows already without flow (the structure alone).
enum class InstabilityKind { None = 0, Flutter = 1, Divergence = 2, UnstableWithoutFlow = 3 };
const char* to_string(InstabilityKind k);  // "none", "flutter", "divergence", ...

enum class CertificateMethod { None = 0, Companion = 1, ArgumentPrinciple = 2 };
const char* to_string(CertificateMethod m);

// How an onset was certified.
struct Certificate {
  CertificateMethod method = CertificateMethod::None;
  double lambda_below = 0;  // no root with Re p > floor here (all roots known: see method)
  double lambda_above = 0;  // at least unstable_above roots with Re p > floor here
  int unstable_above = 0;   // upper half-plane (real roots included)
  // Roots counted at lambda_below: 2n for the companion (every root of the degree-2n
  // polynomial det T); for the argument principle every root in Omega (both half-planes).
  int roots_counted = 0;
  double sigma = 0, radius = 0;  // Omega = {Re p > -sigma} and |p| < radius at lambda_below
  double floor = 0;              // "growing": Re p > floor = 1e-9 max(1, omega_n)
  int samples = 0;               // lambdas at which every root was certified
  long evaluations = 0;          // of T (argument principle) or dense eigen-solves (companion)
};

// The linearized panel for the certified onset: the structure (M, C, K and its natural modes)
// and the aerodynamic operator A(p; lambda).
class LinearPanel {
 public:
  virtual ~LinearPanel() = default;
  int size() const { return static_cast<int>(M_.rows()); }
  const Eigen::MatrixXd& mass() const { return M_; }
  const Eigen::MatrixXd& damping() const { return C_; }
  const Eigen::MatrixXd& stiffness() const { return K_; }
  // K phi = w2 M phi (w2 ascending; negative when the pre-stress buckles the panel), the
  // circular frequencies omega = sqrt(max(w2, 0)) and the M-orthonormal modes phi.
  const Eigen::VectorXd& stiffness_eigenvalues() const { return w2_; }
  const Eigen::VectorXd& omega() const { return omega_; }
  const Eigen::MatrixXd& phi() const { return phi_; }
  // true: A(p; lambda) = Ka(lambda) + p Ca(lambda) (a polynomial eigenproblem).
  virtual bool polynomial() const = 0;
  // Polynomial forms: the total stiffness and damping K + Ka, C + Ca at lambda.
  virtual void operators(double lambda, Eigen::MatrixXd& K, Eigen::MatrixXd& C) const;
  // T(p; lambda) and dT/dp (every form).
  virtual void evaluate(double lambda, std::complex<double> p, Eigen::MatrixXcd& T,
                        Eigen::MatrixXcd* dT) const;
  // The same to 1e-6 relative, for the root counts (the argument principle needs far less
  // than Newton's method on a root): potential flow then uses the exact node sums less often.
  virtual void evaluate_for_count(double lambda, std::complex<double> p, Eigen::MatrixXcd& T,
                                  Eigen::MatrixXcd* dT) const {
    evaluate(lambda, p, T, dT);
  }
  // false where evaluate at p would need the costly form of T (potential flow: the exact node
  // sum, where neither compressed form's error bound holds; it grows like e^{|Re q| s_max}).
  // Roots left of Omega are followed only where this is true (docs/boundary-method.md).
  virtual bool cheap_at(double /*lambda*/, std::complex<double> /*p*/) const { return true; }
  // Transcendental forms: the region Omega at lambda (docs/boundary-method.md).
  virtual double region_sigma(double lambda) const;
  virtual double region_radius(double lambda, double sigma) const;
  // Extra Newton starts (frequencies, with mode 1's shape) where the memory's roots are.
  virtual std::vector<double> extra_starts(double lambda) const;
  // The smallest lambda the scan starts at (polynomial forms: 0, the structure itself).
  virtual double first_lambda() const { return 0.0; }
  // Something about the model a user should know (e.g. negative aerodynamic damping), "" if not.
  virtual std::string note(double /*lambda*/) const { return {}; }

 protected:
  explicit LinearPanel(const structure::ModalSystem& system);
  Eigen::MatrixXd M_, C_, K_;
  Eigen::VectorXd w2_, omega_;
  Eigen::MatrixXd phi_;
};

// Piston theory (the run's own linearized operators of the form `piston`), at Mach number M.
std::unique_ptr<LinearPanel> piston_panel(const structure::ModalSystem& system, double mach,
                                          double mu, const aero::PistonOptions& piston = {});
// Potential flow with the kernels' transform Q (compressed, with its error control:
// stability/potential.hpp); mu = 0 is the polynomial form K + lambda Q^(0). Q must outlive it.
std::unique_ptr<LinearPanel> potential_panel(const structure::ModalSystem& system,
                                             const aero::KernelTransform& Q, double mu);

struct CertifiedOptions {
  // Onsets below lambda_from are not searched (0: from zero flow). When the panel is unstable
  // at lambda_from, the scan goes down by growth_factor to the start of that unstable range.
  double lambda_from = 0.0;
  double growth_factor = 1.15;
  double lambda_limit = 1e5;    // no onset below it: not found
  double rel_tolerance = 1e-9;  // the onset, relative in lambda
  double max_factor = 1.5;      // largest lambda step of the scan (ratio)
  std::vector<double> locus;    // lambdas of the root locus (ascending; empty: none)
  void validate() const;        // Error(Input, field, rule)
};

struct CertifiedOnset {
  bool found = false;  // an onset below lambda_limit (lambda_crit = 0: see kind and notes)
  double lambda_crit = 0;
  double frequency = 0;  // |Im p| of the critical root
  std::complex<double> p;
  Eigen::VectorXcd mode;  // the flutter mode, largest component 1 (real)
  // The branch label of the critical root (0-based): the natural mode (ascending frequency) its
  // root came from at lambda -> 0, or >= n for a root of the aerodynamic memory (in the order
  // found). At an exact coalescence (two roots meeting) the lower label of the pair.
  int branch = -1;
  InstabilityKind kind = InstabilityKind::None;
  std::vector<std::complex<double>> roots;  // every label's root at lambda_crit (NaN: none)
  RootLocus locus;                          // p[point][label] (NaN where a label has no root)
  Certificate certificate;
  int steps = 0;        // accepted lambdas of the scan
  int labels = 0;       // labels used (n structural, then the memory's roots)
  bool failed = false;  // the certificate could not be established: `reason` says why
  std::string reason;
  std::vector<std::string> notes;  // facts a user should read (negative aerodynamic damping ...)
};

// The first onset at or above options.lambda_from. Never throws for a well-posed panel: a
// point that cannot be certified comes back with failed = true and the reason.
CertifiedOnset certified_onset(const LinearPanel& panel, const CertifiedOptions& options);

// Every root of a polynomial panel at lambda (upper half-plane and real ones), with unit
// eigenvectors x (T x = 0) when `vectors`: for tests and the independent checks.
void polynomial_roots(const LinearPanel& panel, double lambda, std::vector<std::complex<double>>& p,
                      std::vector<Eigen::VectorXcd>* x = nullptr);

}  // namespace taifun::stability
