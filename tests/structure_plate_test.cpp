// Plate model (thesis 3.1): modal integrals, natural frequencies, membrane forces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "modes/beam_functions.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using taifun::modes::Edge;
using taifun::modes::Family;
using taifun::structure::PlateModel;
using taifun::structure::PlateSpec;
using taifun::test::near_rel;
constexpr double kPi = std::numbers::pi;

namespace {
PlateSpec spec(Edge f, double r, int nx, int ny, bool nonlinear = false) {
  PlateSpec s;
  s.poisson = 0.3;  // the nu of the references (Dowell's panels)
  s.edges = f;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = ny;
  s.nonlinear = nonlinear;
  return s;
}
}  // namespace

TEST(ModesQuadrature, GaussLegendreIntegratesPolynomialsExactly) {
  const auto q = taifun::modes::Quadrature::gauss_legendre(7, 1);
  double s = 0;
  for (std::size_t i = 0; i < q.x.size(); ++i) s += q.w[i] * std::pow(q.x[i], 13);
  EXPECT_TRUE(near_rel(s, 1.0 / 14.0, 1e-14));
}

TEST(ModesFunctions, ClampedFunctionsSatisfyBoundaryConditions) {
  for (int m = 1; m <= 8; ++m)
    for (double x : {0.0, 1.0}) {
      EXPECT_NEAR(taifun::modes::eval(Family::Clamped, m, x, 0), 0.0, 1e-13);
      EXPECT_NEAR(taifun::modes::eval(Family::Clamped, m, x, 1), 0.0, 1e-12);
    }
  // Derivatives against central differences.
  const double h = 1e-5, x = 0.37;
  for (int d = 0; d < 3; ++d) {
    const double fd = (taifun::modes::eval(Family::Clamped, 3, x + h, d) -
                       taifun::modes::eval(Family::Clamped, 3, x - h, d)) /
                      (2 * h);
    EXPECT_TRUE(near_rel(taifun::modes::eval(Family::Clamped, 3, x, d + 1), fd, 1e-6));
  }
}

TEST(StructurePlate, PinnedModalIntegralsMatchClosedForms) {
  const PlateModel p(spec(Edge::Pinned, 0.0, 6, 1));
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 6; ++k) {
      const int a = j + 1, b = k + 1;
      EXPECT_NEAR(p.mass()(j, k), j == k ? 0.5 : 0.0, 1e-13);
      // int sin(a pi x) d/dx sin(b pi x) = 2ab/(a^2-b^2) for a+b odd, else 0.
      const double slope = (a + b) % 2 == 1 ? 2.0 * a * b / (a * a - b * b) : 0.0;
      EXPECT_NEAR(p.slope()(j, k), slope, 1e-12) << "j=" << j << " k=" << k;
      EXPECT_NEAR(p.stiffness()(j, k), j == k ? std::pow(a * kPi, 4) / 2 : 0.0, 1e-9);
    }
}

TEST(StructurePlate, PinnedNaturalFrequencies) {
  // omega_mn = pi^2 (m^2 + r^2 n^2)
  for (double r : {0.0, 0.5, 1.0, 1.75}) {
    const int ny = r == 0.0 ? 1 : 2;
    const PlateModel p(spec(Edge::Pinned, r, 4, ny));
    Eigen::VectorXd w = taifun::stability::natural_frequencies(p);
    std::vector<double> exact;
    for (int n = 1; n <= ny; ++n)
      for (int m = 1; m <= 4; ++m) exact.push_back(kPi * kPi * (m * m + r * r * n * n));
    std::sort(exact.begin(), exact.end());
    for (int i = 0; i < w.size(); ++i) EXPECT_TRUE(near_rel(w(i), exact[i], 1e-10)) << "r=" << r;
  }
}

