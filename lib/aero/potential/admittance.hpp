#pragma once
// Linearized-potential (exact unsteady supersonic) generalized aerodynamic force of a
// rectangular panel, in the admittance form of thesis eq. (3.36):
//
//   Q_j(s) = sum_i [ S_ji q_i(s) + D_ji q_i'(s)
//                    + int_0^s ( H_ji(s-sigma) q_i(sigma) + I_ji(s-sigma) q_i'(sigma) ) dsigma ]
//
// row j = test function, column i = mode, s = U t / a, q' = dq/ds.  S, D are exactly the
// piston-theory matrices (1/M) int psi_i,xi psi_j and (1/M) int psi_i psi_j (the indicial
// response at s = 0+); H, I are the memory kernels, real, zero at s = 0 and identically
// zero for s >= s_max = M/(M-1).  Derivation and formulas: docs/potential-flow.md.
//
// Kernels are evaluated in physical space through the ring representation
//   J0(kappa c) = (1/2pi) int_0^2pi exp(i c (alpha cos th + r gamma sin th)) dth,
// which turns the wavenumber integrals of eq. (3.39)/(3.40) into one integral over the
// angle th of closed-form mode cross-correlations (lib/aero/potential/detail/correlation.hpp).
#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "aero/potential/detail/correlation.hpp"
#include "modes/basis.hpp"

namespace taifun::aero {

class CompressedTransform;  // aero/potential/compressed_transform.hpp

// The panel's modes (the basis: edges, r = a/b, modes_x, modes_y; modes_y must be 1 when
// r == 0) and the flow and time grid of the table.
struct AdmittanceSpec : modes::Basis {
  double mach = 2.0;  // M > 1
  // Flow angle Lambda, degrees in [-90, 90] from the x edge towards y (aero/flow_direction.hpp;
  // docs/potential-flow.md section 6): the ring's centre moves along (cos L, r sin L) in
  // (xi, eta). 0: the flow along x (section 2). A yawed flow needs a 3-D panel (r > 0).
  double flow_angle = 0.0;
  double ds = 0.01;
  // number of steps; 0 = automatic, ceil(s_max/ds) (the last row, s >= s_max, is exactly
  // zero).  A positive value must satisfy nsteps*ds >= s_max, otherwise Error(Input).
  int nsteps = 0;
};

// Accuracy of the angle quadrature.  Each kernel value is an integral over th in [0, pi]
// split at every point where the integrand is not analytic (v = 1, |w| = 1); on each
// piece a Gauss-Legendre rule with
//   n = min_points + ceil(points_per_radian * phase)   (capped at max_points)
// nodes is used, phase = total phase of the highest harmonic of the integrand over the
// piece (so the error decays exponentially).  How measured: the defaults agree with the
// refined setting min_points = 64, points_per_radian = 2 to 5e-15 relative (max |diff| /
// max |kernel|) for M in {1.05, 1.2, 2, 5}, r in {0, 0.5, 1, 3}, both edge kinds, 12 x 3
// modes (tests/potential_admittance_test.cpp, QuadratureConverged), and with independent
// wavenumber integrals to 1e-9 (KernelsMatchWavenumberIntegrals2D, limited by the
// reference) -- far below the 1e-6 goal.
struct AccuracyOptions {
  int min_points = 20;
  double points_per_radian = 0.6;
  int max_points = 2000;
  int threads = 2;  // worker threads for the table (0 = std::thread::hardware_concurrency)
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// The defining fields of a table, listed once (modes/basis.hpp): mach, the basis (aspect_ratio,
// edges, nx, ny: identity), ds and nsteps (resolution). The admittance cache key text and file
// attributes (io/admittance_file.hpp), the mismatch message of a given table and the kernel
// transform's key (its identity fields: io/transform_file.hpp, stability::TransformCache) are
// generated from it. A field added to AdmittanceSpec but not here fails to compile.
const std::vector<modes::SpecField<AdmittanceSpec>>& admittance_fields();
// The accuracy options that change the values (part of the cache key; `threads` does not).
const std::vector<modes::SpecField<AccuracyOptions>>& accuracy_fields();
// "mach=...\naspect_ratio=...\nedges=...\nnx=...\nny=...\n": the identity of a spec (what a
// kernel transform depends on); equal texts are equal physics.
std::string admittance_identity(const AdmittanceSpec& spec);

struct AdmittanceTable {
  AdmittanceSpec spec;       // with nsteps filled in
  Eigen::MatrixXd S, D;      // n x n, n = nx*ny, S_ji = (1/M) int psi_i,xi psi_j
  std::vector<double> s;     // s_i = i*ds, i = 0..nsteps
  std::vector<double> H, I;  // [i][j][k] row-major: kernel at s_i, row j, column k
  double s_max = 0.0;        // M/(M-1): H = I = 0 for s >= s_max

