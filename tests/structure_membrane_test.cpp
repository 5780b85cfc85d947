// The membrane force on the grid against the tensor form (structure/membrane.hpp): the same
// Galerkin projection to rounding, its exact Jacobian, the Airy solve, memory and the choice.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "aero/aero_model.hpp"
#include "input/config.hpp"
#include "integrate/integrate.hpp"
#include "input/resources.hpp"
#include "structure/detail/membrane_grid.hpp"
#include "structure/detail/membrane_tensor.hpp"
#include "structure/plate.hpp"

using taifun::modes::Edge;
using taifun::structure::AiryOperator;
using taifun::structure::MembraneEvaluation;
using taifun::structure::MembraneGrid;
using taifun::structure::MembraneSpec;
using taifun::structure::MembraneTensor;
using taifun::structure::PlateModel;
using taifun::structure::PlateSpec;

namespace {

// Force equality of the two evaluations: "the same projection to rounding" (issue acceptance).
constexpr double kSameForceRel = 1e-12;
// Central differences of a cubic with step 1e-5 (truncation h^2 |f'''| ~ 1e-9 of the scale).
constexpr double kFiniteDifferenceRel = 1e-7;

PlateSpec plate(Edge e, double r, int mx, int my, bool immovable) {
  PlateSpec s;
  s.edges = e;
  s.aspect_ratio = r;
  s.modes_x = mx;
  s.modes_y = my;
  s.poisson = 0.3;
  s.nonlinear = true;
  s.immovable_edges = immovable;
  return s;
}

// A state with the amplitudes of an LCO (|w/h| ~ 1), decaying with the mode index.
Eigen::VectorXd random_state(const PlateModel& p, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd q(p.size());
  for (int k = 0; k < p.size(); ++k) q(k) = g(rng) / (p.index()[k].m * p.index()[k].n);
  return q;
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

struct Case {
  Edge edge;
  double r;
  int mx, my;
  bool immovable;
};

const Case kCases[] = {
    {Edge::Pinned, 0.0, 8, 1, true},   {Edge::Clamped, 0.0, 8, 1, true},
    {Edge::Pinned, 0.5, 5, 3, true},   {Edge::Pinned, 1.0, 6, 3, true},
    {Edge::Pinned, 2.0, 4, 4, false},  {Edge::Pinned, 3.0, 3, 5, true},
    {Edge::Clamped, 0.5, 4, 3, true},  {Edge::Clamped, 1.0, 5, 3, false},
    {Edge::Clamped, 2.0, 3, 4, true},  {Edge::Clamped, 3.0, 4, 2, true},
    {Edge::Pinned, 1.0, 7, 1, true},   {Edge::Clamped, 1.5, 1, 1, true},
};

std::string name(const Case& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s r=%.1f %dx%d %s", c.edge == Edge::Pinned ? "pinned" : "clamped",
                c.r, c.mx, c.my, c.immovable ? "immovable" : "sliding");
  return buf;
}

}  // namespace

TEST(StructureMembrane, GridForceEqualsTheTensorForm) {
  std::mt19937 rng(11);
  double worst = 0;
  for (const Case& c : kCases) {
    PlateSpec s = plate(c.edge, c.r, c.mx, c.my, c.immovable);
    s.membrane = MembraneEvaluation::Tensor;
    const PlateModel tensor(s);
    s.membrane = MembraneEvaluation::Grid;
    const PlateModel grid(s);
    ASSERT_EQ(tensor.membrane()->evaluation(), MembraneEvaluation::Tensor);
    ASSERT_EQ(grid.membrane()->evaluation(), MembraneEvaluation::Grid);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd q = random_state(tensor, rng);
      Eigen::VectorXd ft, fg;
      tensor.nonlinear_force(q, ft);
      grid.nonlinear_force(q, fg);
      if (c.r == 0.0 && !c.immovable) continue;  // no membrane force at all
      const double e = rel(fg, ft);
      worst = std::max(worst, e);
      EXPECT_LT(e, kSameForceRel) << name(c) << ": |f_grid - f_tensor| / |f_tensor| = " << e
                                  << " (|f| = " << ft.norm() << ")";
    }
  }
  std::printf("[ membrane ] grid vs tensor force: worst relative difference %.2e\n", worst);
}

