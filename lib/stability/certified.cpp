#include "stability/certified.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "stability/assignment.hpp"
#include "stability/contour.hpp"
#include "stability/potential.hpp"
#include "structure/modal_system.hpp"

namespace taifun::stability {

using cd = std::complex<double>;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
}  // namespace

const char* to_string(InstabilityKind k) {
  switch (k) {
    case InstabilityKind::Flutter:
      return "flutter";
    case InstabilityKind::Divergence:
      return "divergence";
    case InstabilityKind::UnstableWithoutFlow:
      return "unstable_without_flow";
    case InstabilityKind::None:
      break;
  }
  return "none";
}

const char* to_string(CertificateMethod m) {
  switch (m) {
    case CertificateMethod::Companion:
      return "companion";
    case CertificateMethod::ArgumentPrinciple:
      return "argument_principle";
    case CertificateMethod::None:
      break;
  }
  return "none";
}

// ---- the panels --------------------------------------------------------------------------

LinearPanel::LinearPanel(const structure::ModalSystem& system)
    : M_(system.mass()), C_(system.damping()), K_(system.stiffness()) {
  linalg::SymmetricEigen es = linalg::generalized_symmetric_eigen(K_, M_);
  w2_ = es.values;
  omega_ = w2_.cwiseMax(0.0).cwiseSqrt();
  phi_ = std::move(es.vectors);
}

void LinearPanel::operators(double, Eigen::MatrixXd&, Eigen::MatrixXd&) const {
  throw Error(ErrorKind::Internal, "LinearPanel::operators", "not a polynomial form");
}

void LinearPanel::evaluate(double lambda, cd p, Eigen::MatrixXcd& T, Eigen::MatrixXcd* dT) const {
  Eigen::MatrixXd K, C;
  operators(lambda, K, C);
  T = (p * p) * M_.cast<cd>() + p * C.cast<cd>() + K.cast<cd>();
  if (dT) *dT = (2.0 * p) * M_.cast<cd>() + C.cast<cd>();
}

double LinearPanel::region_sigma(double) const { return 0.0; }
double LinearPanel::region_radius(double, double) const { return 0.0; }
std::vector<double> LinearPanel::extra_starts(double) const { return {}; }

namespace {

class PistonPanel final : public LinearPanel {
 public:
  PistonPanel(const structure::ModalSystem& system, double mach, double mu,
              const aero::PistonOptions& o)
      : LinearPanel(system), mach_(mach), mu_(mu), options_(o), model_(aero::make_piston(system, o)) {
    double ks = 0, cs = 0;
    aero::piston_coefficients(o, {mach, 1.0, mu}, ks, cs);  // Error(Input) for M <= 1 where due
    z_ = Eigen::VectorXd::Zero(size());
  }
  bool polynomial() const override { return true; }
  void operators(double lambda, Eigen::MatrixXd& K, Eigen::MatrixXd& C) const override {
    // The run's own linearization (aero::AeroModel::linearization), as time marching uses it.
    model_->init({mach_, lambda, mu_}, 0.0, z_, z_);
    model_->linearization(Ks_, Cs_);
    K = K_ + Ks_;
    C = C_ + Cs_;
  }
  std::string note(double) const override {
    if (options_.theory != aero::PistonTheory::Supersonic || mach_ * mach_ >= 2.0 || mu_ == 0.0)
      return {};
    return "supersonic piston theory has negative aerodynamic damping below M = sqrt(2) (its "
           "factor (M^2 - 2)/(M^2 - 1) < 0): the panel flutters as soon as the flow damps it "
           "less than the structure does; classical piston theory or potential flow hold there";
  }

 private:
  double mach_, mu_;
  aero::PistonOptions options_;
  // One panel per point (flutter_point): not shared between threads.
  std::unique_ptr<aero::AeroModel> model_;
  mutable Eigen::MatrixXd Ks_, Cs_;
  Eigen::VectorXd z_;
};

class PotentialPanel final : public LinearPanel {
 public:
  PotentialPanel(const structure::ModalSystem& system, const aero::KernelTransform& Q, double mu)
      : LinearPanel(system), Q_(Q), mu_(mu), s_max_(Q.memory_length()) {
    const aero::CompressedTransform& c = Q.compressed();
    if (mu == 0.0) {
      // No aerodynamic inertia or damping: Q^(p sqrt(mu/lambda)) = Q^(0), the quasi-steady
      // stiffness (real), the same matrix the characteristic function evaluates.
      Q0_ = c(cd(0.0)).real();
    } else {
      T_ = potential_characteristic(system, Q, mu);
      T_count_ = potential_characteristic(system, Q, mu, TransformForm::Compressed, 1e-6);
    }
    // The growth bound's norms (region_radius): the piston parts and the kernels' L2 norms,
    // those of the compressed form plus its discarded parts (so they bound every form of the
    // error control: compressed, fine, exact node sum).
    const aero::CompressedForm f = c.form();
    const int nn = c.n_modes() * c.n_modes();
    s_norm_ = f.S.norm();
    d_norm_ = f.D.norm();
    h_norm_ = f.US.topRows(nn).norm() + f.eps_h;
    i_norm_ = f.US.bottomRows(nn).norm() + f.eps_i;
    m_min_ = linalg::generalized_symmetric_eigen(M_, Eigen::MatrixXd::Identity(size(), size()))
                 .values.minCoeff();
    k_max_ = w2_.cwiseAbs().maxCoeff();
    c_norm_ = C_.norm() / m_min_;
  }
  bool polynomial() const override { return mu_ == 0.0; }
  void operators(double lambda, Eigen::MatrixXd& K, Eigen::MatrixXd& C) const override {
    if (mu_ != 0.0) LinearPanel::operators(lambda, K, C);
    K = K_ + lambda * Q0_;
    C = C_;
  }
  void evaluate(double lambda, cd p, Eigen::MatrixXcd& T, Eigen::MatrixXcd* dT) const override {
    if (mu_ == 0.0) return LinearPanel::evaluate(lambda, p, T, dT);
    thread_local Eigen::MatrixXcd scratch;
    T_(lambda, p, T, dT ? *dT : scratch);
  }
  void evaluate_for_count(double lambda, cd p, Eigen::MatrixXcd& T,
                          Eigen::MatrixXcd* dT) const override {
    if (mu_ == 0.0) return LinearPanel::evaluate(lambda, p, T, dT);
    thread_local Eigen::MatrixXcd scratch;
    T_count_(lambda, p, T, dT ? *dT : scratch);
  }
  // The characteristic's own error control (potential_characteristic): a compressed form there.
  bool cheap_at(double lambda, cd p) const override {
    return mu_ == 0.0 || compressed_transform_holds(Q_, p * std::sqrt(mu_ / lambda));
  }
  // Omega's left edge: 5 % of the lowest natural frequency (the structural roots near the axis
  // are inside), but no farther than 1/(c s_max): the finite memory's roots lie along
  // Re p ~ -(log |q|)/(c s_max), q = p c, c = sqrt(mu/lambda), and crowd towards p = 0 as lambda
  // falls; this keeps few of them inside.
  double region_sigma(double lambda) const override {
    const double w1 = omega_.size() ? std::max(omega_.minCoeff(), 1e-3 * omega_.maxCoeff()) : 1.0;
    const double c = std::sqrt(mu_ / lambda);
    return std::max(1e-3, std::min(0.05 * std::max(w1, 0.2), 1.0 / (c * s_max_)));
  }
  // Every root with Re p > -sigma lies in |p| < R (docs/boundary-method.md): with
  // y = M^{1/2} x, p^2 y = -(p C~ + K~ + lambda Q~(p c)) y, so |p|^2 <= ||K~|| + ||C~|| |p| +
  // lambda ||Q^(pc)|| / m_min, and for Re q >= -sigma c (Cauchy-Schwarz on the memory integrals)
  //   ||Q^(q)|| <= ||S|| + |q| ||D|| + E (||H||_L2 + |q| ||I||_L2),
  //   E = ||e^{-qs}||_L2(0, s_max) <= sqrt(s_max (e^{2 sigma c s_max} - 1) / (2 sigma c s_max)).
  double region_radius(double lambda, double sigma) const override {
    const double c = std::sqrt(mu_ / lambda);
    const double a = 2.0 * sigma * c * s_max_;
    const double E = std::sqrt(s_max_ * (a < 1e-8 ? 1.0 + 0.5 * a : std::expm1(a) / a));
    const double A0 = k_max_ + lambda * (s_norm_ + E * h_norm_) / m_min_;
    const double A1 = c_norm_ + lambda * c * (d_norm_ + E * i_norm_) / m_min_;
    const double R = 0.5 * (A1 + std::sqrt(A1 * A1 + 4.0 * A0));
    return 1.05 * R + 1.0;
  }
  // The finite memory's roots near p_s = 2 pi k i / s_max (one oscillation per memory length):
  // the transonic dip's single-mode flutter is the first (docs/boundary.md).
  std::vector<double> extra_starts(double lambda) const override {
    std::vector<double> f;
    const double c = std::sqrt(mu_ / lambda), wmax = omega_.maxCoeff();
    for (int k = 1; k <= 3; ++k)
      if (const double w = 2.0 * kPi * k / (s_max_ * c); w < wmax) f.push_back(w);
    return f;
  }
  double first_lambda() const override { return mu_ == 0.0 ? 0.0 : 1.0; }

