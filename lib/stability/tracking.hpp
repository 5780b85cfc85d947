#pragma once
// Root tracking of the linear panel along lambda (the p-method's roots, and piston theory's
// eigenvalues through the same interface): the roots p of
//     T(p; lambda) x = 0,   T = p^2 M + p C + K + (aerodynamic operator at lambda, p),
// one branch per structural mode, started at p = i omega_k with the natural mode phi_k and
// followed by continuation in lambda: a secant predictor for (p, x) from the two previous
// accepted points, then Newton's method on (x, p) with the normalization v^H x = 1 (quadratic
// convergence, derivative dT/dp). A step is accepted only when every branch passes the
// branch-safety checks (predictor-corrector rules, not nearest-eigenvalue matching):
//   - Newton converged within a few iterations from the prediction,
//   - the correction |p - p_pred| is small against the distance to every other branch's
//     prediction (so a root cannot jump to a neighbour's branch),
//   - the eigenvector stays close to the predicted one (MAC, modal assurance criterion),
//   - no two branches converged to the same root;
// otherwise the step is halved. The onset is the first lambda at which a branch's growth
// rate Re p crosses zero, refined on that branch by a bracketed secant (Illinois) iteration.
#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <vector>

namespace taifun::stability {

// T(p; lambda) and dT/dp (n x n). Called many times: it must be cheap.
using Characteristic = std::function<void(double lambda, std::complex<double> p,
                                          Eigen::MatrixXcd& T, Eigen::MatrixXcd& dT)>;

struct TrackOptions {
  double lambda_start = 1.0;    // first lambda (the roots are found from i omega_k there)
  double lambda_limit = 1e5;    // give up above
  double onset_from = 0.0;      // onsets below this are ignored (0: lambda_start); a branch
                                // unstable at onset_from gives the onset onset_from itself
  double max_factor = 1.5;      // largest continuation step, lambda_next / lambda
  double rel_tolerance = 1e-9;  // onset refinement, relative in lambda
  // Root locus: lambdas (ascending) at which every branch is recorded; the tracking runs to
  // the last of them even past the onset. Empty: the accepted continuation points up to the
  // onset are recorded instead.
  std::vector<double> locus;
  bool stop_at_onset = true;  // false: track to lambda_limit / the last locus point anyway
  // Scouts for roots no structural branch holds (the aerodynamic memory's, tracking.cpp);
  // off for piston theory, whose quadratic eigenproblem has exactly the n structural ones.
  bool scouts = true;
  // More scout starts (i omega, phi_1) at lambda, besides the natural modes': the p-method of
  // potential flow starts from the frequencies of the memory's own roots (potential.cpp). A
  // root found from them becomes a branch only when lightly damped (-Re p < 0.3 |p|).
  std::function<std::vector<double>(double lambda)> scout_frequencies;
  // true: a scout is abandoned only within 1e-5 of a held root, not one iteration earlier on
  // the quadratic model (tracking.cpp): the tracker as it was before the compressed transform
  // (appendix D: 1501 instead of 1353 evaluations, the same roots), for the benchmark.
  bool confirm_convergence = false;
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

struct RootLocus {
  std::vector<double> lambda;                        // [point]
  std::vector<std::vector<std::complex<double>>> p;  // [point][branch]
};

struct FlutterResult {
  bool found = false;              // a branch crossed Re p = 0 below lambda_limit
  bool unstable_at_start = false;  // a branch grows already at lambda_start (>= onset_from)
  double lambda_crit = 0;          // the crossing (onset_from when unstable there)
  double frequency = 0;            // |Im p| there (rad per unit tau)
  int branch = -1;                 // branch index (0-based) = natural mode it started from
  std::complex<double> p;          // the root at the crossing
  Eigen::VectorXcd mode;           // flutter mode, modal amplitudes: max |x_k| = 1, real
  std::vector<std::complex<double>> roots;  // every branch at lambda_crit (or the last lambda)
  RootLocus locus;
  // Branches beyond the n structural ones: roots found by the scouts (no structural branch
  // holds them: roots of the aerodynamic memory), in the order found; the entry is the mode
  // whose start (i omega_k, phi_k) led Newton's method to it. Branch index n + j.
  std::vector<int> found_by_scout;
  int failures = 0;  // steps accepted at the smallest step without passing the checks
  int dropped = 0;   // roots the scouts added that could not be followed (tracking.cpp)
  int steps = 0, rejected = 0, newton_iterations = 0;
  // Calls of the characteristic function (each one Q^ and dQ^/dp), and those of the scouts.
  long evaluations = 0, scout_evaluations = 0;
};

// Tracks all n branches of T from lambda_start (omega, phi: natural frequencies and modes,
// M-orthonormal, ascending). Error(Numeric) when a branch cannot be found at
// lambda_start.
FlutterResult track_roots(const Characteristic& T, const Eigen::VectorXd& omega,
                          const Eigen::MatrixXd& phi, const TrackOptions& options);

// Normalized so that the largest component is 1 (real): the flutter mode's convention.
Eigen::VectorXcd normalize_mode(const Eigen::VectorXcd& x);

// Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2), in [0, 1].
double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

}  // namespace taifun::stability
