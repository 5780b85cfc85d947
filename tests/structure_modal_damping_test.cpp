// Modal damping (structure/modal_damping.hpp): every natural mode gets exactly its damping
// ratio, in the eigenvalues of the panel and in a time-marched free decay (NASTRAN's g = 2 zeta).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "aero/aero_model.hpp"
#include "integrate/integrate.hpp"
#include "stability/linear.hpp"
#include "structure/modal_damping.hpp"
#include "structure/plate.hpp"
#include "test_util.hpp"

using namespace taifun;

namespace {

structure::PlateSpec panel(std::vector<double> zeta, double prestress = 0) {
  structure::PlateSpec s;
  s.edges = modes::Edge::Clamped;
  s.aspect_ratio = 2;
  s.modes_x = 6;
  s.modes_y = 2;
  s.poisson = 0.33;
  s.nonlinear = false;
  s.prestress_x = prestress;
  s.modal_damping = std::move(zeta);
  return s;
}

// The roots of the undamped-structure eigenproblem with C: sorted by |Im|.
std::vector<std::complex<double>> roots(const structure::PlateModel& p) {
  const Eigen::Index n = p.size();
  const Eigen::VectorXcd ev =
      stability::eigenvalues(p, Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n));
  std::vector<std::complex<double>> r;
  for (const auto& z : ev)
    if (z.imag() > 0) r.push_back(z);
  std::sort(r.begin(), r.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
  return r;
}

}  // namespace

TEST(StructureModalDamping, EveryModeGetsItsRatio) {
  const std::vector<double> zeta = {0.01, 0.02, 0.005, 0.05, 0.03, 0.0, 0.01};  // 7 of 12 modes
  const structure::PlateModel undamped(panel({}));
  const structure::PlateModel damped(panel(zeta, -5.0));
  const structure::PlateModel ref(panel({}, -5.0));
  const Eigen::VectorXd w = stability::natural_frequencies(ref);  // ascending
  const auto r = roots(damped);
  ASSERT_EQ(r.size(), 12u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double z = k < zeta.size() ? zeta[k] : 0.0;
    SCOPED_TRACE(::testing::Message() << "mode " << k + 1 << ", zeta " << z);
    EXPECT_NEAR(r[k].real(), -z * w(static_cast<Eigen::Index>(k)), 1e-9 * w(static_cast<Eigen::Index>(k)));
    EXPECT_TRUE(test::near_rel(r[k].imag(), w(static_cast<Eigen::Index>(k)) * std::sqrt(1 - z * z), 1e-9));
  }
  EXPECT_TRUE(undamped.damping().isZero(0.0));
  // Symmetric, positive semi-definite.
  EXPECT_LT((damped.damping() - damped.damping().transpose()).norm(), 1e-12 * damped.damping().norm());
}

// A free decay of mode 1, marched (ETD-AB4): the logarithmic decrement per cycle is
// 2 pi zeta / sqrt(1 - zeta^2), as NASTRAN's g = 2 zeta gives at resonance.
TEST(StructureModalDamping, MarchedFreeDecayHasTheLogDecrement) {
  const double zeta = 0.02;
  const structure::PlateModel p(panel({zeta}));
  auto aero = aero::make_no_aero(p);
  Eigen::VectorXd w;
  Eigen::MatrixXd phi;
  stability::natural_modes(p, w, phi);
  integrate::IntegratorOptions o;
  o.method = integrate::Method::Exponential;
  const double period = 2 * std::numbers::pi / w(0);
  o.dtau = period / 400;
  o.max_tau = 10 * period;
  const Eigen::VectorXd q0 = phi.col(0), v0 = Eigen::VectorXd::Zero(p.size());
  std::vector<double> eta, t;
  integrate::integrate(p, *aero, {2.0, 0.0, 0.0}, o, q0, v0,
                       [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
                         eta.push_back(phi.col(0).dot(p.mass() * q));
                         t.push_back(tau);
                         return true;
                       });
  std::vector<double> peaks;  // maxima by parabolic refinement
  for (std::size_t i = 1; i + 1 < eta.size(); ++i)
    if (eta[i] > eta[i - 1] && eta[i] >= eta[i + 1]) {
      const double a = eta[i - 1], b = eta[i], c = eta[i + 1];
      peaks.push_back(b - 0.125 * (a - c) * (a - c) / (a - 2 * b + c));
    }
  ASSERT_GE(peaks.size(), 8u);
  const double measured =
      std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  const double expected = 2 * std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta);
  std::printf("[ damping  ] zeta %.3g: log decrement marched %.7f, 2 pi zeta/sqrt(1-zeta^2) %.7f\n",
              zeta, measured, expected);
  EXPECT_TRUE(test::near_rel(measured, expected, 1e-4));
}