  int n_modes() const { return spec.size(); }
  int n_steps() const { return spec.nsteps; }
  double h(int step, int j, int k) const {
    const int n = n_modes();
    return H[(static_cast<std::size_t>(step) * n + j) * n + k];
  }
  double i(int step, int j, int k) const {
    const int n = n_modes();
    return I[(static_cast<std::size_t>(step) * n + j) * n + k];
  }
  using ConstRowMap =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
  ConstRowMap H_at(int step) const {
    const int n = n_modes();
    return ConstRowMap(H.data() + static_cast<std::size_t>(step) * n * n, n, n);
  }
  ConstRowMap I_at(int step) const {
    const int n = n_modes();
    return ConstRowMap(I.data() + static_cast<std::size_t>(step) * n * n, n, n);
  }
};

// M/(M-1); throws Error(Input) for M <= 1.
double admittance_memory_length(double mach);
// The memory length of a spec: M/(M-1) for the flow along x; for a yawed flow the s where the
// ring of radius s/M around s (cos L, sin L) (in units of a) leaves the rectangle
// [-1, 1] x [-b/a, b/a] of panel offsets for good (docs/potential-flow.md eq. (Y7)).
double admittance_memory_length(const AdmittanceSpec& spec);

// Rows of the table of a spec before it is computed: nsteps when given, else ceil(s_max/ds).
// The one size estimate of a table: taifun-admittance and the run's resource check
// (input/resources.hpp) refuse a table above kMaxAdmittanceRows before any work.
double admittance_rows(double mach, double ds, int nsteps);
double admittance_rows(const AdmittanceSpec& spec);  // the same with the spec's s_max
inline constexpr double kMaxAdmittanceRows = 2e7;

// Validates the spec (M > 1, r >= 0, r == 0 => ny == 1, nx, ny >= 1, ds > 0, nsteps rule).
void validate(const AdmittanceSpec& spec);

// Piston-theory (instantaneous) matrices S and D of the spec.
void piston_matrices(const AdmittanceSpec& spec, Eigen::MatrixXd& S, Eigen::MatrixXd& D);

// Pointwise kernel evaluator (the table is built from it).
class AdmittanceKernels {
 public:
  explicit AdmittanceKernels(const AdmittanceSpec& spec, const AccuracyOptions& acc = {});
  int n_modes() const { return nx_ * ny_; }
  double s_max() const { return s_max_; }
  // H(s), I(s) (n x n, row = test, column = mode).  Exactly zero for s <= 0 and s >= s_max.
  void evaluate(double s, Eigen::MatrixXd& H, Eigen::MatrixXd& I) const;
  // Same, written to row-major buffers of n*n doubles.
  void evaluate(double s, double* H, double* I) const;
  // s values in (0, s_max) where the kernels are not analytic (piece structure changes).
  std::vector<double> breakpoints() const;
  // S + p D + int_0^smax e^{-ps} (H + p I) ds with the exact kernels (Gauss-Legendre in s
  // between breakpoints, points_per_piece nodes per piece) -- accuracy reference for tests.
  Eigen::MatrixXcd laplace(std::complex<double> p, int points_per_piece = 96) const;

