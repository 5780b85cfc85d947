// The memory convolution of potential flow (lib/aero/potential_flow.cpp, lib/aero/detail/convolution.*):
// the partitioned FFT sum equals the direct one, the quadrature with its Euler-Maclaurin end
// correction converges at the observed order against the exact-kernel Laplace transform, and
// the growth rates of table 5.4 cases at dtau = 1e-3 agree with the p-method within 0.5 %.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <vector>

#include "aero/detail/convolution.hpp"
#include "potential_growth.hpp"
#include "test_util.hpp"

using namespace taifun;
using taifun::test::near_rel;

namespace {

// Max over a run of |fast - direct|_inf / |direct|_inf, states and weights "random-ish"
// (deterministic, incommensurate sines), K taps, n outputs, width inputs.
double fast_vs_direct(int n, int width, int K, int block, int steps) {
  aero::MemoryConvolution::RowMat G(n, static_cast<Eigen::Index>(K) * width);
  for (Eigen::Index j = 0; j < G.rows(); ++j)
    for (Eigen::Index c = 0; c < G.cols(); ++c)
      G(j, c) = std::sin(0.37 * static_cast<double>(c) + 1.3 * static_cast<double>(j)) *
                std::exp(-static_cast<double>(c) / (2.0 * static_cast<double>(G.cols())));
  aero::MemoryConvolution direct(G, width, 0), fast(G, width, block);
  EXPECT_EQ(direct.block(), 0);
  EXPECT_EQ(fast.block(), K >= 2 * block ? block : 0);
  std::vector<double> x(static_cast<std::size_t>(width)), a(static_cast<std::size_t>(n)),
      b(static_cast<std::size_t>(n));
  double worst = 0;
  for (int t = 0; t < steps; ++t) {
    direct.evaluate(a.data());
    fast.evaluate(b.data());
    double diff = 0, scale = 0;
    for (int j = 0; j < n; ++j) {
      diff =
          std::max(diff, std::abs(a[static_cast<std::size_t>(j)] - b[static_cast<std::size_t>(j)]));
      scale = std::max(scale, std::abs(a[static_cast<std::size_t>(j)]));
    }
    if (t > 0) worst = std::max(worst, diff / scale);
    for (int i = 0; i < width; ++i)
      x[static_cast<std::size_t>(i)] =
          std::sin(1.7 * t + 2.9 * i) + 0.5 * std::cos(0.113 * t * (i + 1)) + 0.01 * t / steps;
    direct.push(x.data());
    fast.push(x.data());
  }
  return worst;
}

}  // namespace

TEST(PotentialConvolution, FastEqualsDirect) {
  // K below one partition, exactly 2B, not a multiple of B, many partitions; blocks 8..64.
  struct Case {
    int n, width, K, block;
  };
  for (const Case c : {Case{4, 8, 5, 8}, Case{4, 8, 16, 8}, Case{4, 8, 16, 16}, Case{3, 6, 37, 8},
                       Case{12, 24, 346, 32}, Case{12, 24, 1155, 64}, Case{2, 4, 1000, 16},
                       Case{6, 12, 129, 64}}) {
    const int steps = 3 * c.K + 500;
    const double d = fast_vs_direct(c.n, c.width, c.K, c.block, steps);
    std::printf("[ fast conv ] n=%d K=%d B=%d: max relative difference %.2e over %d steps\n", c.n,
                c.K, c.block, d, steps);
    EXPECT_LT(d, 1e-10) << "K = " << c.K << " B = " << c.block;
  }
}

TEST(PotentialConvolution, PreferredBlockKeepsShortMemoriesDirect) {
  EXPECT_EQ(aero::MemoryConvolution::preferred_block(4, 8, 10), 0);
  EXPECT_EQ(aero::MemoryConvolution::preferred_block(12, 24, 30), 0);
  EXPECT_GT(aero::MemoryConvolution::preferred_block(12, 24, 2000), 0);
}

TEST(PotentialConvolution, KernelSlopesAtZero) {
  // H(s) = H'(0) s + O(s^2): the secant slope at s = 1e-5, 2e-5 (Richardson) against the
  // slopes from the order-5 one-sided difference.
  for (double r : {0.0, 1.0}) {
    const aero::AdmittanceSpec spec = test::kernel_spec(1.6, r, 4, 0.01);
    Eigen::MatrixXd dH, dI, H1, I1, H2, I2;
    aero::kernel_slopes_at_zero(spec, dH, dI);
    const aero::AdmittanceKernels k(spec);
    const double e = 1e-5;
    k.evaluate(e, H1, I1);
    k.evaluate(2 * e, H2, I2);
    const Eigen::MatrixXd rH = (4 * H1 - H2) / (2 * e), rI = (4 * I1 - I2) / (2 * e);
    EXPECT_LT((rH - dH).cwiseAbs().maxCoeff(), 1e-6 * dH.cwiseAbs().maxCoeff()) << "a/b = " << r;
    EXPECT_LT((rI - dI).cwiseAbs().maxCoeff(), 1e-6 * dI.cwiseAbs().maxCoeff()) << "a/b = " << r;
    EXPECT_GT(dH.cwiseAbs().maxCoeff(), 0.0);
  }
}