 private:
  const aero::KernelTransform& Q_;
  double mu_, s_max_;
  Characteristic T_, T_count_;
  Eigen::MatrixXd Q0_;
  double s_norm_ = 0, d_norm_ = 0, h_norm_ = 0, i_norm_ = 0, m_min_ = 1, k_max_ = 0, c_norm_ = 0;
};

}  // namespace

std::unique_ptr<LinearPanel> piston_panel(const structure::ModalSystem& system, double mach,
                                          double mu, const aero::PistonOptions& piston) {
  return std::make_unique<PistonPanel>(system, mach, mu, piston);
}

std::unique_ptr<LinearPanel> potential_panel(const structure::ModalSystem& system,
                                             const aero::KernelTransform& Q, double mu) {
  return std::make_unique<PotentialPanel>(system, Q, mu);
}

void CertifiedOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (!(std::isfinite(lambda_from) && lambda_from >= 0))
    bad("lambda_start", fmt::format("must be finite and >= 0 (got {})", lambda_from));
  if (!(growth_factor > 1 && std::isfinite(growth_factor)))
    bad("growth_factor", fmt::format("must be finite and > 1 (got {})", growth_factor));
  if (!(std::isfinite(lambda_limit) && lambda_limit > lambda_from))
    bad("lambda_limit",
        fmt::format("must be finite and > lambda_start = {} (got {})", lambda_from, lambda_limit));
  if (!(rel_tolerance > 0 && rel_tolerance < 1))
    bad("rel_tolerance", fmt::format("must lie in (0, 1) (got {})", rel_tolerance));
  if (!(max_factor > 1 && std::isfinite(max_factor)))
    bad("max_factor", fmt::format("must be finite and > 1 (got {})", max_factor));
  for (std::size_t k = 0; k < locus.size(); ++k)
    if (!(std::isfinite(locus[k]) && locus[k] >= 0) || (k > 0 && !(locus[k] > locus[k - 1])))
      bad("locus", fmt::format("must be finite, >= 0 and ascending (value {}: {})", k + 1,
                               locus[k]));
}

// ---- polynomial roots --------------------------------------------------------------------

namespace {

// C = beta M exactly (the plate's C = g M, piston theory's and the quasi-steady damping D = M):
// then T(p) = (p^2 + beta p) M + K and the roots are those of p^2 + beta p + z for the
// eigenvalues z of M^-1 K, which is an n x n instead of a 2n x 2n eigenproblem (8 x less work).
bool proportional(const Eigen::MatrixXd& C, const Eigen::MatrixXd& M, double& beta) {
  beta = C(0, 0) / M(0, 0);
  return (C - beta * M).norm() <= 1e-14 * (C.norm() + std::abs(beta) * M.norm());
}

// The two roots of p^2 + b p + z = 0, cancellation-free.
void quadratic_roots(double b, cd z, cd& p1, cd& p2) {
  cd s = std::sqrt(cd(b * b) - 4.0 * z);
  if (std::abs(b + s) < std::abs(b - s)) s = -s;
  p1 = -0.5 * (b + s);
  p2 = p1 != cd(0.0) ? z / p1 : cd(0.0);
}

// Every root of p^2 M + p C + K in the upper half-plane (and the real ones).
void roots_of(const Eigen::MatrixXd& M, const Eigen::MatrixXd& K, const Eigen::MatrixXd& C,
              std::vector<cd>& p, std::vector<Eigen::VectorXcd>* x) {
  const Eigen::Index n = M.rows();
  p.clear();
  if (x) x->clear();
  auto keep = [&](cd r, const Eigen::VectorXcd* v) {
    if (r.imag() < 0) return;  // the lower half-plane mirrors the upper one
    p.push_back(r);
    if (x) x->push_back(v->normalized());
  };
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  double beta = 0;
  if (proportional(C, M, beta)) {
    const Eigen::MatrixXd A = llt.solve(K);
    if (x) {
      const linalg::RealEigen es = linalg::real_eigen(A);
      for (Eigen::Index j = 0; j < n; ++j) {
        cd p1, p2;
        quadratic_roots(beta, es.values(j), p1, p2);
        const Eigen::VectorXcd v = es.vectors.col(j);
        keep(p1, &v);
        keep(p2, &v);
      }
    } else {
      const Eigen::VectorXcd z = linalg::eigenvalues(A);
      for (Eigen::Index j = 0; j < n; ++j) {
        cd p1, p2;
        quadratic_roots(beta, z(j), p1, p2);
        keep(p1, nullptr);
        keep(p2, nullptr);
      }
    }
    return;
  }
  // The companion linearization [0 I; -M^-1 K  -M^-1 C] (first-order form, y = [x; p x]).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -llt.solve(K);
  A.bottomRightCorner(n, n) = -llt.solve(C);
  if (x) {
    const linalg::RealEigen es = linalg::real_eigen(A);
    for (Eigen::Index j = 0; j < 2 * n; ++j) {
      const Eigen::VectorXcd v = es.vectors.col(j).head(n);
      keep(es.values(j), &v);
    }
  } else {
    const Eigen::VectorXcd z = linalg::eigenvalues(A);
    for (Eigen::Index j = 0; j < 2 * n; ++j) keep(z(j), nullptr);
  }
}

}  // namespace

void polynomial_roots(const LinearPanel& panel, double lambda, std::vector<cd>& p,
                      std::vector<Eigen::VectorXcd>* x) {
  Eigen::MatrixXd K, C;
  panel.operators(lambda, K, C);
  roots_of(panel.mass(), K, C, p, x);
}

// ---- the solver --------------------------------------------------------------------------

namespace {

struct Root {
  cd p;
  Eigen::VectorXcd x;  // unit norm (empty: not computed, polynomial scan)
  int label = -1;
  int from = -1;  // index of the root it continues in the reference sample (-1: new)
  int multiplicity = 1;
};

struct Sample {
  double lambda = 0;
  std::vector<Root> roots;  // Im p >= 0
  int unstable = 0;         // roots with Re p > floor
  int counted = 0;          // every root counted (both half-planes)
  double sigma = 0, radius = 0;
  bool ok = true;
  std::string why;
};

double mac_of(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() == 0 || b.size() != a.size()) return 0.0;
  return mac(a, b);
}

bool is_real(cd p) { return p.imag() == 0.0; }

class Solver {
 public:
  Solver(const LinearPanel& panel, const CertifiedOptions& o) : P_(panel), o_(o) {
    floor_ = 1e-9 * std::max(1.0, panel.omega().maxCoeff());
    n_ = panel.size();
    next_label_ = n_;
    mass_llt_.compute(panel.mass().cast<cd>());
  }
  CertifiedOnset run();

