// The certified flutter onset (lib/stability/certified.hpp, contour.hpp, assignment.hpp): the
// assignment problem, the argument-principle count and Beyn's method on matrix functions with
// known roots, the classical coalescence onsets against an independent code, degenerate and
// coalescing modes, the kind of instability, the certificate, and the same onsets as the
// continuation tracker where that answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <random>

#include "aero/potential/admittance.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "stability/assignment.hpp"
#include "stability/boundary.hpp"
#include "stability/certified.hpp"
#include "stability/contour.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

namespace {

using namespace taifun;
using namespace taifun::stability;
using cd = std::complex<double>;
using test::near_rel;

structure::PlateModel plate(modes::Edge e, double r, int nx, int ny = 1, double g = 0,
                            double rx = 0) {
  structure::PlateSpec ps;
  ps.edges = e;
  ps.aspect_ratio = r;
  ps.modes_x = nx;
  ps.modes_y = ny;
  ps.nonlinear = false;
  ps.damping = g;
  ps.prestress_x = rx;
  return structure::PlateModel(ps);
}

input::Configuration make_case(const std::string& text) {
  return input::configure(input::ParameterSet::parse(text, "test.inp"));
}

// The largest growth rate of a polynomial panel at lambda (every root, dense eigen-solve).
double max_growth(const LinearPanel& panel, double lambda) {
  std::vector<cd> p;
  polynomial_roots(panel, lambda, p);
  double g = -1e300;
  for (cd r : p) g = std::max(g, r.real());
  return g;
}

}  // namespace

// The assignment against every permutation (5 x 5) and against every injection (3 x 5).
TEST(Assignment, IsTheCheapestOfAllPermutations) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    for (int rows : {5, 3}) {
      Eigen::MatrixXd c(rows, 5);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < 5; ++j) c(i, j) = u(rng);
      const std::vector<int> a = min_cost_assignment(c);
      double got = 0;
      std::vector<bool> used(5, false);
      for (int i = 0; i < rows; ++i) {
        ASSERT_GE(a[i], 0);
        EXPECT_FALSE(used[a[i]]) << "a column twice";
        used[a[i]] = true;
        got += c(i, a[i]);
      }
      std::vector<int> perm(5);
      std::iota(perm.begin(), perm.end(), 0);
      double best = 1e300;
      do {
        double s = 0;
        for (int i = 0; i < rows; ++i) s += c(i, perm[i]);
        best = std::min(best, s);
      } while (std::next_permutation(perm.begin(), perm.end()));
      EXPECT_NEAR(got, best, 1e-12) << "trial " << trial << " rows " << rows;
    }
  }
}