TEST(StructureMembrane, TheSlidingTwoDimensionalPanelHasNoMembraneForce) {
  const PlateModel p(plate(Edge::Pinned, 0.0, 6, 1, false));
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, 0.5, -0.2), f;
  p.nonlinear_force(q, f);
  EXPECT_EQ(f.size(), 6);
  EXPECT_EQ(f.norm(), 0.0);
}

TEST(StructureMembrane, JacobianIsExactSymmetricAndTheTensorsToo) {
  std::mt19937 rng(5);
  for (const Case& c : kCases) {
    PlateSpec s = plate(c.edge, c.r, c.mx, c.my, c.immovable);
    s.membrane = MembraneEvaluation::Grid;
    const PlateModel grid(s);
    s.membrane = MembraneEvaluation::Tensor;
    const PlateModel tensor(s);
    const int N = grid.size();
    const Eigen::VectorXd q = random_state(grid, rng), dq = random_state(grid, rng);
    Eigen::MatrixXd J, Jt;
    grid.nonlinear_jacobian(q, J);
    tensor.nonlinear_jacobian(q, Jt);
    ASSERT_EQ(J.rows(), N);
    ASSERT_EQ(J.cols(), N);
    const double scale = J.cwiseAbs().maxCoeff();
    if (scale == 0.0) continue;
    EXPECT_LT((J - J.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale) << name(c) << ": not symmetric";
    EXPECT_LT((J - Jt).cwiseAbs().maxCoeff(), kSameForceRel * scale) << name(c) << ": grid vs tensor";
    // Against central differences of the force.
    Eigen::VectorXd fp, fm, jv, jvt;
    const double h = 1e-5;
    grid.nonlinear_force(q + h * dq, fp);
    grid.nonlinear_force(q - h * dq, fm);
    grid.nonlinear_jacobian_product(q, dq, jv);
    tensor.nonlinear_jacobian_product(q, dq, jvt);
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    EXPECT_LT(rel(jv, fd), kFiniteDifferenceRel) << name(c);
    EXPECT_LT(rel(jv, jvt), kSameForceRel) << name(c);
    EXPECT_LT(rel(J * dq, jv), 1e-13) << name(c) << ": jacobian() and jacobian_product()";
    // Euler's theorem for a cubic: J(q) q = 3 f(q).
    Eigen::VectorXd f;
    grid.nonlinear_force(q, f);
    EXPECT_LT(rel(J * q, 3 * f), 1e-13) << name(c);
  }
}

TEST(StructureMembrane, AirySolvesAgreeWithTheDenseSystem) {
  // The four banded parity blocks and the blocks of the active inverse against one dense
  // Cholesky of the whole Galerkin matrix, on the active corner of the functions.
  using Method = AiryOperator::Method;
  for (double r : {0.5, 1.0, 3.0}) {
    const std::vector<taifun::structure::AiryTerm> terms = {
        {1.0, 2, 2, 0, 0}, {2 * r * r, 1, 1, 1, 1}, {r * r * r * r, 0, 0, 2, 2}};
    const int sx = 13, sy = 8, lx = 10, ly = 5;
    const AiryOperator banded(sx, sy, lx, ly, terms, true, Method::Banded),
        inverse(sx, sy, lx, ly, terms, true, Method::Inverse),
        dense(sx, sy, lx, ly, terms, false, Method::Banded);
    EXPECT_EQ(banded.blocks(), 4);
    EXPECT_EQ(dense.blocks(), 1);
    EXPECT_LT(banded.banded_cost(), 0.2 * dense.banded_cost());
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    Eigen::VectorXd b(lx * ly);
    for (int i = 0; i < b.size(); ++i) b(i) = g(rng);
    Eigen::VectorXd a1(lx * ly), a2(lx * ly), a3 = b;
    banded.solve(b.data(), a1.data(), lx);
    inverse.solve(b.data(), a2.data(), lx);
    dense.solve(a3.data(), a3.data(), lx);  // in place
    EXPECT_LT(rel(a1, a3), 1e-12) << "r = " << r;
    EXPECT_LT(rel(a2, a3), 1e-12) << "r = " << r;
  }
  // The whole force with each solve.
  MembraneSpec m;
  m.modes_x = 5;
  m.modes_y = 3;
  m.stress_x = 16;
  m.stress_y = 12;
  m.aspect_ratio = 1.3;
  const MembraneGrid banded(m, true, 0, Method::Banded), inverse(m, true, 0, Method::Inverse),
      dense(m, false);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(15, 0.4, -0.3), f1, f2, f3;
  banded.force(q, f1);
  inverse.force(q, f2);
  dense.force(q, f3);
  EXPECT_LT(rel(f1, f3), 1e-12);
  EXPECT_LT(rel(f2, f3), 1e-12);
}

TEST(StructureMembrane, AnisotropicAiryOperatorIsOneDenseBlockAndSolvesItsSystem) {
  // The composite path (docs/structure.md): odd-order terms (a16, a26) pair a cosine with a sine
  // and couple the parity classes, so the operator is one dense block. Its solve against the
  // same Galerkin matrix assembled here independently (Gauss–Legendre on modes::eval) and solved
  // by Eigen.
  const int sx = 9, sy = 7, lx = 6, ly = 5;
  const double r = 1.4, a16 = -0.15, a26 = 0.2, a12 = -0.3, a66 = 2.6;
  const std::vector<taifun::structure::AiryTerm> terms = {
      {1.0, 2, 2, 0, 0},           {(2 * a12 + a66) * r * r, 1, 1, 1, 1},
      {r * r * r * r, 0, 0, 2, 2}, {-a26 * r, 2, 1, 0, 1},
      {-a26 * r, 1, 2, 1, 0},      {-a16 * r * r * r, 1, 0, 1, 2},
      {-a16 * r * r * r, 0, 1, 2, 1}};
  const AiryOperator op(sx, sy, lx, ly, terms);
  EXPECT_EQ(op.blocks(), 1);
  // c[d][e](i, k) = ∫ C_i^(d) C_k^(e) by a fine Gauss–Legendre rule on modes::eval.
  const auto q = taifun::modes::Quadrature::gauss_legendre(12, 40);
  auto galerkin = [&](int n) {
    std::vector<Eigen::MatrixXd> v(3, Eigen::MatrixXd(q.x.size(), n));
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < n; ++i)
        for (std::size_t p = 0; p < q.x.size(); ++p)
          v[d](p, i) = std::sqrt(q.w[p]) *
                       taifun::modes::eval(taifun::modes::Family::Clamped, i + 1, q.x[p], d);
    std::vector<std::vector<Eigen::MatrixXd>> c(3, std::vector<Eigen::MatrixXd>(3));
    for (int d = 0; d < 3; ++d)
      for (int e = 0; e < 3; ++e) c[d][e] = v[d].transpose() * v[e];
    return c;
  };
  const auto cx = galerkin(sx), cy = galerkin(sy);
  const int R = sx * sy;
  Eigen::MatrixXd A(R, R);
  for (int s = 0; s < R; ++s)
    for (int t = 0; t < R; ++t) {
      double v = 0;
      for (const auto& term : terms)
        v += term.coef * cx[term.dx][term.dx2](s % sx, t % sx) *
             cy[term.dy][term.dy2](s / sx, t / sx);
      A(s, t) = v;
    }
  EXPECT_LT((A - A.transpose()).cwiseAbs().maxCoeff(), 1e-9 * A.cwiseAbs().maxCoeff());
  EXPECT_GT(std::abs(A(0, 1 + sx)), 1e-3 * std::abs(A(0, 0)));  // C_1 D_1 meets C_2 D_2
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(R), low(lx * ly), mine(lx * ly), ref(lx * ly);
  for (int j = 0; j < ly; ++j)
    for (int i = 0; i < lx; ++i) b(i + sx * j) = low(i + lx * j) = g(rng);
  op.solve(low.data(), mine.data(), lx);
  const Eigen::VectorXd a = A.llt().solve(b);
  for (int j = 0; j < ly; ++j)
    for (int i = 0; i < lx; ++i) ref(i + lx * j) = a(i + sx * j);
  EXPECT_LT(rel(mine, ref), 1e-10);
}