 private:
  bool without_flow(CertifiedOnset& out);
  bool negative_flow_damping(CertifiedOnset& out);
  bool descend(Sample& first, CertifiedOnset& out);
  bool scan(std::vector<Sample>& accepted, bool searching, CertifiedOnset& out);
  // One lambda: every root (polynomial) or every root of Omega (transcendental), labelled
  // against `ref` (nullptr: against the natural modes); `ref2` for the secant predictor.
  // labels = false (the polynomial refinement): eigenvalues only, no labels.
  Sample sample(double lambda, const Sample* ref, const Sample* ref2, bool vectors = false,
                bool labels = true);
  Sample polynomial_sample(double lambda, const Sample* ref, bool vectors, bool labels);
  Sample transcendental_sample(double lambda, const Sample* ref, const Sample* ref2);
  // Newton's method on [T x; v^H x - 1] = 0 at lambda. Iterations used, -1 if not converged,
  // or when an iterate lies left of Re p = left where T is costly (LinearPanel::cheap_at: the
  // search for the roots of Omega stops an iterate that left it for the exact node sums).
  int newton(double lambda, Root& r, int max_it,
             double left = -std::numeric_limits<double>::infinity());
  bool find_missing(double lambda, Sample& s, std::vector<Root>& roots, int missing);
  // The roots of Omega that `roots` does not hold: the winding number of h (det T with them
  // divided out) around Omega's boundary, the line Re p = -sigma (sampled) closed by the arc
  // |p + sigma| = R (exact: Rouche).
  struct Count {
    bool ok = false;
    int unknown = 0;
    std::string why;
  };
  Count count_unknown(double lambda, double sigma, double R, const std::vector<Root>& roots);
  std::vector<Deflation> deflation(const std::vector<Root>& roots, double sigma, double radius) const;
  // Labels of s's roots from ref's (an assignment on distance and MAC).
  void label(Sample& s, const Sample* ref);
  void label_new(Sample& s);
  // The step rules: may a root have reached the axis, or two roots have met, unseen between a
  // and b? usage: how much of the allowance the step used (for the next step's size).
  bool step_ok(const Sample* before, const Sample& a, const Sample& b, double& usage) const;
  // The onset in (a, b]: a stable, b unstable.
  bool refine(const Sample& a, const Sample& b, CertifiedOnset& out);
  bool refine_polynomial(const Sample& a, const Sample& b, CertifiedOnset& out);
  bool refine_transcendental(const Sample& a, const Sample& b, CertifiedOnset& out);
  void finish_onset(const Sample& below, const Sample& above, const Root& crit, double lambda,
                    CertifiedOnset& out);
  void record(const Sample& s, RootLocus& locus) const;
  // The roots of the structure alone, T(p; 0) = p^2 M + p C + K.
  void structure_roots(std::vector<cd>& p) const {
    roots_of(P_.mass(), P_.stiffness(), P_.damping(), p, nullptr);
  }
  std::vector<cd> by_label(const Sample& s) const;
  void count_unstable(Sample& s) const {
    s.unstable = 0;
    for (const Root& r : s.roots)
      if (r.p.real() > floor_) ++s.unstable;
  }

  const LinearPanel& P_;
  const CertifiedOptions& o_;
  Eigen::LLT<Eigen::MatrixXcd> mass_llt_;
  double floor_ = 0;
  int n_ = 0;
  int next_label_ = 0;
  long evaluations_ = 0;
  int samples_ = 0;
  // Labels whose roots left the region: their last root, to give them back when it returns.
  std::vector<Root> departed_;
};

// ---- one lambda ----

Sample Solver::sample(double lambda, const Sample* ref, const Sample* ref2, bool vectors,
                      bool labels) {
  ++samples_;
  return P_.polynomial() ? polynomial_sample(lambda, ref, vectors, labels)
                         : transcendental_sample(lambda, ref, ref2);
}

Sample Solver::polynomial_sample(double lambda, const Sample* ref, bool vectors, bool labels) {
  Sample s;
  s.lambda = lambda;
  std::vector<cd> p;
  std::vector<Eigen::VectorXcd> x;
  ++evaluations_;
  polynomial_roots(P_, lambda, p, vectors ? &x : nullptr);
  // A cluster (roots closer than 5 % of their size: a degenerate pair, a coalescence) is told
  // apart by its eigenvectors: computed then, here and (label) in the reference. A reference
  // with vectors (it had a cluster) usually means one here too: then at once.
  if (!vectors && labels && ref && !ref->roots.empty() && ref->roots.front().x.size()) {
    x.clear();
    polynomial_roots(P_, lambda, p, &x);
    vectors = true;
  }
  bool cluster = false;
  for (std::size_t i = 0; i < p.size() && !cluster; ++i)
    for (std::size_t j = 0; j < i && !cluster; ++j)
      if (std::abs(p[i] - p[j]) <= 0.05 * std::max({1.0, std::abs(p[i]), std::abs(p[j])}))
        cluster = true;
  if (!vectors && labels && (cluster || !ref)) {
    ++evaluations_;
    polynomial_roots(P_, lambda, p, &x);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    s.roots.push_back(Root{p[i], x.empty() ? Eigen::VectorXcd() : x[i], -1, -1, 1});
  s.counted = 2 * n_;
  count_unstable(s);
  if (labels) label(s, ref);
  return s;
}

int Solver::newton(double lambda, Root& r, int max_it, double left) {
  const Eigen::Index n = n_;
  if (r.x.size() != n || !(r.x.norm() > 0)) return -1;
  const Eigen::VectorXcd v = r.x / r.x.squaredNorm();
  Eigen::MatrixXcd A, dA, J(n + 1, n + 1);
  Eigen::VectorXcd rhs(n + 1);
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu;
  for (int it = 1; it <= max_it; ++it) {
    if (r.p.real() < left && !P_.cheap_at(lambda, r.p)) return -1;
    ++evaluations_;
    P_.evaluate(lambda, r.p, A, &dA);
    J.topLeftCorner(n, n) = A;
    J.topRightCorner(n, 1) = dA * r.x;
    J.bottomLeftCorner(1, n) = v.adjoint();
    J(n, n) = 0.0;
    rhs.head(n) = -A * r.x;
    rhs(n) = 1.0 - v.dot(r.x);
    lu.compute(J);
    const Eigen::VectorXcd d = lu.solve(rhs);
    r.x += d.head(n);
    r.p += d(n);
    if (!std::isfinite(std::abs(r.p)) || !r.x.allFinite()) return -1;
    if (std::abs(d(n)) <= 1e-10 * std::max(1.0, std::abs(r.p)) &&
        d.head(n).norm() <= 1e-8 * r.x.norm()) {
      r.x.normalize();
      return it;
    }
  }
  return -1;
}

// The known roots divided out of det T (each upper root with its conjugate), and one factor
// (p - z_far)^m far to the left of Omega with m = 2n - (the roots divided out): then h -> 1 as
// |p| -> infinity (det T ~ det M p^2n), so h is smooth on the far sides of the contour too.
std::vector<Deflation> Solver::deflation(const std::vector<Root>& roots, double sigma,
                                         double radius) const {
  std::vector<Deflation> d;
  int count = 0;
  for (const Root& r : roots) {
    d.push_back({r.p, r.multiplicity});
    count += r.multiplicity;
    if (!is_real(r.p)) {
      d.push_back({std::conj(r.p), r.multiplicity});
      count += r.multiplicity;
    }
  }
  d.push_back({cd(-sigma - radius, 0.0), 2 * n_ - count});
  return d;
}

// The roots of Omega the count says are missing: Newton from the natural modes and the memory's
// frequencies first, then Beyn's method on boxes, halved (with their own counts) until each box
// with missing roots gives them.
bool Solver::find_missing(double lambda, Sample& s, std::vector<Root>& roots, int missing) {
  const double sigma = s.sigma, R = s.radius;
  MatrixFunction T = [&](cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd* dA) {
    ++evaluations_;
    P_.evaluate_for_count(lambda, p, A, dA);
  };
  auto known = [&](const Root& r) {
    for (const Root& k : roots)
      if (std::abs(k.p - r.p) <= 1e-7 * std::max(1.0, std::abs(r.p)) && mac_of(k.x, r.x) > 0.99)
        return true;
    return false;
  };
  auto add = [&](Root r) {
    if (r.p.imag() < 0) {
      r.p = std::conj(r.p);
      r.x = r.x.conjugate();
    }
    if (std::abs(r.p.imag()) <= 1e-12 * std::max(1.0, std::abs(r.p))) {
      r.p = cd(r.p.real(), 0.0);
      r.x = r.x.real().cast<cd>();
      r.x.normalize();
    }
    if (!(r.p.real() > -sigma && std::abs(r.p + sigma) < R)) return false;
    if (known(r)) return false;
    r.label = -1;
    r.from = -1;
    roots.push_back(r);
    return true;
  };
  // Newton from the natural modes (and 0.6 of their frequencies), the memory's frequencies and
  // p = 0 (a real root: divergence).
  int found = 0;
  const Eigen::VectorXd& w = P_.omega();
  for (int k = 0; k < n_ && found < missing; ++k)
    for (double f : {1.0, 0.6}) {
      Root r{cd(0.0, f * w(k)), P_.phi().col(k).cast<cd>(), -1, -1, 1};
      if (newton(lambda, r, 30, -sigma) >= 0 && add(r)) ++found;
    }
  for (double f : P_.extra_starts(lambda)) {
    Root r{cd(0.0, f), P_.phi().col(0).cast<cd>(), -1, -1, 1};
    if (newton(lambda, r, 30, -sigma) >= 0 && add(r)) ++found;
  }
  {
    Root r{cd(-0.5 * sigma, 0.0), P_.phi().col(0).cast<cd>(), -1, -1, 1};
    if (newton(lambda, r, 30, -sigma) >= 0 && add(r)) ++found;
  }
  if (found >= missing) return true;
  // Boxes of the upper half of Omega (a sliver below the real axis included, for real roots).
  struct Box {
    double x0, x1, y0, y1;
    int unknown;
  };
  const double eta = 1e-3 * sigma;
  const BoxCount all = box_winding(T, -sigma, R - sigma, -eta, R, deflation(roots, sigma, R));
  if (!all.ok) return false;
  std::vector<Box> stack{{-sigma, R - sigma, -eta, R, all.winding}};
  int boxes = 0;
  while (!stack.empty() && boxes < 200) {
    Box b = stack.back();
    stack.pop_back();
    if (b.unknown <= 0) continue;
    ++boxes;
    const cd centre(0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1));
    const double radius = 0.5 * std::hypot(b.x1 - b.x0, b.y1 - b.y0) * 1.02;
    int inside = 0;
    for (const Root& r : roots)
      if (std::abs(r.p - centre) < radius || std::abs(std::conj(r.p) - centre) < radius) ++inside;
    if (b.unknown + inside + 2 <= n_) {
      const ContourRoots c = beyn_circle(T, centre, radius, b.unknown + inside + 2, 48);
      bool added = false;
      // Only the circle's roots near the box are polished (the circle reaches far left of
      // Omega, where the memory's and the damped structural roots lie and T is costly: the exact
      // node sum), and Newton stops an iterate that left Omega for such a place.
      const double mx = 0.25 * (b.x1 - b.x0), my = 0.25 * (b.y1 - b.y0);
      const double im_hi = std::max(std::abs(b.y0), std::abs(b.y1)),
                   im_lo = b.y0 <= 0.0 && b.y1 >= 0.0 ? 0.0 : std::min(std::abs(b.y0), std::abs(b.y1));
      for (std::size_t j = 0; j < c.p.size(); ++j) {
        Root r{c.p[j], c.x[j], -1, -1, 1};
        const double ai = std::abs(r.p.imag());
        if (r.p.real() < b.x0 - mx || r.p.real() > b.x1 + mx || ai > im_hi + my || ai < im_lo - my)
          continue;
        if (newton(lambda, r, 30, -sigma) >= 0 && r.p.real() >= b.x0 && r.p.real() <= b.x1 &&
            std::abs(r.p.imag()) <= std::max(std::abs(b.y0), std::abs(b.y1)) && add(r))
          added = true;
      }
      if (added) {
        const BoxCount again = box_winding(T, b.x0, b.x1, b.y0, b.y1, deflation(roots, sigma, R));
        if (again.ok && again.winding <= 0) continue;
        if (again.ok) b.unknown = again.winding;
      }
    }
    // A tiny box with a known root in it: that root is multiple (a Jordan block), with the
    // unknown count as its extra multiplicity.
    const double size = std::max(b.x1 - b.x0, b.y1 - b.y0);
    if (size <= 1e-7 * std::max(1.0, std::abs(centre))) {
      for (Root& r : roots)
        if (std::abs(r.p - centre) < radius) {
          r.multiplicity += b.unknown;
          b.unknown = 0;
          break;
        }
      if (b.unknown > 0) return false;
      continue;
    }
    // Halve the longer side; count one half, the other is the rest (a cut through an unknown
    // root cannot be counted: then a little off the middle).
    bool cut = false;
    for (double f : {0.5, 0.4631, 0.5377}) {
      Box h1 = b, h2 = b;
      if (b.x1 - b.x0 >= b.y1 - b.y0) {
        h1.x1 = h2.x0 = b.x0 + f * (b.x1 - b.x0);
      } else {
        h1.y1 = h2.y0 = b.y0 + f * (b.y1 - b.y0);
      }
      const BoxCount c1 = box_winding(T, h1.x0, h1.x1, h1.y0, h1.y1, deflation(roots, sigma, R));
      if (!c1.ok) continue;
      h1.unknown = c1.winding;
      h2.unknown = b.unknown - c1.winding;
      stack.push_back(h2);
      stack.push_back(h1);
      cut = true;
      break;
    }
    if (!cut) return false;
  }
  return true;
}

