// Yawed flow in piston theory (aero/flow_direction.hpp, docs/piston.md eq. Y1-Y3): the flow
// angle 0 is today's operator bit for bit, the symmetries of a symmetric plate (Lambda and
// -Lambda; 90 degrees on a square with nx = ny), and the onsets against an independent
// Galerkin code (scripts/reference/yawed_piston.py).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>

#include "aero/aero_model.hpp"
#include "aero/flow_direction.hpp"
#include "core/error.hpp"
#include "stability/linear.hpp"
#include "structure/plate.hpp"

namespace {

using namespace taifun;

structure::PlateSpec plate_spec(modes::Edge edges, double r, int nx, int ny) {
  structure::PlateSpec s;
  s.poisson = 0.3;
  s.edges = edges;
  s.aspect_ratio = r;
  s.modes_x = nx;
  s.modes_y = ny;
  s.nonlinear = false;
  return s;
}

// lambda/M at the coalescence onset (mu = 0) by the dense eigenvalue route, with the slope
// operator along the flow.
double onset(const structure::PlateModel& plate, double angle) {
  stability::OnsetOptions o;
  o.rel_tolerance = 1e-11;
  const stability::OnsetResult r = stability::piston_flutter_onset(
      plate, aero::flow_slope(*plate.panel_basis(), angle), plate.mass(), 0.0, o);
  EXPECT_TRUE(r.found);
  return r.value;
}

// The mode index k of (m, n) (m fastest, modes::Basis::m_of).
int index_of(const modes::Basis& b, int m, int n) { return (n - 1) * b.modes_x + (m - 1); }

TEST(AeroYaw, StreamwiseFlowIsTodaysOperatorBitForBit) {
  for (const modes::Edge e : {modes::Edge::Pinned, modes::Edge::Clamped})
    for (const double r : {0.0, 0.7}) {
      const structure::PlateModel plate(plate_spec(e, r, 3, r == 0.0 ? 1 : 2));
      const Eigen::MatrixXd S = aero::flow_slope(*plate.panel_basis(), 0.0);
      EXPECT_TRUE(S == plate.slope());
      for (const aero::PistonTheory t :
           {aero::PistonTheory::Classical, aero::PistonTheory::ThirdOrder}) {
        aero::PistonOptions today, zero;
        today.theory = zero.theory = t;
        today.thickness_ratio = zero.thickness_ratio = 0.01;
        zero.flow_angle = 0.0;
        auto a = aero::make_piston(plate, today), b = aero::make_piston(plate, zero);
        const Eigen::VectorXd z = Eigen::VectorXd::Zero(plate.size());
        Eigen::VectorXd q(plate.size()), v(plate.size()), fa, fb;
        for (int k = 0; k < plate.size(); ++k) q[k] = 0.3 / (k + 1), v[k] = 0.2 - 0.1 * k;
        for (auto* m : {a.get(), b.get()}) m->init({2.0, 400.0, 0.01}, 0.0, z, z);
        a->force(0.0, q, v, fa);
        b->force(0.0, q, v, fb);
        EXPECT_TRUE(fa == fb);
      }
    }
}

// eq. Y2 of docs/piston.md: the slope along the flow, term by term, and the 2-D panel (Y = 1,
// r = 0) keeps the streamwise part cos(Lambda) S.
TEST(AeroYaw, SlopeAlongTheFlowIsTheCombinationOfBothSlopes) {
  const structure::PlateModel plate(plate_spec(modes::Edge::Pinned, 0.8, 3, 3));
  const modes::Basis& b = *plate.panel_basis();
  const Eigen::MatrixXd S = aero::flow_slope(b, 90.0);
  // int sin(i pi x) sin(k pi x) dx = delta/2; int sin(j pi y) d sin(n pi y)/dy = 2 j n/(j^2 -
  // n^2) for j + n odd, else 0. Scale: the modes' normalization, from the Gram diagonal.
  const double g = plate.mass()(0, 0);  // int psi_11^2 = c^2/4 for psi = c sin sin
  for (int j = 0; j < b.size(); ++j)
    for (int k = 0; k < b.size(); ++k) {
      const int mj = b.m_of(j), nj = b.n_of(j), mk = b.m_of(k), nk = b.n_of(k);
      const double x = mj == mk ? 0.5 : 0.0;
      const double y = (nj + nk) % 2 == 1 ? 2.0 * nj * nk / (nj * nj - nk * nk) : 0.0;
      EXPECT_NEAR(S(j, k), 0.8 * 4.0 * g * x * y, 1e-12) << j << "," << k;
    }
  const structure::PlateModel strip(plate_spec(modes::Edge::Clamped, 0.0, 5, 1));
  const Eigen::MatrixXd S2 = aero::flow_slope(*strip.panel_basis(), 40.0);
  EXPECT_LT((S2 - std::cos(40.0 * M_PI / 180.0) * strip.slope()).norm(),
            1e-15 * strip.slope().norm());
  EXPECT_TRUE(aero::flow_slope(*strip.panel_basis(), 90.0).isZero(0.0));
}

// scripts/reference/yawed_piston.py: Galerkin with sampled sin(m pi xi) sin(n pi eta), every
// integral by 400-point Gauss quadrature, coalescence by bisection to 1e-12.
TEST(AeroYaw, OnsetsAgreeWithAnIndependentGalerkinCode) {
  struct Case {
    int n;
    double r, angle, reference;
  };
  const Case cases[] = {
      {4, 1.0, 0, 505.127887176},    {4, 1.0, 15, 509.072418568},  {4, 1.0, 30, 517.85870065},
      {4, 1.0, 45, 522.814748685},   {4, 1.0, 60, 517.85870065},   {4, 1.0, 75, 509.072418568},
      {4, 1.0, 90, 505.127887176},   {4, 1.0, -30, 517.85870065},  {4, 0.5, 0, 380.544730252},
      {4, 0.5, 30, 211.091641144},   {4, 0.5, -30, 211.091641144}, {4, 0.5, 90, 131.148396824},
      {6, 2.0, 40, 1335.30434936}};
  for (const Case& c : cases) {
    const structure::PlateModel plate(plate_spec(modes::Edge::Pinned, c.r, c.n, c.n));
    const double v = onset(plate, c.angle);
    EXPECT_NEAR(v, c.reference, 1e-9 * c.reference)
        << "a/b = " << c.r << ", Lambda = " << c.angle << ": expected " << c.reference
        << ", got " << v;
  }
}

// A plate symmetric about eta = 1/2 sees the flow at -Lambda as the mirror image of the flow at
// Lambda; a square with nx = ny sees the flow at 90 degrees as the flow at 0 with xi, eta
// exchanged; and a rectangle at 90 degrees is the plate of aspect ratio 1/r at 0, with
// lambda/M scaled by r^3 (lambda ~ a^3). Clamped edges too. Tolerance 1e-9: the bisection's
// growth criterion (Re s > 1e-9 omega_max) on matrices equal up to a permutation and round-off
// moves the onset by up to 2e-10 relative.
TEST(AeroYaw, SymmetricPlatesGiveTheSameOnset) {
  for (const modes::Edge e : {modes::Edge::Pinned, modes::Edge::Clamped}) {
    const structure::PlateModel rect(plate_spec(e, 0.6, 4, 3));
    for (const double a : {20.0, 55.0, 90.0})
      EXPECT_NEAR(onset(rect, -a), onset(rect, a), 1e-9 * onset(rect, a)) << a;
    const structure::PlateModel square(plate_spec(e, 1.0, 4, 4));
    EXPECT_NEAR(onset(square, 90.0), onset(square, 0.0), 1e-9 * onset(square, 0.0));
    EXPECT_NEAR(onset(square, 65.0), onset(square, 25.0), 1e-9 * onset(square, 25.0));
    const structure::PlateModel wide(plate_spec(e, 0.5, 4, 4)), deep(plate_spec(e, 2.0, 4, 4));
    EXPECT_NEAR(onset(wide, 90.0), 0.125 * onset(deep, 0.0), 1e-9 * onset(wide, 90.0));
  }
}

// The time-domain model (taifun-run) and the frequency domain (taifun-boundary's operators are
// the model's linearization): f = (lambda/M) S_L q + sqrt(lambda mu)/M D q' with the slope
// along the flow; the third-order force obeys the same mirror symmetries, nonlinear terms
// included: f_{-L}(q) = T f_L(T q) with T = diag((-1)^(n+1)) (eta -> 1 - eta), and on the
// square f_90(q) = P f_0(P q) with P exchanging (m, n) and (n, m).
TEST(AeroYaw, TheModelsForceFollowsTheFlowDirectionNonlinearTermsIncluded) {
  const structure::PlateModel plate(plate_spec(modes::Edge::Pinned, 1.0, 3, 3));
  const modes::Basis& b = *plate.panel_basis();
  const int N = plate.size();
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(N);
  auto model = [&](aero::PistonTheory t, double angle) {
    aero::PistonOptions o;
    o.theory = t;
    o.thickness_ratio = 0.02;
    o.flow_angle = angle;
    auto m = aero::make_piston(plate, o);
    m->init({2.5, 600.0, 0.05}, 0.0, z, z);
    return m;
  };
  for (const aero::PistonTheory t : {aero::PistonTheory::Classical, aero::PistonTheory::Supersonic,
                                     aero::PistonTheory::ThirdOrder}) {
    auto m = model(t, 35.0);
    Eigen::MatrixXd Ks, Cs;
    m->linearization(Ks, Cs);
    double ks = 0, cs = 0;
    aero::PistonOptions o;
    o.theory = t;
    aero::piston_coefficients(o, {2.5, 600.0, 0.05}, ks, cs);
    EXPECT_LT((Ks - ks * aero::flow_slope(b, 35.0)).norm(), 1e-14 * Ks.norm());
    EXPECT_TRUE(Cs == cs * plate.mass());
  }
  Eigen::VectorXd q(N), v(N);
  for (int k = 0; k < N; ++k) q[k] = 0.4 * std::sin(1.0 + k), v[k] = 0.3 * std::cos(2.0 * k);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(N, N), P = T;
  for (int k = 0; k < N; ++k) {
    T(k, k) = b.n_of(k) % 2 == 1 ? 1.0 : -1.0;
    P(index_of(b, b.n_of(k), b.m_of(k)), k) = 1.0;
  }
  auto force = [&](double angle, const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
    Eigen::VectorXd f;
    model(aero::PistonTheory::ThirdOrder, angle)->force(0.0, x, xd, f);
    return f;
  };
  const Eigen::VectorXd fl = force(35.0, T * q, T * v), fm = force(-35.0, q, v);
  EXPECT_LT((T * fl - fm).norm(), 1e-12 * fm.norm());
  const Eigen::VectorXd f0 = force(0.0, P * q, P * v), f90 = force(90.0, q, v);
  EXPECT_LT((P * f0 - f90).norm(), 1e-12 * f90.norm());
  // The nonlinear rest depends on the direction (not only the linear part).
  auto rest = [&](double angle) {
    Eigen::MatrixXd Ks, Cs;
    auto m = model(aero::PistonTheory::ThirdOrder, angle);
    m->linearization(Ks, Cs);
    Eigen::VectorXd f;
    m->force(0.0, q, v, f);
    return Eigen::VectorXd(f - Ks * q - Cs * v);
  };
  EXPECT_GT((rest(35.0) - rest(0.0)).norm(), 1e-3 * rest(0.0).norm());
}

TEST(AeroYaw, AnglesOutsideTheRangeAreRefusedByName) {
  for (const double a : {90.5, -91.0, std::nan("")}) {
    aero::PistonOptions o;
    o.flow_angle = a;
    try {
      o.validate();
      FAIL() << a;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("Flow angle: must be in [-90, 90]", 0), 0u)
          << e.what();
    }
  }
}

}  // namespace