TEST(StructureMembrane, GridIsExactOnItsNodesAndNotWithFewer) {
  // The grid has the fewest midpoint nodes that integrate the products exactly, 2 k_W + k_C <=
  // 2 Q - 1 with the active Airy functions i <= 2 k_W + 1 (k_C = 2 k_W + 2): Q = 2 k_W + 2.
  // Pinned 6 modes (k_W = 6): 13 of 18 Airy functions active, Q = 14; clamped (k_W = 7): 16.
  using taifun::modes::Family;
  EXPECT_EQ(MembraneGrid::active_stress(Family::Pinned, 6, 18), 13);
  EXPECT_EQ(MembraneGrid::grid_points(Family::Pinned, 6, 18), 14);
  EXPECT_EQ(MembraneGrid::grid_points(Family::Clamped, 6, 18), 16);
  EXPECT_EQ(MembraneGrid::grid_points(Family::Pinned, 6, 0), 7);  // mean stretching only
  EXPECT_EQ(MembraneGrid::grid_points(Family::Unit, 1, 0), 1);
  // More nodes: the same force; one node fewer: aliased, visibly different.
  for (Edge e : {Edge::Pinned, Edge::Clamped}) {
    PlateSpec s = plate(e, 1.2, 5, 3, false);
    s.membrane = MembraneEvaluation::Tensor;
    const PlateModel tensor(s);
    const MembraneSpec& m = tensor.membrane_spec();
    std::mt19937 rng(9);
    const Eigen::VectorXd q = random_state(tensor, rng);
    Eigen::VectorXd ft, exact, more, fewer;
    tensor.nonlinear_force(q, ft);
    MembraneGrid(m).force(q, exact);
    MembraneGrid(m, true, 3).force(q, more);
    MembraneGrid(m, true, -1).force(q, fewer);
    EXPECT_LT(rel(exact, ft), kSameForceRel);
    EXPECT_LT(rel(more, ft), kSameForceRel);
    EXPECT_GT(rel(fewer, ft), 1e-8) << "one node fewer should alias";
  }
}