// Omega = {Re p > -sigma, |p + sigma| < R}, its boundary counterclockwise: the arc from
// p- = -sigma - iR through -sigma + R to p+ = -sigma + iR, then the line down to p-. The line is
// sampled (argument_change, its upper half: h(conj p) = conj h(p) and h is real at -sigma). On
// the arc, M^-1 T(p) = p^2 (I + E(p)) with ||E|| < 1 (the growth bound, region_radius), so
// log det(I + E) = sum log(1 + e_k) (principal logs of its eigenvalues e_k) is single-valued
// there: the arc's change of arg h is exact from its two ends,
//   2n Darg_arc(p) - sum_j e_j Darg_arc(p - z_j) + Im[log det(I + E(p+)) - log det(I + E(p-))],
// with Darg_arc(p - a) = 2 pi [a in Omega] - Darg_line(p - a) for every factor (a closed path),
// and no evaluation at large Re p is needed.
Solver::Count Solver::count_unknown(double lambda, double sigma, double R,
                                    const std::vector<Root>& roots) {
  Count c;
  MatrixFunction T = [&](cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd* dA) {
    ++evaluations_;
    P_.evaluate_for_count(lambda, p, A, dA);
  };
  const std::vector<Deflation> d = deflation(roots, sigma, R);
  const cd top(-sigma, R), bottom(-sigma, -R);
  const ArgumentChange a = argument_change(T, {top, cd(-sigma, 0.0)}, d, {}, 16);
  if (!a.ok) {
    c.why = a.why;
    return c;
  }
  auto inside = [&](cd z) { return z.real() > -sigma && std::abs(z + sigma) < R; };
  auto line = [&](cd z) { return std::arg((bottom - z) / (top - z)); };  // top -> bottom
  double arc = 2.0 * n_ * (2.0 * kPi - line(cd(0.0)));
  for (const Deflation& q : d) arc -= q.power * ((inside(q.z) ? 2.0 * kPi : 0.0) - line(q.z));
  Eigen::MatrixXcd A;
  P_.evaluate_for_count(lambda, top, A, nullptr);
  ++evaluations_;
  const Eigen::MatrixXcd E =
      mass_llt_.solve(A) / (top * top) - Eigen::MatrixXcd::Identity(n_, n_);
  const Eigen::VectorXcd e = linalg::complex_eigen(E, false).values;
  double trlog = 0;
  for (Eigen::Index k = 0; k < e.size(); ++k) {
    if (!(std::abs(e(k)) < 1.0)) {
      c.why = fmt::format("the growth bound does not hold at p = {} (|e| = {})", to_text(top),
                          std::abs(e(k)));
      return c;
    }
    trlog += std::log(1.0 + e(k)).imag();
  }
  arc += 2.0 * trlog;
  const double turns = (2.0 * a.change + arc) / (2.0 * kPi);
  c.unknown = static_cast<int>(std::lround(turns));
  if (std::abs(turns - c.unknown) > 0.05) {
    c.why = fmt::format("the winding number {} is not an integer", turns);
    return c;
  }
  c.ok = true;
  return c;
}