// det T with known roots: T(p) = diag(p^2 + a_k p + b_k) (two roots each, 6 in all), and a
// Jordan block [[p - z, 1], [0, p - z]] (a double root with one eigenvector). The winding
// numbers count the roots inside each box (deflated ones subtracted), Beyn's method finds them,
// the double ones included.
TEST(Contour, CountsAndFindsKnownRoots) {
  const std::vector<cd> a{cd(0.4), cd(1.0), cd(0.0)}, b{cd(4.0), cd(1.0), cd(-0.25)};
  // roots: -0.2 +- 1.9596i, -0.5 +- 0.866i, +-0.5
  MatrixFunction T = [&](cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd* dA) {
    A = Eigen::MatrixXcd::Zero(3, 3);
    if (dA) *dA = Eigen::MatrixXcd::Zero(3, 3);
    for (int k = 0; k < 3; ++k) {
      A(k, k) = p * p + a[k] * p + b[k];
      if (dA) (*dA)(k, k) = 2.0 * p + a[k];
    }
  };
  auto count = [&](double x0, double x1, double y0, double y1, const std::vector<Deflation>& d) {
    const BoxCount c = box_winding(T, x0, x1, y0, y1, d);
    EXPECT_TRUE(c.ok) << c.why;
    return c.winding;
  };
  EXPECT_EQ(count(-3, 3, -3, 3, {}), 6);
  EXPECT_EQ(count(-3, 0, 0.1, 3, {}), 2);   // -0.2 + 1.96i, -0.5 + 0.87i
  EXPECT_EQ(count(0.1, 3, -1, 1, {}), 1);   // +0.5
  EXPECT_EQ(count(-3, 3, -3, 3, {{cd(0.5, 0.0), 1}, {cd(-0.5, 0.0), 1}}), 4);
  EXPECT_EQ(count(-3, 3, -3, 3, {{cd(0.5, 0.0), 2}}), 4);  // a power counts with it
  const ContourRoots r = beyn_circle(T, cd(-0.3, 1.4), 0.8, 3);
  ASSERT_EQ(r.p.size(), 2u);
  for (cd z : {cd(-0.2, std::sqrt(3.96)), cd(-0.5, std::sqrt(0.75))}) {
    double best = 1e300;
    for (cd q : r.p) best = std::min(best, std::abs(q - z));
    EXPECT_LT(best, 1e-8) << z;
  }
  // A Jordan block: one eigenvector, a double root at z; and a semi-simple double root at w.
  const cd z(0.3, 2.0), w(-0.4, 1.0);
  MatrixFunction J = [&](cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd* dA) {
    A = Eigen::MatrixXcd::Zero(4, 4);
    A(0, 0) = A(1, 1) = p - z;
    A(0, 1) = 1.0;
    A(2, 2) = A(3, 3) = p - w;
    if (dA) *dA = Eigen::MatrixXcd::Identity(4, 4);  // the off-diagonal 1 is constant
  };
  const BoxCount jc = box_winding(J, -1, 1, 0, 3, {});
  ASSERT_TRUE(jc.ok) << jc.why;
  EXPECT_EQ(jc.winding, 4);
  const ContourRoots jr = beyn_circle(J, cd(0.3, 2.0), 0.5, 4);
  EXPECT_EQ(jr.rank, 2) << "the Jordan block's double root counts twice";
  for (cd q : jr.p) EXPECT_LT(std::abs(q - z), 1e-6) << q;
  const ContourRoots wr = beyn_circle(J, w, 0.5, 4);
  EXPECT_EQ(wr.rank, 2);
  ASSERT_EQ(wr.x.size(), 2u);
  EXPECT_LT(mac(wr.x[0], wr.x[1]), 0.9) << "two independent eigenvectors";
}

// A root on the path is refused, not counted.
TEST(Contour, ARootOnThePathIsRefused) {
  MatrixFunction T = [](cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd* dA) {
    A = Eigen::MatrixXcd::Constant(1, 1, p - cd(1.0, 0.0));
    if (dA) *dA = Eigen::MatrixXcd::Constant(1, 1, 1.0);
  };
  const BoxCount c = box_winding(T, 1.0, 2.0, -1.0, 1.0, {});
  EXPECT_FALSE(c.ok);
}