 private:
  friend class KernelTransform;
  double mach_, r_;
  double cos_l_ = 1.0, sin_l_ = 0.0;  // the flow direction (cos L, sin L); sin_l_ = 0: along x
  int nx_, ny_;
  double s_max_;
  AccuracyOptions acc_;
  potential_detail::FamilyCorrelation cx_, cy_;
  Eigen::MatrixXd S_, D_;
};

// The exact-kernel Laplace transform of AdmittanceKernels::laplace with the kernels evaluated
// ONCE, at the Gauss nodes s_q: every Q^(p) is then a sum of stored values weighted by
// w_q exp(-p s_q), with no kernel evaluation per p (the p-method needs Q^ at thousands of p).
// dQ^/dp, for Newton's method on the roots, is the same sum with s_q-weighted terms:
//   dQ^/dp = D + sum_q w_q e^{-p s_q} (I_q - s_q (H_q + p I_q)).
// Error control: the rule must resolve the oscillation of the integrand over each piece of
// length L, the kernels' own (harmonics up to K = pi (kx (1 + 1/M) + ky r/M) per unit s)
// plus e^{-i Im(p) s}; piece b gets n_b = max(points_per_piece, 0.35 (W + K) L_b + 20) nodes
// for |Im p| <= W (Gauss-Legendre with n nodes is exact to degree 2n-1). The rules are built
// for W = W0, 2 W0, 4 W0, ... on first need (kernel values kept), so a small |Im p| costs
// the base rule only: for every p that the base rule resolves the values are exactly those
// of laplace(p, points_per_piece) (tests/stability_pmethod_test.cpp). Above the largest rule
// (4096 nodes per piece) the largest is used and counted in unresolved().
class KernelTransform {
 public:
  explicit KernelTransform(const AdmittanceKernels& kernels, int points_per_piece = 96);
  // The transform of the kernels of `spec`, which are made on the first Gauss rule (a
  // transform whose compressed forms come from a store, and that needs no exact node sum,
  // never makes them). Error(Input) for a spec that AdmittanceKernels refuses.
  explicit KernelTransform(const AdmittanceSpec& spec, const AccuracyOptions& acc = {},
                           int points_per_piece = 96);
  ~KernelTransform();
  KernelTransform(const KernelTransform&) = delete;
  KernelTransform& operator=(const KernelTransform&) = delete;
  int n_modes() const { return n_; }
  int points_per_piece() const { return npp_; }
  double memory_length() const { return pieces_.back(); }  // s_max
  const AccuracyOptions& accuracy() const;  // the kernels' (part of a stored form's key)
  Eigen::MatrixXcd operator()(std::complex<double> p) const;
  // Q^(p), and dQ^/dp when dQ is not null. Thread-safe.
  void evaluate(std::complex<double> p, Eigen::MatrixXcd& Q, Eigen::MatrixXcd* dQ) const;
  // Evaluations with |Im p| beyond the largest rule (a lower-accuracy result).
  long unresolved() const;
  // Nodes of the rule used at p (for tests and the documentation of the cost).
  int nodes_at(std::complex<double> p) const;
  // The compressed forms of this transform (Legendre form of the kernels in s, truncated SVD,
  // exact moments in p: a few microseconds per p, error bound stated there), built on the
  // first call from the rules' kernel values and kept with them, or adopted from a store.
  // compressed(): tolerance kCoarseTolerance; compressed_fine(): kFineTolerance. Thread-safe.
  const CompressedTransform& compressed() const;
  const CompressedTransform& compressed_fine() const;
  // Takes stored compressed forms (io/transform_file.hpp) instead of building them: each is
  // checked against this transform (modes, memory length, pieces, S and D bit for bit, its
  // tolerance) and adopted when it matches and that form was not built yet; returns what is
  // wrong with the first that does not match ("" when both were adopted or already present).
  std::string adopt(std::unique_ptr<const CompressedTransform> coarse,
                    std::unique_ptr<const CompressedTransform> fine) const;
  // Gauss rules built so far (each evaluates the kernels at its nodes: the costly part of a
  // cold start; none before the first exact evaluation or compression).
  int rules_built() const;

 private:
  friend class CompressedTransform;
  // One Gauss rule over the pieces with the kernel values at its nodes.
  struct Rule {
    double w = 0;            // resolved |Im p|
    Eigen::VectorXd s, wt;   // nodes and weights
    std::vector<int> count;  // nodes per piece (in piece order)
    Eigen::MatrixXd HI;      // column q: H(s_q) row-major (n*n rows); then the I columns
  };
  const Rule& rule_for(double w) const;
  const Rule& rule_locked(double w) const;                       // rule_for's work, under cache_->m
  const CompressedTransform& compressed_level(int level) const;  // 0 coarse, 1 fine
  void set_kernels(std::shared_ptr<const AdmittanceKernels> k) const;  // and kernel_rate_
  int n_ = 0;
  int npp_ = 96;
  AccuracyOptions acc_;
  AdmittanceSpec spec_;  // for the kernels made on the first rule
  Eigen::MatrixXd S_, D_;
  std::vector<double> pieces_;  // 0, breakpoints, s_max
  // The kernels (a copy, or made on the first rule) and K above: set once, under cache_->m.
  mutable std::shared_ptr<const AdmittanceKernels> kernels_;
  mutable double kernel_rate_ = 0;
  struct Cache;
  std::unique_ptr<Cache> cache_;
};

AdmittanceTable compute_admittance(const AdmittanceSpec& spec, const AccuracyOptions& acc = {});

// Q^(p) = S + p D + L[H](p) + p L[I](p), the response Q(s) = Q^(p) e^{ps} to q(s) = e^{ps}
// for s >= s_max (finite memory, valid for every complex p).  The Laplace integrals are
// taken from the table: trapezoidal rule with the Euler-Maclaurin end correction at s = 0
// (error O(ds^2.5), about 1e-6 relative at ds = 0.01).
Eigen::MatrixXcd generalized_force_laplace(const AdmittanceTable& table, std::complex<double> p);

}  // namespace taifun::aero