Sample Solver::transcendental_sample(double lambda, const Sample* ref, const Sample* ref2) {
  Sample s;
  s.lambda = lambda;
  s.sigma = P_.region_sigma(lambda);
  s.radius = P_.region_radius(lambda, s.sigma);
  std::vector<Root> roots;
  auto dedupe_add = [&](Root r) {
    if (r.p.imag() < 0) {
      r.p = std::conj(r.p);
      r.x = r.x.conjugate();
    }
    if (std::abs(r.p.imag()) <= 1e-12 * std::max(1.0, std::abs(r.p))) {
      r.p = cd(r.p.real(), 0.0);
      r.x = r.x.real().cast<cd>();
      r.x.normalize();
    }
    for (Root& k : roots)
      if (std::abs(k.p - r.p) <= 1e-7 * std::max(1.0, std::abs(r.p)) && mac_of(k.x, r.x) > 0.99) {
        if (r.label >= 0 && (k.label < 0 || r.label < k.label)) {
          k.label = r.label;
          k.from = r.from;
        }
        return;
      }
    roots.push_back(r);
  };
  if (ref) {
    for (std::size_t i = 0; i < ref->roots.size(); ++i) {
      const Root& a = ref->roots[i];
      Root r = a;
      r.from = static_cast<int>(i);
      r.multiplicity = 1;
      if (ref2) {
        // Secant in log lambda from the reference's predecessor root of the same label.
        for (const Root& b : ref2->roots)
          if (b.label == a.label && a.label >= 0) {
            const double t = std::log(lambda / ref->lambda) / std::log(ref->lambda / ref2->lambda);
            r.p = a.p + t * (a.p - b.p);
            r.x = a.x + t * (a.x - b.x);
            break;
          }
      }
      if (newton(lambda, r, 12) < 0) {
        r = a;  // from the reference root itself
        r.from = static_cast<int>(i);
        if (newton(lambda, r, 20) < 0) continue;  // the count finds it again if it matters
      }
      dedupe_add(r);
    }
  } else {
    for (int k = 0; k < n_; ++k) {
      Root r{cd(0.0, P_.omega()(k)), P_.phi().col(k).cast<cd>(), k, -1, 1};
      if (newton(lambda, r, 50) >= 0) dedupe_add(r);
    }
  }
  // The count (count_unknown); missing roots are searched for until it is 0. A root (known or
  // not) on the line Re p = -sigma, or entering Omega through it at this very lambda, makes the
  // count or the search of its boxes fail: then Omega's edge is moved (sigma x 0.83, 1.21,
  // 0.69), the roots found so far kept.
  const double sigma0 = s.sigma;
  double sigma = sigma0, R = s.radius;
  std::string why;
  bool certified = false;
  for (double f : {1.0, 0.83, 1.21, 0.69}) {
    sigma = f * sigma0;
    R = P_.region_radius(lambda, sigma);
    why.clear();
    for (int attempt = 0;; ++attempt) {
      const Count c = count_unknown(lambda, sigma, R, roots);
      if (!c.ok) {
        why = fmt::format("lambda = {}: the root count in Omega failed: {}", lambda, c.why);
        break;
      }
      if (c.unknown == 0) {
        certified = true;
        break;
      }
      if (c.unknown < 0 || attempt >= 6) {
        why = fmt::format(
            "lambda = {}: {} roots of Omega (Re p > {:.4g}, |p + {:.4g}| < {:.4g}) could not be "
            "found",
            lambda, c.unknown, -sigma, sigma, R);
        break;
      }
      s.sigma = sigma;
      s.radius = R;
      if (!find_missing(lambda, s, roots, c.unknown)) {
        why = fmt::format("lambda = {}: the search for {} missing roots of Omega failed", lambda,
                          c.unknown);
        break;
      }
    }
    if (certified) break;
  }
  s.sigma = sigma;
  s.radius = R;
  if (!certified) {
    s.ok = false;
    s.why = why;
    return s;
  }
  // Every root of Omega is known. Keep those, and the structural branches outside it while
  // Newton follows them (the root locus), and drop the memory's roots that left.
  std::vector<Root> kept;
  int counted = 0;
  for (Root& r : roots) {
    const bool inside = r.p.real() > -sigma;
    if (inside) counted += r.multiplicity * (is_real(r.p) ? 1 : 2);
    if (inside || (r.label >= 0 && r.label < n_)) kept.push_back(r);
  }
  s.roots = std::move(kept);
  s.counted = counted;
  count_unstable(s);
  label_new(s);
  return s;
}

// ---- labels ----

void Solver::label(Sample& s, const Sample* ref) {
  const std::size_t m = s.roots.size();
  if (!ref) {
    // Against the natural modes: root near i omega_k with the shape phi_k gets label k.
    const Eigen::Index n = n_;
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(m), n);
    for (std::size_t i = 0; i < m; ++i)
      for (Eigen::Index k = 0; k < n; ++k) {
        const cd q(0.0, P_.omega()(k));
        const double d = std::abs(s.roots[i].p - q) / (std::abs(q) + std::abs(s.roots[i].p) + 1.0);
        cost(static_cast<Eigen::Index>(i), k) =
            d + 0.5 * (1.0 - mac_of(s.roots[i].x, P_.phi().col(k).cast<cd>()));
      }
    if (m <= static_cast<std::size_t>(n)) {
      const std::vector<int> a = min_cost_assignment(cost);
      for (std::size_t i = 0; i < m; ++i) s.roots[i].label = a[i];
    } else {
      const std::vector<int> a = min_cost_assignment(cost.transpose());
      for (Eigen::Index k = 0; k < n; ++k) s.roots[a[k]].label = static_cast<int>(k);
      label_new(s);
    }
    return;
  }
  const std::size_t r = ref->roots.size();
  if (r == 0 || m == 0) {
    label_new(s);
    return;
  }
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(r));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < r; ++j) {
      const cd a = s.roots[i].p, b = ref->roots[j].p;
      double c = std::abs(a - b) / (std::abs(a) + std::abs(b) + 1.0);
      if (s.roots[i].x.size() && ref->roots[j].x.size())
        c += 0.5 * (1.0 - mac_of(s.roots[i].x, ref->roots[j].x));
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = c;
    }
  if (m <= r) {
    const std::vector<int> a = min_cost_assignment(cost);
    for (std::size_t i = 0; i < m; ++i) {
      s.roots[i].from = a[i];
      s.roots[i].label = ref->roots[a[i]].label;
    }
  } else {
    const std::vector<int> a = min_cost_assignment(cost.transpose());
    for (std::size_t j = 0; j < r; ++j) {
      s.roots[a[j]].from = static_cast<int>(j);
      s.roots[a[j]].label = ref->roots[j].label;
    }
    // A root more (two real roots from a pair that met on the real axis): its sibling's label.
    for (Root& x : s.roots)
      if (x.label < 0) {
        double best = 1e300;
        for (const Root& y : s.roots)
          if (y.label >= 0 && std::abs(y.p - x.p) < best) best = std::abs(y.p - x.p), x.label = y.label;
      }
  }
}

// New roots (label -1): a structural label no root holds now, or one that left, when the root
// is near where it was (distance and MAC); else the next memory label.
void Solver::label_new(Sample& s) {
  std::vector<int> unlabelled;
  for (std::size_t i = 0; i < s.roots.size(); ++i)
    if (s.roots[i].label < 0) unlabelled.push_back(static_cast<int>(i));
  if (unlabelled.empty()) return;
  std::vector<Root> free;
  std::vector<bool> held(static_cast<std::size_t>(next_label_), false);
  for (const Root& r : s.roots)
    if (r.label >= 0) held[static_cast<std::size_t>(r.label)] = true;
  for (int k = 0; k < n_; ++k)
    if (!held[static_cast<std::size_t>(k)]) {
      Root r{cd(0.0, P_.omega()(k)), P_.phi().col(k).cast<cd>(), k, -1, 1};
      for (const Root& d : departed_)
        if (d.label == k) r = d;
      free.push_back(r);
    }
  for (const Root& d : departed_)
    if (d.label >= n_ && !held[static_cast<std::size_t>(d.label)]) free.push_back(d);
  if (!free.empty()) {
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(unlabelled.size()),
                         static_cast<Eigen::Index>(free.size()));
    for (std::size_t i = 0; i < unlabelled.size(); ++i)
      for (std::size_t j = 0; j < free.size(); ++j) {
        const Root& a = s.roots[static_cast<std::size_t>(unlabelled[i])];
        const double d =
            std::abs(a.p - free[j].p) / (std::abs(a.p) + std::abs(free[j].p) + 1.0);
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            d + 0.5 * (1.0 - mac_of(a.x, free[j].x));
      }
    if (unlabelled.size() <= free.size()) {
      const std::vector<int> a = min_cost_assignment(cost);
      for (std::size_t i = 0; i < unlabelled.size(); ++i)
        if (cost(static_cast<Eigen::Index>(i), a[i]) < 0.3)
          s.roots[static_cast<std::size_t>(unlabelled[i])].label = free[a[i]].label;
    } else {
      const std::vector<int> a = min_cost_assignment(cost.transpose());
      for (std::size_t j = 0; j < free.size(); ++j)
        if (cost(a[j], static_cast<Eigen::Index>(j)) < 0.3)
          s.roots[static_cast<std::size_t>(unlabelled[a[j]])].label = free[j].label;
    }
  }
  for (int i : unlabelled)
    if (s.roots[static_cast<std::size_t>(i)].label < 0)
      s.roots[static_cast<std::size_t>(i)].label = next_label_++;
}