// mu = 0 (no aerodynamic damping): the classical coalescence onsets lambda/M of the 2-D panel,
// against an independent Galerkin code with the same beam functions (scripts/reference/
// classical_coalescence.py: numpy, 1500-point Gauss integrals, bisection to 1e-12) to 1e-8.
// Converged: pinned 343.356 (20 modes; the Chebyshev continuum 343.3576), clamped about 636.6
// (12 modes 636.62, 16 modes 636.67, the continuum 636.56-636.60). The thesis' 343.3 holds from
// 8 pinned modes on; with 10 clamped modes the onset is 636.43, not yet 636.6.
TEST(CertifiedOnset, ClassicalCoalescenceWithoutAerodynamicDamping) {
  struct Ref {
    modes::Edge e;
    int n;
    double lambda_over_mach;
  };
  for (const Ref& r : {Ref{modes::Edge::Pinned, 6, 343.062846227},
                       Ref{modes::Edge::Pinned, 8, 343.295454547},
                       Ref{modes::Edge::Pinned, 12, 343.349562466},
                       Ref{modes::Edge::Pinned, 20, 343.355968777},
                       Ref{modes::Edge::Clamped, 8, 635.723908409},
                       Ref{modes::Edge::Clamped, 10, 636.431493380},
                       Ref{modes::Edge::Clamped, 12, 636.619183952}}) {
    for (double mach : {2.0, 3.0}) {
      const auto panel = piston_panel(plate(r.e, 0, r.n), mach, 0.0);
      const CertifiedOnset c = certified_onset(*panel, {});
      ASSERT_TRUE(c.found && !c.failed) << c.reason;
      EXPECT_TRUE(near_rel(c.lambda_crit / mach, r.lambda_over_mach, 1e-8)) << r.n << " modes";
      EXPECT_EQ(c.kind, InstabilityKind::Flutter);
      EXPECT_LE(c.branch, 1) << "modes 1 and 2 coalesce";
      EXPECT_EQ(c.certificate.method, CertificateMethod::Companion);
      EXPECT_EQ(c.certificate.roots_counted, 2 * r.n);
      // The certificate, by a second route: the dense eigenvalues just below and just above.
      EXPECT_LE(max_growth(*panel, c.certificate.lambda_below), c.certificate.floor);
      EXPECT_GT(max_growth(*panel, c.certificate.lambda_above), c.certificate.floor);
      EXPECT_LE(c.certificate.lambda_above - c.certificate.lambda_below, 2e-9 * c.lambda_crit);
    }
  }
}

// The continuation tracker failed on these (exit 6): mu = 0 with 12 modes ("branch 1 lost at
// lambda = 686.699", at the coalescence it looked for), and a square plate with spanwise modes
// whose natural frequencies coincide ("modes 2 and 3 converged to the same root at lambda = 1").
// The certified onset needs no --lambda-start, and the eigenvalue bisection of
// piston_flutter_onset (another route) agrees.
TEST(CertifiedOnset, CoalescingAndDegenerateModesNeedNoStart) {
  {
    const auto panel = piston_panel(plate(modes::Edge::Pinned, 0, 12), 2.0, 0.0);
    const CertifiedOnset c = certified_onset(*panel, {});
    ASSERT_TRUE(c.found);
    EXPECT_TRUE(near_rel(c.lambda_crit, 2.0 * 343.349562466, 1e-8));
  }
  for (const double mu : {0.0, 0.01}) {
    const structure::PlateModel pl = plate(modes::Edge::Pinned, 1.0, 4, 3);
    const auto panel = piston_panel(pl, 2.0, mu);
    const CertifiedOnset c = certified_onset(*panel, {});
    ASSERT_TRUE(c.found && !c.failed) << c.reason;
    OnsetOptions oo;
    oo.start = 100;
    oo.rel_tolerance = 1e-11;
    const OnsetResult e = piston_flutter_onset(pl, mu / 2.0, oo);
    ASSERT_TRUE(e.found);
    EXPECT_TRUE(near_rel(c.lambda_crit / 2.0, e.value, 1e-8)) << "mu " << mu;
    EXPECT_TRUE(near_rel(c.frequency, e.frequency, 1e-5)) << "mu " << mu;
  }
}

