// The potential-flow kernels of a yawed flow (docs/potential-flow.md section 6, eq. (Y1)-(Y8)):
// the flow along x is today's code path; the mirror symmetries (Lambda and -Lambda; 90 degrees
// on the square with nx = ny); the memory length (Y7); and the exact Laplace transform of the
// kernels against an independent direct wavenumber integral
// (scripts/reference/potential_yawed.py, scripts/reference/potential_reference_yawed.json).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"

namespace {

using namespace taifun;
using namespace taifun::aero;
using cd = std::complex<double>;

AdmittanceSpec spec(double mach, double r, modes::Edge e, int nx, int ny, double angle) {
  AdmittanceSpec s;
  s.mach = mach;
  s.aspect_ratio = r;
  s.edges = e;
  s.modes_x = nx;
  s.modes_y = ny;
  s.flow_angle = angle;
  s.ds = 0.01;
  return s;
}

int index_of(int nx, int m, int n) { return (n - 1) * nx + (m - 1); }

TEST(PotentialYaw, FlowAlongXIsTodaysCodePath) {
  const AdmittanceSpec a = spec(1.6, 0.7, modes::Edge::Clamped, 3, 2, 0.0);
  AdmittanceSpec b = a;
  b.flow_angle = -0.0;
  const AdmittanceKernels ka(a), kb(b);
  EXPECT_EQ(ka.s_max(), admittance_memory_length(1.6));
  EXPECT_EQ(ka.breakpoints(), kb.breakpoints());
  for (const double s : {0.1, 0.7, 1.3, 2.2}) {
    Eigen::MatrixXd Ha, Ia, Hb, Ib;
    ka.evaluate(s, Ha, Ia);
    kb.evaluate(s, Hb, Ib);
    EXPECT_TRUE(Ha == Hb && Ia == Ib) << s;
  }
}

// eta -> 1 - eta maps psi_mn to (-1)^(n+1) psi_mn and the flow at Lambda to the flow at
// -Lambda: K(-L) = T K(L) T. On the square with nx = ny, xi <-> eta maps the flow at 90 degrees
// to the flow along x: K(90) = P K(0) P.
TEST(PotentialYaw, MirrorSymmetriesOfTheKernels) {
  for (const modes::Edge e : {modes::Edge::Pinned, modes::Edge::Clamped}) {
    const int nx = 3, ny = 2, n = nx * ny;
    const AdmittanceKernels kp(spec(1.8, 0.8, e, nx, ny, 35.0)), km(spec(1.8, 0.8, e, nx, ny, -35.0));
    EXPECT_EQ(kp.s_max(), km.s_max());
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; ++k) T(k, k) = (k / nx) % 2 == 0 ? 1.0 : -1.0;
    for (const double s : {0.15, 0.6, 1.1, 1.9}) {
      Eigen::MatrixXd Hp, Ip, Hm, Im;
      kp.evaluate(s, Hp, Ip);
      km.evaluate(s, Hm, Im);
      const double scale = std::max(Hp.cwiseAbs().maxCoeff(), 1e-300);
      EXPECT_LT((T * Hp * T - Hm).cwiseAbs().maxCoeff(), 1e-12 * scale) << s;
      EXPECT_LT((T * Ip * T - Im).cwiseAbs().maxCoeff(), 1e-12 * std::max(Ip.cwiseAbs().maxCoeff(), 1e-300)) << s;
    }
    const int m = 3;
    const AdmittanceKernels k0(spec(2.0, 1.0, e, m, m, 0.0)), k90(spec(2.0, 1.0, e, m, m, 90.0));
    EXPECT_NEAR(k90.s_max(), k0.s_max(), 1e-14 * k0.s_max());
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m * m, m * m);
    for (int a = 1; a <= m; ++a)
      for (int b = 1; b <= m; ++b) P(index_of(m, b, a), index_of(m, a, b)) = 1.0;
    for (const double s : {0.2, 0.8, 1.5}) {
      Eigen::MatrixXd H0, I0, H9, I9;
      k0.evaluate(s, H0, I0);
      k90.evaluate(s, H9, I9);
      EXPECT_LT((P * H0 * P - H9).cwiseAbs().maxCoeff(), 1e-11 * H0.cwiseAbs().maxCoeff()) << s;
      EXPECT_LT((P * I0 * P - I9).cwiseAbs().maxCoeff(), 1e-11 * I0.cwiseAbs().maxCoeff()) << s;
    }
  }
}