// ---- the step rules ----

bool Solver::step_ok(const Sample* before, const Sample& a, const Sample& b,
                     double& usage) const {
  usage = 0;
  // The distance to the nearest root it could meet: its conjugate (on the real axis), and the
  // other roots whose modes it shares (MAC >= 0.1, or unknown vectors). Roots of uncoupled modes
  // (e.g. different spanwise numbers on a square plate) pass each other without meeting: their
  // eigenvectors stay apart, and labels follow them.
  auto gap = [](const Sample& s, std::size_t i) {
    const Root& r = s.roots[i];
    double g = r.p.imag() > 0 ? 2.0 * r.p.imag() : 1e300;
    for (std::size_t j = 0; j < s.roots.size(); ++j) {
      if (j == i) continue;
      const Root& q = s.roots[j];
      if (r.x.size() && q.x.size() && mac_of(r.x, q.x) < 0.1) continue;
      g = std::min(g, std::abs(q.p - r.p));
    }
    return g;
  };
  bool ok = true;
  for (std::size_t i = 0; i < b.roots.size(); ++i) {
    const Root& rb = b.roots[i];
    const bool inside_b = !(b.sigma > 0) || rb.p.real() > -b.sigma;
    if (rb.from < 0) {
      // A root that entered Omega during the step: it must still be near its edge.
      if (inside_b && b.sigma > 0 && rb.p.real() > -0.5 * b.sigma) ok = false;
      continue;
    }
    const Root& ra = a.roots[static_cast<std::size_t>(rb.from)];
    const bool inside_a = !(a.sigma > 0) || ra.p.real() > -a.sigma;
    if (!inside_a && !inside_b) continue;
    const double move = std::abs(rb.p - ra.p);
    const double g = std::max(gap(a, static_cast<std::size_t>(rb.from)), gap(b, i));
    if (g < 1e299) {
      usage = std::max(usage, move / (0.5 * g));
      if (move > 0.5 * g) ok = false;
    }
    // Towards the axis, a root's growth rate may rise in one step by at most twice its distance
    // from the axis: a root that keeps its speed is then seen growing at b (the crossing is
    // bracketed, not approached step by step), and one whose growth rate turns back below the
    // axis is sampled near its peak (where the three-point check below looks for a crossing
    // between the samples). Away from the axis, anything goes.
    const double dre = rb.p.real() - ra.p.real();
    if (dre > 0 && ra.p.real() < -floor_) {
      const double d = -ra.p.real();
      usage = std::max(usage, dre / (2.0 * d));
      if (!(dre <= 2.0 * d)) ok = false;
    }
    // Three-point check: the parabola in log lambda through the root's growth rates at the
    // sample before a, at a and at b peaks above the axis between a and b: a crossing and a
    // return unseen by the samples; sample there.
    if (before && ra.from >= 0 && a.lambda > 0 && before->lambda > 0) {
      const Root& r0 = before->roots[static_cast<std::size_t>(ra.from)];
      const double u0 = std::log(before->lambda), u1 = std::log(a.lambda), u2 = std::log(b.lambda);
      const double y0 = r0.p.real(), y1 = ra.p.real(), y2 = rb.p.real();
      const double d01 = (y1 - y0) / (u1 - u0), d12 = (y2 - y1) / (u2 - u1);
      const double c2 = (d12 - d01) / (u2 - u0);  // y = y1 + d01 (u - u1) + c2 (u - u0)(u - u1)
      if (c2 < 0) {
        const double us = 0.5 * (u0 + u1) - 0.5 * d01 / c2;  // the vertex
        if (us > u1 && us < u2) {
          const double ys = y1 + d01 * (us - u1) + c2 * (us - u0) * (us - u1);
          if (ys > floor_ && y2 <= floor_) ok = false;
        }
      }
    }
  }
  return ok;
}

// ---- the onset ----

std::vector<cd> Solver::by_label(const Sample& s) const {
  std::vector<cd> v(static_cast<std::size_t>(next_label_), cd(kNaN, kNaN));
  for (const Root& r : s.roots) {
    if (r.label < 0) continue;
    cd& slot = v[static_cast<std::size_t>(r.label)];
    if (std::isnan(slot.real()) || r.p.real() > slot.real()) slot = r.p;
  }
  return v;
}

void Solver::record(const Sample& s, RootLocus& locus) const {
  locus.lambda.push_back(s.lambda);
  locus.p.push_back(by_label(s));
}

void Solver::finish_onset(const Sample& below, const Sample& above, const Root& crit,
                          double lambda, CertifiedOnset& out) {
  out.found = true;
  out.lambda_crit = lambda;
  out.p = crit.p;
  out.frequency = std::abs(crit.p.imag());
  out.mode = crit.x.size() ? normalize_mode(crit.x) : Eigen::VectorXcd();
  out.branch = crit.label;
  out.kind = is_real(crit.p) || std::abs(crit.p.imag()) <= 1e-9 * std::max(1.0, P_.omega()(0))
                 ? InstabilityKind::Divergence
                 : InstabilityKind::Flutter;
  // Coalescence flutter: the critical root's partner (the other root of the merging pair, within
  // 15 % of it and sharing its mode shape, MAC >= 0.5). Which of the two roots "is" which mode
  // after they have met is a matter of how the meeting was sampled (exactly at an exceptional
  // point, to the last bits near one), so the pair's lower label is reported: the same answer
  // whatever the sampling (with or without a root locus, CSV or HDF5).
  for (const Root& r : above.roots)
    if (r.label >= 0 && r.label != crit.label &&
        std::abs(r.p - crit.p) <= 0.15 * std::max(1.0, std::abs(crit.p)) &&
        (r.x.size() == 0 || crit.x.size() == 0 || mac_of(r.x, crit.x) >= 0.5))
      out.branch = std::min(out.branch, r.label);
  Certificate& c = out.certificate;
  c.method = P_.polynomial() ? CertificateMethod::Companion : CertificateMethod::ArgumentPrinciple;
  c.lambda_below = below.lambda;
  c.lambda_above = above.lambda;
  c.unstable_above = above.unstable;
  c.roots_counted = below.counted;
  c.sigma = below.sigma;
  c.radius = below.radius;
  c.floor = floor_;
}

bool Solver::refine(const Sample& a, const Sample& b, CertifiedOnset& out) {
  return P_.polynomial() ? refine_polynomial(a, b, out) : refine_transcendental(a, b, out);
}

// Bisection on the count, accelerated by the regula falsi (Illinois) on the largest growth rate.
// Every iterate is a dense eigen-solve: the bracket is certified at each step.
bool Solver::refine_polynomial(const Sample& a0, const Sample& b0, CertifiedOnset& out) {
  auto growth = [&](const Sample& s) {
    double g = -1e300;
    for (const Root& r : s.roots) g = std::max(g, r.p.real());
    return g - floor_;
  };
  Sample a = a0, b = b0;
  if (a.lambda == 0.0) {
    // From the structure (lambda = 0): down in powers of 1/16 first, to a stable lambda > 0.
    // Below lambda_zero (1e-6 of the lowest stiffness omega_1^2) an onset is "at any flow": the
    // growth rates there are of the order of the noise floor's.
    const double w1 = P_.omega().size() ? P_.omega()(0) : 1.0;
    const double lambda_zero = 1e-6 * std::max(1.0, w1 * w1);
    while (a.lambda == 0.0) {
      if (b.lambda < lambda_zero) {
        // Unstable at every lambda > 0 tested: the onset is at lambda -> 0.
        Sample above = sample(b.lambda, &a, nullptr, true);
        const Root* crit = &above.roots.front();
        for (const Root& r : above.roots)
          if (r.p.real() > crit->p.real()) crit = &r;
        finish_onset(a, above, *crit, 0.0, out);
        out.roots = by_label(above);
        out.notes.push_back(fmt::format(
            "unstable at every lambda > 0 (tested down to {:.3g}), though stable without flow: "
            "the flow destabilizes the panel at any speed",
            b.lambda));
        return true;
      }
      Sample s = sample(b.lambda / 16.0, &a, nullptr);
      if (s.unstable > 0)
        b = std::move(s);
      else
        a = std::move(s);
    }
  }
  double fa = growth(a), fb = growth(b);
  int side = 0;
  double width2 = 1e300, width1 = 1e300;  // the bracket two and one iterations ago
  for (int it = 0; it < 200 && b.lambda - a.lambda > o_.rel_tolerance * b.lambda; ++it) {
    double m = b.lambda - fb * (b.lambda - a.lambda) / (fb - fa);
    const double width = b.lambda - a.lambda;
    // Regula falsi while it shrinks the bracket (by half in two iterations at least); else
    // bisection (a coalescence: the growth is flat, 0, below it and grows like a square root
    // above, where the regula falsi crawls).
    if (!(m > a.lambda + 1e-3 * width && m < b.lambda - 1e-3 * width) || width > 0.5 * width2)
      m = 0.5 * (a.lambda + b.lambda);
    width2 = width1;
    width1 = width;
    Sample s = sample(m, &a, nullptr, false, false);
    const double fm = growth(s);
    if (s.unstable > 0) {
      b = std::move(s);
      fb = fm;
      if (side == 1) fa *= 0.5;
      side = 1;
    } else {
      a = std::move(s);
      fa = fm;
      if (side == -1) fb *= 0.5;
      side = -1;
    }
  }
  // The flutter point with the eigenvectors, labelled against the scan's stable side.
  Sample above = sample(b.lambda, &a0, nullptr, true);
  if (above.unstable == 0) {
    out.failed = true;
    out.reason = fmt::format("the onset near lambda = {} could not be confirmed", b.lambda);
    return false;
  }
  const Root* crit = &above.roots.front();
  for (const Root& r : above.roots)
    if (r.p.real() > crit->p.real()) crit = &r;
  finish_onset(a, above, *crit, above.lambda, out);
  out.roots = by_label(above);
  return true;
}