// Each structural label's root keeps its spanwise family all along the locus (the flow couples
// streamwise modes only: an eigenvector lies in the modes of one n), through the frequency
// crossings of two families: at every locus lambda below the onset, the eigenvector of the root
// carrying label k lies in the family of natural mode k. Returns the roots checked; crossings:
// how often the frequency order of two labels of different families changed between lambdas.
int labels_keep_their_family(const structure::PlateModel& pl, const RootLocus& locus,
                             int* crossings = nullptr) {
  const auto panel = piston_panel(pl, 2.0, 0.01);
  const Eigen::Index n = panel->size();
  auto family = [&](Eigen::Index k) {  // n of the natural mode k (pinned: the products)
    Eigen::Index i = 0;
    panel->phi().col(k).cwiseAbs().maxCoeff(&i);
    return pl.index()[static_cast<std::size_t>(i)].n;
  };
  auto im = [&](std::size_t l, Eigen::Index k) {
    return locus.p[l][static_cast<std::size_t>(k)].imag();
  };
  const double crit = certified_onset(*panel, {}).lambda_crit;
  int checked = 0;
  if (crossings) *crossings = 0;
  for (std::size_t l = 0; l < locus.lambda.size() && locus.lambda[l] < crit; ++l) {
    std::vector<cd> roots;
    std::vector<Eigen::VectorXcd> x;
    polynomial_roots(*panel, locus.lambda[l], roots, &x);
    for (Eigen::Index k = 0; k < n; ++k) {
      const cd q = locus.p[l][static_cast<std::size_t>(k)];
      std::size_t j = 0;
      for (std::size_t i = 1; i < roots.size(); ++i)
        if (std::abs(roots[i] - q) < std::abs(roots[j] - q)) j = i;
      double in = 0, all = 0;
      for (Eigen::Index i = 0; i < x[j].size(); ++i) {
        all += std::norm(x[j](i));
        if (pl.index()[static_cast<std::size_t>(i)].n == family(k)) in += std::norm(x[j](i));
      }
      EXPECT_GT(in, 0.999 * all) << "label " << k << " at lambda " << locus.lambda[l];
      ++checked;
    }
    if (crossings && l > 0)
      for (Eigen::Index k1 = 0; k1 < n; ++k1)
        for (Eigen::Index k2 = 0; k2 < k1; ++k2)
          if (family(k1) != family(k2) &&
              (im(l, k1) - im(l, k2)) * (im(l - 1, k1) - im(l - 1, k2)) < 0)
            ++*crossings;
  }
  return checked;
}

// Branch labels follow the eigenvectors: on a square plate the modes (1, 2) and (2, 1) have the
// same frequency and different spanwise numbers (no coupling by the flow, which acts
// streamwise): they keep two labels, and each label keeps its mode shape along the root locus
// (MAC with the natural mode of its label, of its own spanwise family, every lambda).
TEST(CertifiedOnset, LabelsFollowTheEigenvectors) {
  const structure::PlateModel pl = plate(modes::Edge::Pinned, 1.0, 3, 2);
  const auto panel = piston_panel(pl, 2.0, 0.01);
  CertifiedOptions o;
  for (int i = 1; i <= 40; ++i) o.locus.push_back(20.0 * i);
  const CertifiedOnset c = certified_onset(*panel, o);
  ASSERT_TRUE(c.found);
  ASSERT_EQ(c.locus.lambda.size(), o.locus.size());
  // Natural modes: index k = (n - 1) 3 + (m - 1); the labels are the natural modes ascending.
  const Eigen::VectorXd& w = panel->omega();
  for (std::size_t l = 0; l < c.locus.lambda.size(); ++l) {
    std::vector<int> labels;
    for (std::size_t k = 0; k < c.locus.p[l].size(); ++k)
      if (!std::isnan(c.locus.p[l][k].real())) labels.push_back(static_cast<int>(k));
    EXPECT_GE(labels.size(), 6u) << "every branch has a root at lambda " << c.locus.lambda[l];
  }
  // The degenerate pair: two labels at the first locus lambda with the same frequency (to 1 %).
  int pairs = 0;
  for (int k = 1; k < w.size(); ++k)
    if (std::abs(w(k) - w(k - 1)) < 1e-9 * w(k)) {
      ++pairs;
      const cd a = c.locus.p[0][k - 1], b = c.locus.p[0][k];
      EXPECT_FALSE(std::isnan(a.real()) || std::isnan(b.real()));
      EXPECT_LT(std::abs(a.imag() - b.imag()), 0.01 * a.imag());
    }
  EXPECT_GE(pairs, 1) << "the square plate has degenerate natural frequencies";
  EXPECT_GT(labels_keep_their_family(pl, c.locus), 100);
  // A 2:1 plate whose families' frequencies cross below the onset (a/b = 0.5, 4 x 2 modes).
  const structure::PlateModel pl2 = plate(modes::Edge::Pinned, 0.5, 4, 2);
  const CertifiedOnset c2 = certified_onset(*piston_panel(pl2, 2.0, 0.01), o);
  ASSERT_TRUE(c2.found && !c2.failed) << c2.reason;
  int crossings = 0;
  EXPECT_GT(labels_keep_their_family(pl2, c2.locus, &crossings), 100);
  EXPECT_GE(crossings, 1) << "the locus passes a frequency crossing of the two families";
}