TEST(StructureMembrane, BytesAreTheEstimateAndLinearInTheModes) {
  for (const Case& c : kCases) {
    const PlateModel p(plate(c.edge, c.r, c.mx, c.my, c.immovable));
    PlateSpec s = plate(c.edge, c.r, c.mx, c.my, c.immovable);
    s.membrane = MembraneEvaluation::Grid;
    const PlateModel g(s);
    EXPECT_EQ(g.membrane()->bytes(), taifun::structure::grid_bytes(g.membrane_spec())) << name(c);
    s.membrane = MembraneEvaluation::Tensor;
    const PlateModel t(s);
    EXPECT_LE(t.membrane()->bytes(), taifun::structure::tensor_bytes(t.membrane_spec())) << name(c);
  }
  // 16 x 6 modes: the grid holds under a megabyte where the tensor held 343 MB.
  MembraneSpec m;
  m.modes_x = 16;
  m.modes_y = 6;
  m.stress_x = 38;
  m.stress_y = 18;
  m.aspect_ratio = 1.0;
  EXPECT_LT(taifun::structure::grid_bytes(m), 1024u * 1024);
  EXPECT_GT(taifun::structure::tensor_bytes(m), 343u * 1000 * 1000);
}

TEST(StructureMembrane, CostModelKeepsTheTensorForFewModes) {
  // Measured (callgrind, docs/structure.md): the tensor is cheaper up to 12 modes (4 x 3: 23.1k
  // against 26.1k instructions), the grid from 15 (5 x 3: 54.2k against 31.9k); the 2-D panel's
  // grid is its mean stretching alone, cheaper from 3 or 4 modes.
  auto choice = [](double r, int mx, int my) {
    PlateSpec s = plate(Edge::Pinned, r, mx, my, true);
    return PlateModel(s).membrane()->evaluation();
  };
  EXPECT_EQ(choice(1.0, 2, 2), MembraneEvaluation::Tensor);
  EXPECT_EQ(choice(1.0, 4, 3), MembraneEvaluation::Tensor);
  EXPECT_EQ(choice(1.0, 5, 3), MembraneEvaluation::Grid);
  EXPECT_EQ(choice(1.0, 4, 4), MembraneEvaluation::Grid);
  EXPECT_EQ(choice(1.0, 6, 3), MembraneEvaluation::Grid);
  EXPECT_EQ(choice(0.0, 12, 1), MembraneEvaluation::Grid);  // 2-D: mean stretching, O(N^2)
  EXPECT_EQ(choice(0.0, 4, 1), MembraneEvaluation::Grid);  // 563 against 928 instructions
}