// Newton on the crossing root with a bracketed secant (Illinois) in log lambda, then the
// certificate: every root of Omega counted just below (none growing) and just above (one at
// least). When the count below shows another growing root, the onset is earlier: again there.
bool Solver::refine_transcendental(const Sample& a0, const Sample& b0, CertifiedOnset& out) {
  Sample a = a0, b = b0;
  for (int round = 0; round < 6; ++round) {
    // The crossing candidates: b's growing roots, each with its root at a (same label).
    double best = 1e300;
    Root best_root;
    for (const Root& rb : b.roots) {
      if (!(rb.p.real() > floor_)) continue;
      const Root* ra = nullptr;
      for (const Root& r : a.roots)
        if (r.label == rb.label) ra = &r;
      Root lo = ra ? *ra : rb, hi = rb;
      double ua = std::log(a.lambda), ub = std::log(b.lambda);
      double fa = lo.p.real() - floor_, fb = hi.p.real() - floor_;
      if (!ra || !(fa <= 0)) {
        // No stable partner at a (the root entered Omega in the step): bisection on it alone.
        lo = rb;
        fa = -1.0;
      }
      Root rm = hi;
      double um = ub;
      int side = 0;
      const double tol = 0.1 * o_.rel_tolerance;
      for (int it = 0; it < 80 && ub - ua > tol; ++it) {
        um = ub - fb * (ub - ua) / (fb - fa);
        if (!(um > ua && um < ub) || it % 4 == 3) um = 0.5 * (ua + ub);
        const double t = (um - ua) / (ub - ua);
        rm = Root{lo.p + t * (hi.p - lo.p), (lo.x + t * (hi.x - lo.x)).normalized(), rb.label, -1, 1};
        if (newton(std::exp(um), rm, 30) < 0) {
          um = 0.5 * (ua + ub);
          rm = Root{0.5 * (lo.p + hi.p), (0.5 * (lo.x + hi.x)).normalized(), rb.label, -1, 1};
          if (newton(std::exp(um), rm, 50) < 0) break;
        }
        const double fm = rm.p.real() - floor_;
        if (fm > 0) {
          ub = um, fb = fm, hi = rm;
          if (side == 1) fa *= 0.5;
          side = 1;
        } else {
          ua = um, fa = fm, lo = rm;
          if (side == -1) fb *= 0.5;
          side = -1;
        }
        if (std::abs(fm) <= 1e-14 * std::abs(rm.p)) break;
      }
      if (std::exp(um) < best) best = std::exp(um), best_root = rm;
    }
    if (best > 1e299) {
      out.failed = true;
      out.reason = fmt::format("no growing root to refine between lambda = {} and {}", a.lambda,
                               b.lambda);
      return false;
    }
    // The certificate around the refined onset.
    bool earlier = false;
    for (double delta = 1e-6; delta <= 1e-3 && !earlier; delta *= 10) {
      const double l_lo = std::max(a.lambda, best * (1 - delta));
      const double l_hi = std::min(b.lambda, best * (1 + delta));
      Sample lo = l_lo == a.lambda ? a : sample(l_lo, &a, &b);
      if (!lo.ok) {
        out.failed = true;
        out.reason = lo.why;
        return false;
      }
      if (lo.unstable > 0) {
        // Another root grew earlier: the onset is in (a, l_lo].
        b = std::move(lo);
        earlier = true;
        break;
      }
      Sample hi = l_hi == b.lambda ? b : sample(l_hi, &a, &b);
      if (!hi.ok) {
        out.failed = true;
        out.reason = hi.why;
        return false;
      }
      if (hi.unstable == 0) continue;  // not yet above it: a wider certificate
      finish_onset(lo, hi, best_root, best, out);
      // Every label's root at the onset (Newton from the certificate's lower sample).
      Sample at;
      at.lambda = best;
      for (const Root& r : lo.roots) {
        Root q = r;
        if (r.label == best_root.label)
          q = best_root;
        else if (newton(best, q, 20) < 0)
          q = r;
        at.roots.push_back(q);
      }
      out.roots = by_label(at);
      return true;
    }
    if (!earlier) {
      out.failed = true;
      out.reason = fmt::format(
          "the onset near lambda = {} could not be certified (no growing root counted just "
          "above it)",
          best);
      return false;
    }
  }
  out.failed = true;
  out.reason = "the onset could not be certified (the count kept finding earlier growing roots)";
  return false;
}

// The stages of run(): true when they settled the point (out holds it).
bool Solver::without_flow(CertifiedOnset& out) {
  // The structure alone (lambda = 0), whatever the aerodynamics: unstable there, the panel is
  // unstable without flow.
  if (o_.lambda_from != 0.0) return false;
  std::vector<cd> p;
  structure_roots(p);
  ++evaluations_;
  int growing = 0;
  cd worst(-1e300, 0.0);
  for (cd r : p)
    if (r.real() > floor_) {
      ++growing;
      if (r.real() > worst.real()) worst = r;
    }
  if (growing == 0) return false;
  out.found = true;
  out.kind = InstabilityKind::UnstableWithoutFlow;
  out.lambda_crit = 0;
  out.p = worst;
  out.frequency = std::abs(worst.imag());
  const double w2 = P_.stiffness_eigenvalues().minCoeff();
  out.notes.push_back(
      w2 < 0 ? fmt::format("the stiffness has a negative eigenvalue (omega^2 = {:.6g}): the flat "
                           "panel buckles without flow",
                           w2)
             : fmt::format("the structure alone has a growing root p = {}", to_text(worst)));
  out.certificate.method = CertificateMethod::Companion;
  out.certificate.unstable_above = growing;
  out.certificate.roots_counted = 2 * n_;
  out.certificate.floor = floor_;
  return true;
}

bool Solver::negative_flow_damping(CertifiedOnset& out) {
  // An undamped structure whose flow damping is negative at vanishing flow (supersonic piston
  // theory below M = sqrt(2)): every mode's root leaves the axis to the right at first order,
  // Re p ~ -phi_k^T Ca(lambda) phi_k / 2 > 0 for every lambda > 0 (phi M-orthonormal), so the
  // onset is lambda -> 0 (a scan would only find where that growth passes the noise floor).
  if (P_.polynomial() && o_.lambda_from == 0.0) {
    std::vector<cd> p;
    structure_roots(p);
    bool undamped = true;
    for (cd r : p) undamped = undamped && std::abs(r.real()) <= floor_;
    if (undamped) {
      Eigen::MatrixXd K1, C1;
      P_.operators(1.0, K1, C1);
      const Eigen::MatrixXd Ca = C1 - P_.damping();
      const Eigen::VectorXd d = (P_.phi().transpose() * Ca * P_.phi()).diagonal();
      Eigen::Index k = 0;
      const double dmin = d.minCoeff(&k);
      if (dmin < -1e-12 * std::max(1.0, d.cwiseAbs().maxCoeff())) {
        out.found = true;
        out.kind = InstabilityKind::Flutter;
        out.lambda_crit = 0;
        out.p = cd(0.0, P_.omega()(k));
        out.frequency = P_.omega()(k);
        out.branch = static_cast<int>(k);
        out.mode = normalize_mode(P_.phi().col(k).cast<cd>());
        out.notes.push_back(fmt::format(
            "the flow's damping of mode {} is negative at vanishing flow and the structure is "
            "undamped: unstable at every lambda > 0",
            k + 1));
        out.certificate.method = CertificateMethod::Companion;
        out.certificate.roots_counted = 2 * n_;
        out.certificate.floor = floor_;
        return true;
      }
    }
  }
  return false;
}