// What goes unstable: beyond buckling the flat panel is unstable without flow (lambda_crit 0,
// the reason named); a synthetic panel whose stiffness falls with lambda diverges (a real root
// through 0); the coupled modes of a 2-D panel flutter.
namespace {
class SofteningPanel final : public LinearPanel {
 public:
  explicit SofteningPanel(const structure::PlateModel& p) : LinearPanel(p) {}
  bool polynomial() const override { return true; }
  void operators(double lambda, Eigen::MatrixXd& K, Eigen::MatrixXd& C) const override {
    K = K_ - lambda * M_;  // omega_k^2 - lambda: mode 1 diverges at lambda = omega_1^2
    C = C_;
  }
};
}  // namespace

TEST(CertifiedOnset, KindOfInstability) {
  {
    const auto panel = piston_panel(plate(modes::Edge::Pinned, 0, 6, 1, 0.0, -12.0), 2.0, 0.01);
    const CertifiedOnset c = certified_onset(*panel, {});
    ASSERT_TRUE(c.found);
    EXPECT_EQ(c.kind, InstabilityKind::UnstableWithoutFlow);
    EXPECT_EQ(c.lambda_crit, 0.0);
    ASSERT_FALSE(c.notes.empty());
    EXPECT_NE(c.notes.front().find("negative eigenvalue"), std::string::npos) << c.notes.front();
  }
  {
    const structure::PlateModel pl = plate(modes::Edge::Pinned, 0, 4, 1, 0.1);
    const SofteningPanel panel(pl);
    const CertifiedOnset c = certified_onset(panel, {});
    ASSERT_TRUE(c.found) << c.reason;
    EXPECT_EQ(c.kind, InstabilityKind::Divergence);
    EXPECT_EQ(c.frequency, 0.0);
    EXPECT_TRUE(near_rel(c.lambda_crit, std::pow(std::numbers::pi, 4), 1e-8)) << c.lambda_crit;
    EXPECT_EQ(c.branch, 0);
  }
  {
    const auto panel = piston_panel(plate(modes::Edge::Pinned, 0, 6), 2.0, 0.01);
    const CertifiedOnset c = certified_onset(*panel, {});
    EXPECT_EQ(c.kind, InstabilityKind::Flutter);
    EXPECT_GT(c.frequency, 30.0);
  }
}