namespace {

// Memory quadrature error of the model for q(sigma) = Re e^{p sigma} e_i (all modes i at once,
// column by column): after s >= s_max the exact generalized force is Re(e^{ps} Q^(p))
// (AdmittanceKernels::laplace, exact kernels). lambda = mu = 1 makes ds = dtau, q_s = q_tau.
double quadrature_error(double mach, double r, double ds, bool corrected) {
  const int n = 4;
  const aero::AdmittanceSpec spec = test::kernel_spec(mach, r, n, ds);
  auto table = std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(spec));
  const std::complex<double> p(0.3, 2.5);
  const Eigen::MatrixXcd Q =
      aero::AdmittanceKernels(test::kernel_spec(mach, r, n, 0.01)).laplace(p);
  aero::PotentialFlowOptions po;
  po.dtau = ds;
  po.end_correction = corrected;
  const aero::FlowState flow{mach, 1.0, 1.0};
  double err = 0, scale = 0;
  Eigen::VectorXd q(n), v(n), f(n);
  for (int i = 0; i < n; ++i) {
    auto model = aero::make_potential(table, po);
    model->init(flow, 0.0, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
    const int steps = static_cast<int>(std::ceil((table->s_max + 1.0) / ds));
    for (int k = 0; k <= steps; ++k) {
      const double s = k * ds;
      const std::complex<double> e = std::exp(p * s);
      q.setZero();
      v.setZero();
      q(i) = e.real();
      v(i) = (p * e).real();
      if (s > table->s_max + 0.5) {
        model->force(s, q, v, f);
        for (int j = 0; j < n; ++j) {
          const double exact = (e * Q(j, i)).real();
          err = std::max(err, std::abs(f(j) - exact));
          scale = std::max(scale, std::abs(exact));
        }
      }
      model->commit(s, q, v);
    }
  }
  return err / scale;
}

}  // namespace

TEST(PotentialConvolution, ObservedOrderOfTheMemoryQuadrature) {
  // Plain trapezoid: second order (ratio 4 on halving). With the end correction the ds^2 term
  // is gone; what remains comes from the kernels' breakpoints (H ~ (s_b - s)^{3/2}), whose
  // position on the grid makes single ratios erratic (measured 2.25, 3.33, 3.70): the order
  // over ds = 0.04 .. 0.005 (three halvings) is 3.1 (M = 1.6, 2-D and a/b = 1).
  for (double r : {0.0, 1.0}) {
    const double mach = 1.6;
    double first_c = 0, first_t = 0, c = 0, t = 0, prev_t = 0;
    for (double ds : {0.04, 0.02, 0.01, 0.005}) {
      c = quadrature_error(mach, r, ds, true), t = quadrature_error(mach, r, ds, false);
      std::printf("[ quadrature ] M=%g a/b=%g ds=%g: error corrected %.3e, trapezoid %.3e\n", mach,
                  r, ds, c, t);
      if (first_c == 0) first_c = c, first_t = t;
      if (prev_t > 0) {
        EXPECT_GT(std::log2(prev_t / t), 1.8);
        EXPECT_LT(std::log2(prev_t / t), 2.2) << "the plain trapezoid is second order";
      }
      EXPECT_LT(c, 0.05 * t);
      prev_t = t;
    }
    const double oc = std::log2(first_c / c) / 3, ot = std::log2(first_t / t) / 3;
    std::printf("[ quadrature ]   observed order corrected %.2f, trapezoid %.2f\n", oc, ot);
    EXPECT_GT(oc, 2.5) << "the end correction removes the ds^2 term";
  }
}

TEST(PotentialConvolution, GrowthRateWithinHalfPercentAtDtau1e3) {
  // Table 5.4 cases 2-D pinned, 4 modes, mu = 0.1, growth rate at 1.05 lambda_crit (p-method)
  // by ETD-AB4 at dtau = 1e-3 (a/b = 1 in the validation label). Before the end correction:
  // -0.91 % (M = 1.6) and -0.98 % (M = 1.8).
  struct Case {
    double mach, start;
  };
  for (const Case c : {Case{1.6, 360.0}, Case{1.8, 450.0}}) {
    const structure::PlateModel p = test::pinned_panel(0.0, 4);
    const test::PMethod pm = test::pmethod(p, c.mach, 0.1, c.start);
    const double g = test::marched_growth(p, c.mach, pm.lambda, 0.1, pm.omega, 1e-3, 6.0);
    std::printf(
        "[ growth ] M=%g 2-D lambda=%.3f: p-method %.5f, ETD-AB4 dtau 1e-3 %.5f (%+.3f %%)\n",
        c.mach, pm.lambda, pm.growth, g, 100 * (g / pm.growth - 1));
    EXPECT_TRUE(near_rel(g, pm.growth, 5e-3)) << "M = " << c.mach;
  }
}