TEST(StructureMembrane, PlotBTensorIsBuiltOnRequestFromTheGridPlate) {
  PlateSpec s = plate(Edge::Clamped, 1.0, 3, 2, true);
  s.membrane = MembraneEvaluation::Grid;
  const PlateModel g(s);
  s.membrane = MembraneEvaluation::Tensor;
  const PlateModel t(s);
  const Eigen::MatrixXd tg = g.nonlinear_tensor(), tt = t.nonlinear_tensor();
  ASSERT_EQ(tg.rows(), 36);
  ASSERT_EQ(tg.cols(), 21);
  EXPECT_EQ((tg - tt).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(g.pairs().size(), 21u);
  EXPECT_EQ(g.pairs()[1], (std::pair<int, int>{0, 1}));
}

TEST(StructureMembrane, ResourceEstimateIsTheEvaluatorsAndPlotBAddsTheTensor) {
  // The run's memory estimate (--max-memory) counts the evaluator in use, not the N^4 tensor,
  // unless Plot B asks for the tensor in the history file.
  taifun::input::Configuration c;
  c.plate = plate(Edge::Pinned, 1.0, 16, 6, true);
  c.aero.kind = taifun::aero::ModelKind::Piston;
  c.output.plot_points = 3;
  const double grid = taifun::input::estimate_resources(c).memory_bytes;
  c.output.plot_b = true;
  const double with_tensor = taifun::input::estimate_resources(c).memory_bytes;
  EXPECT_LT(grid, 2e6);
  EXPECT_GT(with_tensor - grid, 343e6);  // 96^2 x 4656 doubles and the build's transients
  // 64 x 16 modes, the largest plate the input allows: refused before (the tensor alone was
  // 4.4 TB), tens of MB now (Adams-Bashforth; the exponential integrator's phi-functions add
  // 10 (6N)^2 values, 3.0 GB: InputLoad.ResourcesAreCheckedBeforeAnyWork).
  c.output.plot_b = false;
  c.plate.modes_x = 64;
  c.plate.modes_y = 16;
  EXPECT_LT(taifun::input::estimate_resources(c).memory_bytes, 200e6);
}

TEST(StructureMembrane, NewtonWithTheExactJacobianConvergesQuadraticallyOnAStaticDeflection) {
  // Large static deflection of a square plate under uniform pressure P = dp a^4/(D h) = 400
  // (w/h about 0.5 to 1): K q + f(q) = F by Newton's method with J = K + df/dq. Quadratic convergence
  // shows the Jacobian is the force's derivative; grid and tensor reach the same state.
  for (Edge e : {Edge::Pinned, Edge::Clamped}) {
    Eigen::VectorXd states[2];
    for (int k = 0; k < 2; ++k) {
      PlateSpec s = plate(e, 1.0, 5, 5, true);
      s.pressure = 400.0;
      s.membrane = k == 0 ? MembraneEvaluation::Grid : MembraneEvaluation::Tensor;
      const PlateModel p(s);
      Eigen::VectorXd q = p.stiffness().ldlt().solve(p.load()), f, r;  // the linear deflection
      Eigen::MatrixXd J;
      std::vector<double> residual;
      for (int it = 0; it < 20; ++it) {
        p.nonlinear_force(q, f);
        r = p.stiffness() * q + f - p.load();
        residual.push_back(r.norm() / p.load().norm());
        if (residual.back() < 1e-13) break;
        p.nonlinear_jacobian(q, J);
        q -= (p.stiffness() + J).ldlt().solve(r);
      }
      ASSERT_LT(residual.back(), 1e-13) << "Newton did not converge";
      // The last steps: each residual below the square of the one before (times a modest
      // constant), the signature of an exact Jacobian.
      const std::size_t n = residual.size();
      ASSERT_GE(n, 4u);
      EXPECT_LT(residual[n - 2], 10 * residual[n - 3] * residual[n - 3] + 1e-14)
          << residual[n - 3] << " -> " << residual[n - 2];
      // Membrane stiffening: below the linear deflection (pinned: 1.625, 0.00406 P).
      const double w = p.deflection(q, 0.5, 0.5);
      const double linear = p.deflection(p.stiffness().ldlt().solve(p.load()), 0.5, 0.5);
      EXPECT_LT(w, linear);
      EXPECT_GT(w, 0.3 * linear);
      if (k == 0) {
        std::printf("[ newton   ] %s: w/h(1/2, 1/2) = %.6f (linear %.6f), residuals", 
                    e == Edge::Pinned ? "pinned" : "clamped", w, linear);
        for (double x : residual) std::printf(" %.1e", x);
        std::printf("\n");
      }
      states[k] = q;
    }
    EXPECT_LT(rel(states[0], states[1]), 1e-12);
  }
}

namespace {
// max |w/h|(0.75, 0.5) over tau in [6, 10] of the square pinned plate (classical piston theory,
// M = 2, lambda/M = 800, mu/M = 0.01, immovable edges; the case of the LCO table of
// docs/structure.md, here at ETD-AB4 dtau = 1e-3, the cycle settled by tau ~ 3), and the final
// state.
double square_lco(MembraneEvaluation e, int mx, int my, Eigen::VectorXd& end) {
  PlateSpec s = plate(Edge::Pinned, 1.0, mx, my, true);
  s.membrane = e;
  const PlateModel p(s);
  auto aero = taifun::aero::make_piston(p);
  taifun::integrate::IntegratorOptions o;
  o.method = taifun::integrate::Method::Exponential;
  o.dtau = 1e-3;
  o.max_tau = 10.0;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 0.1;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  double amplitude = 0;
  const auto summary = taifun::integrate::integrate(
      p, *aero, {2.0, 1600.0, 0.02}, o, q0, v0,
      [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        if (t > 6.0) amplitude = std::max(amplitude, std::abs(row.dot(q)));
        end = q;
        return true;
      });
  EXPECT_EQ(summary.status, taifun::integrate::Status::Completed);
  return amplitude;
}
}  // namespace

TEST(StructureMembrane, SquarePlateLcoIsTheSameWithEitherEvaluation) {
  // The limit cycle is stable, so the rounding difference of the two forces stays at rounding.
  Eigen::VectorXd et, eg;
  const double at = square_lco(MembraneEvaluation::Tensor, 6, 3, et);
  const double ag = square_lco(MembraneEvaluation::Grid, 6, 3, eg);
  std::printf("[ lco      ] square 6 x 3: max |w/h|(0.75, 0.5) tensor %.12f, grid %.12f\n", at, ag);
  EXPECT_GT(at, 1.0);  // the LCO of the table: 1.15001
  EXPECT_LT(std::abs(ag / at - 1), 1e-10);
  EXPECT_LT(rel(eg, et), 1e-8);
}

TEST(StructureMembrane, CopiesOfAPlateOwnTheirEvaluator) {
  PlateSpec s = plate(Edge::Clamped, 1.0, 6, 3, true);
  const PlateModel p(s);
  PlateModel copy(p);
  EXPECT_NE(copy.membrane(), p.membrane());  // its own work buffers
  PlateModel assigned(plate(Edge::Pinned, 0.0, 2, 1, false));
  assigned = p;
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(18, 0.3, -0.2), f1, f2, f3;
  p.nonlinear_force(q, f1);
  copy.nonlinear_force(q, f2);
  assigned.nonlinear_force(q, f3);
  EXPECT_EQ((f1 - f2).norm(), 0.0);
  EXPECT_EQ((f1 - f3).norm(), 0.0);
  EXPECT_EQ(assigned.size(), 18);
  EXPECT_TRUE((assigned.stiffness() - p.stiffness()).norm() == 0.0);
}