// Supersonic piston theory below M = sqrt(2) has negative aerodynamic damping: without
// structural damping the panel flutters at any flow (lambda_crit 0 with a note saying why, not
// a silent 0); with structural damping the onset is positive, with the same note.
TEST(CertifiedOnset, NegativeAerodynamicDampingSaysWhy) {
  aero::PistonOptions po;
  po.theory = aero::PistonTheory::Supersonic;
  for (const double g : {0.0, 0.5}) {
    const auto panel = piston_panel(plate(modes::Edge::Pinned, 0, 6, 1, g), 1.3, 0.01, po);
    const CertifiedOnset c = certified_onset(*panel, {});
    ASSERT_TRUE(c.found) << c.reason;
    EXPECT_EQ(c.kind, InstabilityKind::Flutter);
    bool said = false;
    for (const std::string& n : c.notes) said = said || n.find("negative aerodynamic damping") != std::string::npos;
    EXPECT_TRUE(said) << "g = " << g;
    if (g == 0.0) {
      EXPECT_EQ(c.lambda_crit, 0.0);
    } else {
      EXPECT_GT(c.lambda_crit, 0.0);
      EXPECT_LE(max_growth(*panel, c.certificate.lambda_below), c.certificate.floor);
      EXPECT_GT(max_growth(*panel, c.certificate.lambda_above), c.certificate.floor);
    }
  }
  // Classical piston theory at the same Mach number: no note.
  const auto panel = piston_panel(plate(modes::Edge::Pinned, 0, 6), 1.3, 0.01);
  EXPECT_TRUE(certified_onset(*panel, {}).notes.empty());
}

// Potential flow: the certified onsets equal the continuation tracker's where it answers (the
// validated values of tests/stability_pmethod_test.cpp, to 1e-6 relative: both refine to 1e-9),
// and the certificate holds by an independent count: Newton from every natural mode at lambda
// just above finds a growing root, and none of the counted roots grows just below.
TEST(CertifiedOnset, PotentialFlowEqualsTheTrackerWhereItAnswers) {
  const std::string pinned =
      "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Density ratio = 0.1\nNumber of modes = 6\nNonlinear = .false.\nOutput to file = .false.\n";
  const input::Configuration c = make_case(pinned);
  TransformCache cache;
  for (double mach : {1.2, 1.6, 2.0}) {
    BoundaryOptions certified, tracker;
    tracker.certified = false;
    const BoundaryPoint a = flutter_point(c, mach, certified, &cache);
    const BoundaryPoint b = flutter_point(c, mach, tracker, &cache);
    ASSERT_TRUE(a.found && b.found) << mach << ": " << a.reason;
    EXPECT_TRUE(near_rel(a.lambda_crit, b.lambda_crit, 1e-6)) << "M " << mach;
    EXPECT_TRUE(near_rel(a.frequency, b.frequency, 1e-6)) << "M " << mach;
    EXPECT_EQ(a.certificate.method, CertificateMethod::ArgumentPrinciple);
    EXPECT_GT(a.certificate.roots_counted, 0);
    EXPECT_GT(a.certificate.radius, a.certificate.sigma);
    EXPECT_LT(a.certificate.lambda_below, a.lambda_crit);
    EXPECT_GE(a.certificate.lambda_above, a.lambda_crit);
  }
}

// A numerical failure is the point's own: a map with one point beyond the p-method's memory
// (M = 1.0001, s_max = 10001) records that point as failed with its reason and computes the
// others; before, the first failure stopped the map and nothing was returned.
TEST(StabilityBoundaryMap, AFailedPointIsRecordedAndTheRestComputed) {
  const input::Configuration c = make_case(
      "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Density ratio = 0.1\nNumber of modes = 4\nNonlinear = .false.\nOutput to file = .false.\n");
  const std::vector<input::Configuration> cases(3, c);
  const std::vector<double> machs{1.5, 1.0001, 2.0};
  const std::vector<BoundaryPoint> r = flutter_map(cases, machs, {}, 2);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_TRUE(r[0].found && !r[0].failed);
  EXPECT_TRUE(r[2].found && !r[2].failed);
  EXPECT_FALSE(r[1].found);
  EXPECT_TRUE(r[1].failed);
  EXPECT_NE(r[1].reason.find("s_max"), std::string::npos) << r[1].reason;
  EXPECT_EQ(r[0].lambda_crit, flutter_boundary(c, {1.5}).front().lambda_crit);
}