// eq. (Y7): the memory ends where the ring leaves the rectangle of offsets; the kernels are
// zero from there on and not before.
TEST(PotentialYaw, MemoryLengthOfAYawedFlow) {
  const double M = 2.0;
  // The square at 45 degrees: the ring leaves past the corner (1, 1): s - sqrt(2) = s/M.
  const AdmittanceKernels k(spec(M, 1.0, modes::Edge::Pinned, 2, 2, 45.0));
  EXPECT_NEAR(k.s_max(), std::sqrt(2.0) * M / (M - 1.0), 1e-13);
  // b = 2a (r = 0.5) at 90 degrees: the flow crosses the length b: s_max = (b/a) M/(M - 1).
  EXPECT_NEAR(AdmittanceKernels(spec(M, 0.5, modes::Edge::Pinned, 2, 2, 90.0)).s_max(),
              2.0 * M / (M - 1.0), 1e-13);
  Eigen::MatrixXd H, I;
  k.evaluate(k.s_max() * (1 + 1e-9), H, I);
  EXPECT_EQ(H.cwiseAbs().maxCoeff(), 0.0);
  k.evaluate(k.s_max() * 0.97, H, I);
  EXPECT_GT(H.cwiseAbs().maxCoeff() + I.cwiseAbs().maxCoeff(), 0.0);
  // An evaluation just inside s_max is already tiny (the ring touches the last corner).
  Eigen::MatrixXd H1, I1;
  k.evaluate(0.5 * k.s_max(), H1, I1);
  EXPECT_LT(H.cwiseAbs().maxCoeff(), 1e-2 * H1.cwiseAbs().maxCoeff());
  // The 2-D panel takes no yaw.
  try {
    (void)AdmittanceKernels(spec(M, 0.0, modes::Edge::Pinned, 3, 1, 10.0));
    FAIL() << "a yawed 2-D panel";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Flow angle: must be 0 for the 2-D panel", 0), 0u)
        << e.what();
  }
}

// The angle and s quadratures of a yawed flow are converged: the default kernels' transform
// against a refined angle rule (64 points + 2 per radian) and twice the s nodes.
TEST(PotentialYaw, QuadraturesAreConverged) {
  for (const double angle : {30.0, -75.0}) {
    const AdmittanceSpec sp = spec(2.0, 1.0, modes::Edge::Pinned, 2, 2, angle);
    AccuracyOptions fine;
    fine.min_points = 64;
    fine.points_per_radian = 2.0;
    const cd p(0.5, 1.0);
    const Eigen::MatrixXcd a = AdmittanceKernels(sp).laplace(p),
                           b = AdmittanceKernels(sp, fine).laplace(p, 192);
    const double d = (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
    EXPECT_LT(d, 1e-10) << angle;
    std::printf("yaw quadrature L=%g: default vs refined %.2e\n", angle, d);
  }
}

// (Y3) by the direct wavenumber integral (scripts/reference/potential_yawed.py: tensor Gauss
// over [-A, A]^2 with A up to 800 or 3200, Richardson-extrapolated; Re p > 0, where it is
// smooth) against the exact Laplace transform of the ring kernels (Y5), (Y6) and the kernel
// transform's compressed form that the p-method uses. Tolerance: 1e-6 of max |Q| plus the
// reference's own estimated error (est_rel_err, <= 2e-6 at a/b = 2).
TEST(PotentialYaw, TransformsMatchTheWavenumberIntegral) {
  std::ifstream in(std::string(TAIFUN_SOURCE_DIR) +
                   "/scripts/reference/potential_reference_yawed.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json cases = nlohmann::json::parse(in);
  ASSERT_GE(cases.size(), 5u);
  for (const auto& c : cases) {
    const modes::Edge e =
        c["edges"].get<std::string>() == "pinned" ? modes::Edge::Pinned : modes::Edge::Clamped;
    const AdmittanceSpec sp = spec(c["mach"], c["aspect_ratio"], e, c["nx"], c["ny"],
                                   c["flow_angle"]);
    const cd p(c["p"][0].get<double>(), c["p"][1].get<double>());
    const int n = sp.modes_x * sp.modes_y;
    Eigen::MatrixXcd ref(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ref(j, i) = cd(c["re"][j][i].get<double>(), c["im"][j][i].get<double>());
    const double scale = ref.cwiseAbs().maxCoeff();
    const double tol = (1e-6 + c["est_rel_err"].get<double>()) * scale;
    const AdmittanceKernels K(sp);
    const Eigen::MatrixXcd Q = K.laplace(p);
    const double err = (Q - ref).cwiseAbs().maxCoeff();
    EXPECT_LT(err, tol) << "M " << sp.mach << ", a/b " << sp.aspect_ratio << ", Lambda "
                        << sp.flow_angle << ": max |Q - Q_ref| / max |Q_ref| = " << err / scale
                        << "\nQ - Q_ref:\n" << (Q - ref);
    const KernelTransform T(K);
    const double errc = (T.compressed()(p) - ref).cwiseAbs().maxCoeff();
    EXPECT_LT(errc, tol) << "compressed, Lambda " << sp.flow_angle << ": " << errc / scale;
    std::printf("yaw check M=%g a/b=%g L=%g: exact %.2e, compressed %.2e (reference est %.1e)\n",
                sp.mach, sp.aspect_ratio, sp.flow_angle, err / scale, errc / scale,
                c["est_rel_err"].get<double>());
  }
}

}  // namespace