// Unstable where the scan starts (lambda_from, or the potential flow's first lambda): down by
// growth_factor to a stable lambda; the onset is between the two. `first` becomes that stable
// sample (for a root locus from there). False when a sample failed (out.reason says why).
bool Solver::descend(Sample& first, CertifiedOnset& out) {
  auto largest = [](const Sample& s) {
    const Root* c = &s.roots.front();
    for (const Root& r : s.roots)
      if (r.p.real() > c->p.real()) c = &r;
    return *c;
  };
  const double start = first.lambda;
  Sample up = first;
  for (;;) {
    const double l = up.lambda / o_.growth_factor;
    if (l < 1e-6 * std::max(start, 1.0)) {
      // Unstable at every lambda down to here, stable without flow: the onset is lambda -> 0.
      const Root crit = largest(up);
      out.found = true;
      out.lambda_crit = 0;
      out.p = crit.p;
      out.frequency = std::abs(crit.p.imag());
      out.branch = crit.label;
      out.mode = crit.x.size() ? normalize_mode(crit.x) : Eigen::VectorXcd();
      out.kind = is_real(crit.p) ? InstabilityKind::Divergence : InstabilityKind::Flutter;
      out.notes.push_back(fmt::format(
          "unstable at every lambda down to {:.3g}, though stable without flow: the flow "
          "destabilizes the panel at any speed (negative aerodynamic damping or stiffness)",
          up.lambda));
      out.certificate.method =
          P_.polynomial() ? CertificateMethod::Companion : CertificateMethod::ArgumentPrinciple;
      out.certificate.lambda_above = up.lambda;
      out.certificate.unstable_above = up.unstable;
      out.certificate.roots_counted = up.counted;
      out.certificate.floor = floor_;
      out.roots = by_label(up);
      return true;
    }
    Sample down = sample(l, &up, nullptr);
    if (!down.ok) {
      out.reason = down.why;
      return false;
    }
    if (down.unstable == 0) {
      if (!refine(down, up, out)) return false;
      if (o_.locus.empty()) {
        record(down, out.locus);
        out.locus.lambda.push_back(out.lambda_crit);
        out.locus.p.push_back(out.roots);
      }
      first = std::move(down);
      return true;
    }
    up = std::move(down);
  }
}

// From `first` (stable, every root known) up to the onset (searching; refined there) and on to
// the last locus lambda. The accepted samples are returned for the root locus. False when a
// sample failed at the smallest step (out.reason says why).
bool Solver::scan(std::vector<Sample>& accepted, bool searching, CertifiedOnset& out) {
  const double hmax = std::log(o_.max_factor), hmin = 1e-7;
  const double end_locus = o_.locus.empty() ? 0.0 : o_.locus.back();
  if (o_.locus.empty() && searching) record(accepted.front(), out.locus);
  double h = 0.25 * hmax;          // the next log-lambda step
  double first_step = std::min(1.0, o_.lambda_limit);  // the step from lambda = 0
  while (true) {
    const Sample& cur = accepted.back();
    const double end = searching ? o_.lambda_limit : std::min(o_.lambda_limit, end_locus);
    if (cur.lambda >= end * (1 - 1e-12)) break;
    const bool from_zero = cur.lambda == 0.0;
    const double next = from_zero ? std::min(first_step, end) : std::min(cur.lambda * std::exp(h), end);
    const double step = from_zero ? 0.0 : std::log(next / cur.lambda);
    // Whether the step can still be made smaller (else it is taken as it is).
    const bool can_shrink = from_zero ? next > 1e-6 : step > hmin;
    auto shrink = [&] {
      if (from_zero)
        first_step = 0.25 * next;
      else
        h = 0.5 * step;
    };
    const Sample* ref2 = accepted.size() >= 2 ? &accepted[accepted.size() - 2] : nullptr;
    Sample s = sample(next, &cur, ref2);
    if (!s.ok) {
      if (!can_shrink) {
        out.reason = s.why;
        return false;
      }
      shrink();
      continue;
    }
    if (searching && s.unstable > 0) {
      if (!refine(cur, s, out)) return false;
      searching = false;
      if (o_.locus.empty()) {
        out.locus.lambda.push_back(out.lambda_crit);
        out.locus.p.push_back(out.roots);
        break;
      }
    }
    double usage = 0;
    const bool rules_ok = step_ok(ref2, cur, s, usage);
    if (!rules_ok && can_shrink) {
      shrink();
      continue;
    }
    // Roots that left Omega are remembered, to give them their label back when they return.
    for (const Root& r : cur.roots) {
      bool still = false;
      for (const Root& q : s.roots) still = still || q.label == r.label;
      if (!still) {
        departed_.erase(std::remove_if(departed_.begin(), departed_.end(),
                                       [&](const Root& d) { return d.label == r.label; }),
                        departed_.end());
        departed_.push_back(r);
      }
    }
    accepted.push_back(std::move(s));
    ++out.steps;
    if (o_.locus.empty() && searching) record(accepted.back(), out.locus);
    if (from_zero) {
      h = 0.25 * hmax;
    } else if (usage < 0.3) {
      h = std::min(hmax, 2.0 * step);
    } else if (usage > 0.8) {
      h = std::max(0.7 * step, hmin);
    } else {
      h = std::max(step, hmin);
    }
  }
  return true;
}

CertifiedOnset Solver::run() {
  CertifiedOnset out;
  o_.validate();
  auto finish = [&]() {
    out.certificate.samples = samples_;
    out.certificate.evaluations = evaluations_;
    out.labels = next_label_;
    for (auto& row : out.locus.p) row.resize(static_cast<std::size_t>(next_label_), cd(kNaN, kNaN));
    if (!out.roots.empty()) out.roots.resize(static_cast<std::size_t>(next_label_), cd(kNaN, kNaN));
    const std::string note = P_.note(out.lambda_crit);
    if (!note.empty()) out.notes.push_back(note);
    return out;
  };
  auto fail = [&](const std::string& why) {
    out = CertifiedOnset{};
    out.failed = true;
    out.reason = why;
    return finish();
  };
  if (without_flow(out) || negative_flow_damping(out)) return finish();
  const double start = o_.lambda_from > 0 ? o_.lambda_from : P_.first_lambda();
  Sample first = sample(start, nullptr, nullptr);
  if (!first.ok) return fail(first.why);
  bool searching = true;
  if (first.unstable > 0) {
    if (!descend(first, out)) return fail(out.reason);
    if (o_.locus.empty() || out.lambda_crit == 0.0) return finish();
    searching = false;
  }
  std::vector<Sample> accepted{first};
  if (!scan(accepted, searching, out)) return fail(out.reason);
  // The root locus at the asked lambdas, each from the nearest accepted lambda below it (the
  // scan itself does not depend on them: the same onset and labels with and without a locus).
  for (double l : o_.locus) {
    if (l > accepted.back().lambda * (1 + 1e-12)) break;  // beyond the scan (the limit)
    std::size_t k = 0;
    while (k + 1 < accepted.size() && accepted[k + 1].lambda <= l) ++k;
    const Sample& ref = accepted[k];
    if (l == ref.lambda) {
      record(ref, out.locus);
      continue;
    }
    const Sample* ref2 = k > 0 ? &accepted[k - 1] : nullptr;
    Sample s = sample(l, &ref, ref2);
    if (!s.ok) return fail(s.why);
    record(s, out.locus);
  }
  if (!out.found) out.roots = by_label(accepted.back());
  return finish();
}

}  // namespace

CertifiedOnset certified_onset(const LinearPanel& panel, const CertifiedOptions& options) {
  Solver s(panel, options);
  return s.run();
}

}  // namespace taifun::stability