TEST(StructurePlate, ClampedFirstFrequencyConverges) {
  // Clamped–clamped beam: omega_1 = (4.730041)^2 = 22.3733. The functions are not
  // orthogonal and converge algebraically (48 functions: 1e-5), so convergence is the check.
  const double exact = 22.37329;
  double prev = 1e9;
  for (int n : {4, 8, 16, 32, 48}) {
    const double w1 =
        taifun::stability::natural_frequencies(PlateModel(spec(Edge::Clamped, 0.0, n, 1)))(0);
    EXPECT_LE(w1, prev + 1e-9);  // Rayleigh–Ritz: monotone from above
    EXPECT_GE(w1, exact - 1e-4);
    prev = w1;
  }
  EXPECT_TRUE(near_rel(prev, exact, 1e-5));
}

TEST(StructurePlate, TwoDimensionalStretchingMatchesEquation33) {
  // 2-D, immovable edges: f_j = 6 (1-nu^2) [sum_k q_k^2 (k pi)^2/2] (j pi)^2/2 q_j.
  PlateSpec s = spec(Edge::Pinned, 0.0, 5, 1, true);
  s.poisson = 0.3;
  const PlateModel p(s);
  Eigen::VectorXd q(5);
  q << 0.3, -0.2, 0.1, 0.05, -0.02;
  double integral = 0;
  for (int k = 0; k < 5; ++k) integral += q(k) * q(k) * std::pow((k + 1) * kPi, 2) / 2;
  Eigen::VectorXd f;
  p.nonlinear_force(q, f);
  for (int j = 0; j < 5; ++j)
    EXPECT_TRUE(
        near_rel(f(j), 6 * (1 - 0.09) * integral * std::pow((j + 1) * kPi, 2) / 2 * q(j), 1e-12));
}

namespace {
// Membrane forces derive from a positive quartic energy U: f = grad U, q.f = 4U >= 0, and the
// Jacobian is symmetric. Checked by finite differences for random states.
void check_conservative(const PlateModel& p) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.3);
  const int N = p.size();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q(N);
    for (int i = 0; i < N; ++i) q(i) = g(rng) / (1 + i);
    Eigen::VectorXd f, fp, fm;
    p.nonlinear_force(q, f);
    EXPECT_GT(q.dot(f), 0.0);
    Eigen::MatrixXd J(N, N);
    const double h = 1e-6;
    for (int i = 0; i < N; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      p.nonlinear_force(qp, fp);
      p.nonlinear_force(qm, fm);
      J.col(i) = (fp - fm) / (2 * h);
    }
    const double asym = (J - J.transpose()).cwiseAbs().maxCoeff();
    EXPECT_LT(asym, 1e-6 * J.cwiseAbs().maxCoeff()) << "Jacobian not symmetric";
    // Homogeneity of degree 3: f(2q) = 8 f(q).
    p.nonlinear_force(2 * q, fp);
    EXPECT_LT((fp - 8 * f).norm(), 1e-10 * fp.norm());
  }
}
}  // namespace

TEST(StructurePlate, MembraneForcesAreConservative) {
  for (Edge f : {Edge::Pinned, Edge::Clamped})
    for (bool immovable : {true, false}) {
      PlateSpec s = spec(f, 1.0, 4, 2, true);
      s.immovable_edges = immovable;
      check_conservative(PlateModel(s));
    }
}

TEST(StructurePlate, AiryStressConvergesWithBasisSize) {
  // Stress-free edges (no mean stretching): the force from the Airy function alone.
  PlateSpec s = spec(Edge::Pinned, 1.0, 3, 2, true);
  s.immovable_edges = false;
  Eigen::VectorXd q(6);
  q << 0.5, 0.2, -0.1, 0.15, 0.05, -0.02;
  auto force = [&](int terms) {
    s.stress_terms_x = s.stress_terms_y = terms;
    Eigen::VectorXd f;
    PlateModel(s).nonlinear_force(q, f);
    return f;
  };
  const Eigen::VectorXd fine = force(40);
  const double e_default = (force(0) - fine).norm() / fine.norm();
  const double e_coarse = (force(6) - fine).norm() / fine.norm();
  EXPECT_GT(fine.norm(), 1.0);  // Gaussian curvature does stiffen the square plate
  EXPECT_LT(e_default, 2e-3) << "default Airy basis too small";
  EXPECT_LT(e_default, e_coarse);
}
