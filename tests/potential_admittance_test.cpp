// Linearized-potential admittance kernels (lib/aero/potential/admittance.hpp).
// Derivation and the meaning of every check: docs/potential-flow.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "test_util.hpp"

namespace {

using namespace taifun::aero;
using taifun::modes::Edge;
using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// ---- named tolerances ------------------------------------------------------------------
// docs/potential-flow.md section 5: "table Laplace, ds = 0.01, vs reference: <= 4e-6 rel"
// (measured 3.8e-6; was asserted at 1e-4).
constexpr double kTableLaplaceRelTol = 4e-6;
// The table's quasi-steady limit against Ackeret (a different comparison: unchanged, measured
// 4.2e-6).
constexpr double kTableAckeretRelTol = 1e-4;
// README "kernels equal an independent frequency-domain computation to 4e-8" (measured 3.4e-8
// at a/b = 1, p = 0, within the reference's own estimated error of 6e-8; the README said 3e-8
// and docs/potential-flow.md "<= 1e-8 (pinned)", both below the measurement; was asserted at
// 1e-6).
constexpr double kExactLaplaceRelTol = 4e-8;
constexpr double kSpectralKernelTol = 1e-7;   // pointwise kernels vs wavenumber integrals
constexpr double kSmallAspectRelTol = 1e-5;   // r = 1e-3 vs the 2-D kernels (error O(r^2))
constexpr double kAckeretRelTol = 1e-7;       // exact quasi-steady 2-D limits
constexpr double kQuadratureRelTol = 1e-10;   // default vs refined angle quadrature
constexpr double kPistonFlutterAbsTol = 0.5;  // lambda/M of the 8-mode piston coalescence

AdmittanceSpec spec(double M, double r, Edge e, int nx, int ny, double ds = 0.01) {
  AdmittanceSpec s;
  s.mach = M;
  s.aspect_ratio = r;
  s.edges = e;
  s.modes_x = nx;
  s.modes_y = ny;
  s.ds = ds;
  return s;
}

double max_abs(const Eigen::MatrixXcd& A) { return A.cwiseAbs().maxCoeff(); }

// max |A - B| / max |B| with the worst entry printed on failure
::testing::AssertionResult matrix_near_rel(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B,
                                           double tol, const std::string& what) {
  Eigen::Index r = 0, c = 0;
  const double err = (A - B).cwiseAbs().maxCoeff(&r, &c);
  const double rel = err / max_abs(B);
  std::printf(
      "%s: max rel err %.2e (tol %.0e), worst entry (%d,%d): expected %.10f%+.10fi, "
      "actual %.10f%+.10fi\n",
      what.c_str(), rel, tol, int(r), int(c), B(r, c).real(), B(r, c).imag(), A(r, c).real(),
      A(r, c).imag());
  if (rel <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": relative error " << rel << " > " << tol;
}

// ---- frequency-domain reference --------------------------------------------------------
// Produced by the independent wavenumber-integral script (no time-domain kernels):
//   /usr/bin/python3 scripts/reference/potential_freq_domain.py --only 2d
//       --out scripts/reference/potential_reference_2d.json
//   /usr/bin/python3 scripts/reference/potential_freq_domain.py
//       --case 1.2,1,pinned,2,2,0.2 --case 1.2,1,pinned,2,2,2 --case 1.6,1,clamped,2,2,1
//       --case 2,1,pinned,2,2,0 --case 2,1,clamped,2,2,0.2
//       --out scripts/reference/potential_reference_3d.json
//   /usr/bin/python3 scripts/reference/potential_freq_domain.py
//       --case 1.2,0,pinned,3,1,0.2+0.8j --case 2,0,clamped,3,1,0.2+0.8j
//       --out scripts/reference/potential_reference_2d_complex_p.json
//   /usr/bin/python3 scripts/reference/emit_cpp_constants.py
//       scripts/reference/potential_reference_2d.json
//       scripts/reference/potential_reference_2d_complex_p.json
//       scripts/reference/potential_reference_3d.json
// Qhat_ji(p), row-major (row j = test function, column i = mode).
struct RefCase {
  double mach, r;
  Edge edge;
  int nx, ny;
  cd p;
  std::vector<double> re, im;
};

const std::vector<RefCase>& reference_cases() {
  static const std::vector<RefCase> cases = {
      // clang-format off
    {1.2, 0.0, Edge::Pinned, 3, 1, {0.0, 0.05},  // est. rel. err 5.4e-10
     {-6.763080247740e-03, -2.014572234199e+00, -2.240311249349e-03, 2.014572234199e+00, -2.925541911500e-05, -3.619061024522e+00, -2.240311249349e-03, 3.619061024522e+00, -7.421193629044e-04},
     {-4.752969055050e-02, 4.376832129147e-04, 2.914891791670e-04, -4.376832129147e-04, -4.829528434138e-02, -1.449355599433e-04, 2.914891791670e-04, 1.449355599433e-04, -4.792000303062e-02}},
    {1.2, 0.0, Edge::Pinned, 3, 1, {0.0, 0.5},  // est. rel. err 5.1e-10
     {-4.876765121686e-01, -2.238591291646e+00, -5.570340495379e-02, 2.238591291646e+00, -2.287200509834e-01, -3.851213428074e+00, -5.570340495379e-02, 3.851213428074e+00, -9.181923876553e-03},
     {-1.243972938469e-01, 3.268562471501e-01, 1.939103466364e-01, -3.268562471501e-01, -6.677489711217e-01, -3.217186407198e-02, 1.939103466364e-01, 3.217186407198e-02, -5.133036695642e-01}},
    {1.2, 0.0, Edge::Pinned, 3, 1, {0.0, 2.0},  // est. rel. err 1.7e-09
     {-2.280588038425e-01, -1.011800622633e+00, -4.481106268521e-02, 1.011800622633e+00, -1.285628391875e+00, -1.677845719122e+00, -4.481106268521e-02, 1.677845719122e+00, -4.466567468782e+00},
     {1.115028672801e+00, 2.948270696047e-01, -4.183448245314e-01, -2.948270696047e-01, 1.932806698514e+00, 1.869392164999e+00, -4.183448245314e-01, -1.869392164999e+00, 1.277146581855e+00}},
    {1.6, 0.0, Edge::Clamped, 3, 1, {0.0, 0.2},  // est. rel. err 1.0e-14
     {-1.489022760423e-02, -3.424595128990e+00, 6.488911181079e-05, 3.424595128990e+00, -1.108627634412e-04, -5.371854249782e+00, 6.488911181079e-05, 5.371854249782e+00, -3.030270934372e-07},
     {8.767963170635e-02, 1.267148060730e-03, -2.829834207231e-02, -1.267148060730e-03, 5.669430542860e-02, 5.765847714591e-06, -2.829834207231e-02, -5.765847714592e-06, 5.725526901967e-02}},
    {1.6, 0.0, Edge::Clamped, 3, 1, {0.0, 1.0},  // est. rel. err 3.4e-14
     {-3.108501779719e-01, -3.565138754044e+00, 3.469672493302e-02, 3.565138754044e+00, -5.982296950272e-02, -5.480612858851e+00, 3.469672493302e-02, 5.480612858851e+00, -4.190581230591e-03},
     {5.930094521339e-01, 1.341851397602e-01, -1.044655683368e-01, -1.341851397602e-01, 2.156998981512e-01, 1.574241063742e-02, -1.044655683368e-01, -1.574241063742e-02, 2.537134029407e-01}},
    {2.0, 0.0, Edge::Pinned, 3, 1, {0.0, 1.0},  // est. rel. err 5.7e-10
     {-3.339376512810e-02, -7.891047228260e-01, -7.772204712826e-03, 7.891047228260e-01, -7.080553609021e-03, -1.395517445608e+00, -7.772204712826e-03, 1.395517445608e+00, -1.838318295334e-03},
     {2.081351195468e-01, 1.510518273454e-02, 9.568894298112e-03, -1.510518273454e-02, 1.822939388865e-01, -3.431132952441e-03, 9.568894298112e-03, 3.431132952441e-03, 1.926232353185e-01}},
    {2.0, 0.0, Edge::Clamped, 3, 1, {0.0, 0.05},  // est. rel. err 8.9e-15
     {-2.404985772873e-04, -2.463499741615e+00, 3.722959074439e-08, 2.463499741615e+00, -6.358400763755e-08, -3.871055541437e+00, 3.722959074373e-08, 3.871055541437e+00, -6.202375127812e-12},
     {2.887193222847e-02, 3.850761824297e-06, -9.621151014289e-03, -3.850761824310e-06, 1.924260272030e-02, 6.249001844081e-10, -9.621151014289e-03, -6.249001809193e-10, 1.924433165871e-02}},
    {1.2, 0.0, Edge::Pinned, 3, 1, {0.2, 0.8},  // est. rel. err 8.1e-10
     {-4.713284132631e-01, -1.837816313420e+00, 2.069983997603e-01, 1.837816313420e+00, -9.415517033673e-01, -3.970464242230e+00, 2.069983997603e-01, 3.970464242230e+00, -5.215824211492e-01},
     {3.349565100445e-01, 6.123775270373e-01, 1.897817531990e-01, -6.123775270373e-01, -4.283977928514e-01, 4.949779389129e-01, 1.897817531990e-01, -4.949779389129e-01, -8.747077717832e-01}},
    {2.0, 0.0, Edge::Clamped, 3, 1, {0.2, 0.8},  // est. rel. err 7.6e-14
     {7.278023971610e-02, -2.483308610111e+00, -3.360959575873e-02, 2.483308610111e+00, 6.832218230145e-02, -3.885569246617e+00, -3.360959575873e-02, 3.885569246617e+00, 7.466464615181e-02},
     {5.032816837965e-01, 2.618139702704e-02, -1.518444492197e-01, -2.618139702704e-02, 3.039929218277e-01, 9.183215424519e-03, -1.518444492197e-01, -9.183215424519e-03, 3.056755326063e-01}},
    {1.2, 1.0, Edge::Pinned, 2, 2, {0.0, 0.2},  // est. rel. err 3.7e-08
     {-4.345203119139e-01, -9.535303214251e-01, -3.454604688624e-20, 1.651397941741e-19, 9.535303214251e-01, -6.955789456591e-01, -1.651397941741e-19, 8.188484174212e-19, -3.454604688624e-20, 1.651397941741e-19, -5.026515422097e-01, -3.548596117600e-01, -1.651397941741e-19, 8.188484174212e-19, 3.548596117600e-01, -1.646025882591e+00},
     {4.938436785626e-02, 6.632317398454e-02, -1.680825748705e-19, -5.714317081324e-19, -6.632317398454e-02, -8.999454206594e-03, 5.714317081324e-19, -9.221422455407e-19, -1.680825748705e-19, -5.714317081324e-19, 5.253134969734e-02, -3.303912553275e-02, 5.714317081324e-19, -9.221422455407e-19, 3.303912553275e-02, 1.786646733624e-01}},
    {1.2, 1.0, Edge::Pinned, 2, 2, {0.0, 2.0},  // est. rel. err 5.8e-08
     {-2.320322841800e-01, -5.885672355419e-01, 5.838086230487e-20, 2.850269191859e-21, 5.885672355419e-01, -5.800949760453e-01, -2.850269191859e-21, 6.291235010566e-19, 5.838086230487e-20, 2.850269191859e-21, -4.899922479358e-01, -5.832980364843e-01, -2.850269191859e-21, 6.291235010566e-19, 5.832980364843e-01, -8.679930780975e-01},
     {6.141223079529e-01, 6.974835047100e-02, -1.299448638425e-20, -1.124349833518e-19, -6.974835047100e-02, 1.076803848951e+00, 1.124349833518e-19, -2.388716884255e-20, -1.299448638425e-20, -1.124349833518e-19, 4.696372292467e-01, -2.638259270676e-01, 1.124349833518e-19, -2.388716884255e-20, 2.638259270676e-01, 1.265105313751e+00}},
    {1.6, 1.0, Edge::Clamped, 2, 2, {0.0, 1.0},  // est. rel. err 8.8e-11
     {-1.690754107208e+00, -5.580736886513e+00, -2.749986596744e-18, 2.985866254553e-18, 5.580736886513e+00, -9.512514587037e-01, -2.985866254553e-18, -2.090344096185e-18, -2.749986596744e-18, 2.985866254553e-18, -2.267203934020e+00, -3.379014614971e+00, -2.985866254553e-18, -2.090344096185e-18, 3.379014614971e+00, -2.295555412937e+00},
     {1.536087519344e+00, 5.506177915208e-01, 6.890935930916e-19, 1.791241704178e-18, -5.506177915208e-01, 4.531838408558e-01, -1.791241704178e-18, 1.500297565990e-18, 6.890935930916e-19, 1.791241704178e-18, 1.329204802688e+00, 2.019455743338e-01, -1.791241704178e-18, 1.500297565990e-18, -2.019455743338e-01, 1.031564615743e+00}},
    {2.0, 1.0, Edge::Pinned, 2, 2, {0.0, 0.0},  // est. rel. err 1.4e-07
     {-6.543123846104e-02, -4.173408562456e-01, -8.713358742949e-20, -7.778881010982e-20, 4.173408562456e-01, -2.537245319029e-02, 7.778881010982e-20, -1.473617737627e-21, -8.713358742949e-20, -7.778881010982e-20, -1.913365611665e-01, -4.396990089414e-01, 7.778881010982e-20, -1.473617737627e-21, 4.396990089414e-01, -1.637335478638e-01},
     {-1.294201502462e-19, 8.727001842499e-18, 2.205496168449e-20, -4.971971690924e-20, 5.211710790308e-18, -1.234125835902e-16, 4.971971690924e-20, 7.078132645327e-19, 2.205496168449e-20, -4.971971690924e-20, 6.431563546094e-17, -1.394660305089e-17, 4.971971690924e-20, 7.078132645327e-19, 1.373628661238e-17, 8.317218568076e-17}},
    {2.0, 1.0, Edge::Clamped, 2, 2, {0.0, 0.2},  // est. rel. err 1.2e-10
     {-7.230173285014e-01, -4.011545982900e+00, 1.448586130241e-18, -3.731616498492e-19, 4.011545982900e+00, -1.941806923196e-01, 3.731616498492e-19, 8.262377847080e-19, 1.448586130241e-18, -3.731616498492e-19, -1.344382858217e+00, -2.830991744913e+00, 3.731616498492e-19, 8.262377847080e-19, 2.830991744913e+00, -7.645181537757e-01},
     {2.252547071789e-01, 3.766000191000e-02, 2.450848934326e-19, 2.426331774561e-20, -3.766000191000e-02, 1.050368979110e-01, -2.426331774561e-20, -2.488851148596e-18, 2.450848934326e-19, 2.426331774561e-20, 1.953073652700e-01, 4.028962972090e-02, -2.426331774561e-20, -2.488851148596e-18, -4.028962972090e-02, 9.976911817660e-02}},
      // clang-format on
  };
  return cases;
}

Eigen::MatrixXcd ref_matrix(const RefCase& c) {
  const int n = c.nx * c.ny;
  Eigen::MatrixXcd Q(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Q(j, i) = cd(c.re[j * n + i], c.im[j * n + i]);
  return Q;
}

std::string label(const RefCase& c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "M=%.1f r=%.1f %s %dx%d p=%.2f%+.2fi", c.mach, c.r,
                c.edge == Edge::Pinned ? "pinned" : "clamped", c.nx, c.ny, c.p.real(), c.p.imag());
  return buf;
}

// ---- tests -----------------------------------------------------------------------------

TEST(PotentialAdmittance, RejectsInvalidSpecs) {
  auto throws_input = [](const AdmittanceSpec& s) {
    try {
      compute_admittance(s);
    } catch (const taifun::Error& e) {
      return e.kind() == taifun::ErrorKind::Input;
    }
    return false;
  };
  EXPECT_TRUE(throws_input(spec(1.0, 0.0, Edge::Pinned, 2, 1)));   // M = 1
  EXPECT_TRUE(throws_input(spec(0.8, 0.0, Edge::Pinned, 2, 1)));   // subsonic
  EXPECT_TRUE(throws_input(spec(1.5, 0.0, Edge::Pinned, 2, 2)));   // 2-D with ny = 2
  EXPECT_TRUE(throws_input(spec(1.5, -1.0, Edge::Pinned, 2, 1)));  // r < 0
  EXPECT_TRUE(throws_input(spec(1.5, 0.0, Edge::Pinned, 0, 1)));   // no modes
  EXPECT_TRUE(throws_input(spec(1.5, 0.0, Edge::Pinned, 2, 1, 0.0)));
  AdmittanceSpec s = spec(1.5, 0.0, Edge::Pinned, 2, 1, 0.01);
  s.nsteps = 250;  // 2.5 < s_max = 3: memory would be truncated
  EXPECT_TRUE(throws_input(s));
  s.nsteps = 300;
  EXPECT_NO_THROW(compute_admittance(s));
}

TEST(PotentialAdmittance, TableLayoutAndAutomaticSteps) {
  for (double M : {1.2, 1.6, 2.0, 3.7}) {
    const AdmittanceTable t = compute_admittance(spec(M, 0.0, Edge::Pinned, 2, 1, 0.013));
    const double smax = M / (M - 1.0);
    EXPECT_DOUBLE_EQ(t.s_max, smax);
    EXPECT_GE(t.spec.nsteps * t.spec.ds, smax * (1 - 1e-12)) << "M=" << M;
    EXPECT_LT((t.spec.nsteps - 1) * t.spec.ds, smax) << "more steps than needed";
    ASSERT_EQ(t.s.size(), std::size_t(t.spec.nsteps + 1));
    ASSERT_EQ(t.H.size(), t.s.size() * 4);
    for (std::size_t i = 0; i < t.s.size(); ++i)
      EXPECT_DOUBLE_EQ(t.s[i], static_cast<double>(i) * 0.013);
    // layout [i][j][k]: compare with the pointwise evaluator
    const AdmittanceKernels K(t.spec);
    Eigen::MatrixXd H, I;
    const int step = t.spec.nsteps / 3;
    K.evaluate(t.s[step], H, I);
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(t.h(step, j, k), H(j, k));
        EXPECT_EQ(t.i(step, j, k), I(j, k));
        EXPECT_EQ(t.H_at(step)(j, k), H(j, k));
        EXPECT_EQ(t.I_at(step)(j, k), I(j, k));
      }
  }
}

TEST(PotentialAdmittance, ThreadsGiveIdenticalTables) {
  const AdmittanceSpec s = spec(1.3, 1.0, Edge::Clamped, 3, 2, 0.02);
  AccuracyOptions a1, a2;
  a1.threads = 1;
  a2.threads = 2;
  const AdmittanceTable t1 = compute_admittance(s, a1), t2 = compute_admittance(s, a2);
  EXPECT_EQ(t1.H, t2.H);
  EXPECT_EQ(t1.I, t2.I);
}

TEST(PotentialAdmittance, PistonMatrices) {
  // S_ji = (1/M) int X_i' X_j, D_ji = (1/M) int X_i X_j (x int Y Y for r > 0)
  const double M = 1.7;
  const AdmittanceTable t = compute_admittance(spec(M, 0.0, Edge::Pinned, 2, 1));
  EXPECT_NEAR(t.S(0, 1), -4.0 / 3.0 / M, 1e-14);  // row 1 (test), column 2 (mode)
  EXPECT_NEAR(t.S(1, 0), 4.0 / 3.0 / M, 1e-14);
  EXPECT_NEAR(t.S(0, 0), 0.0, 1e-14);
  EXPECT_NEAR(t.D(0, 0), 0.5 / M, 1e-14);
  EXPECT_NEAR(t.D(0, 1), 0.0, 1e-14);
  const AdmittanceTable c = compute_admittance(spec(M, 1.0, Edge::Clamped, 2, 2));
  // clamped: int X_1^2 = 3/2, int X_1 X_2 = 0; index k = (n-1) nx + (m-1)
  EXPECT_NEAR(c.D(0, 0), 1.5 * 1.5 / M, 1e-13);
  EXPECT_NEAR(c.D(3, 3), 1.0 * 1.0 / M, 1e-13);  // int X_2^2 = 1
  // consistency with the correlation closed forms: -C'_ij(0) = int X_i' X_j
  const potential_detail::FamilyCorrelation fc(taifun::modes::Family::Clamped, 2);
  EXPECT_NEAR(c.S(1, 0) * M, -fc.c1[0 * 2 + 1].eval(0.0) * 1.5, 1e-12);
}

TEST(PotentialAdmittance, PistonFlutterOfPinned2DPanel) {
  // Sign convention check requested by the lead: M q'' + K q + (lambda/M) A q = 0 with
  // A = M S (S from the table), K = pi^4 m^4 / 2, mass 1/2: modes 1 and 2 coalesce at
  // lambda/M = 343.3 (8 modes; 2 modes give 274.0).
  const int N = 8;
  const AdmittanceTable t = compute_admittance(spec(2.0, 0.0, Edge::Pinned, N, 1));
  const Eigen::MatrixXd A = t.S * 2.0;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  for (int m = 1; m <= N; ++m) K(m - 1, m - 1) = std::pow(kPi * m, 4) / 2.0;
  auto lowest_pair_complex = [&](double lam) {
    const Eigen::MatrixXd Mi = 2.0 * Eigen::MatrixXd::Identity(N, N);
    const Eigen::VectorXcd ev = taifun::linalg::eigenvalues(Mi * (K + lam * A));
    double minre = 1e300, im_of_min = 0;
    for (int i = 0; i < N; ++i)
      if (ev[i].real() < minre) {
        minre = ev[i].real();
        im_of_min = ev[i].imag();
      }
    return std::abs(im_of_min) > 1e-8 * std::abs(minre);
  };
  double lo = 100, hi = 400;
  ASSERT_FALSE(lowest_pair_complex(lo));
  ASSERT_TRUE(lowest_pair_complex(hi));
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (lowest_pair_complex(mid) ? hi : lo) = mid;
  }
  std::printf("piston coalescence lambda/M: expected 343.3, actual %.3f\n", hi);
  EXPECT_NEAR(hi, 343.3, kPistonFlutterAbsTol);
  EXPECT_GT(t.D.ldlt().vectorD().minCoeff(), 0.0) << "aerodynamic damping must be positive";
}

TEST(PotentialAdmittance, FiniteMemoryKernelsVanishBeyondSmax) {
  for (double M : {1.05, 1.2, 2.0, 4.0})
    for (double r : {0.0, 1.0})
      for (Edge e : {Edge::Pinned, Edge::Clamped}) {
        const AdmittanceSpec s = spec(M, r, e, 3, r == 0 ? 1 : 2, 0.01);
        const AdmittanceTable t = compute_admittance(s);
        double hmax = 0.0, tail = 0.0;
        for (int i = 0; i <= t.spec.nsteps; ++i) {
          const double mh = t.H_at(i).cwiseAbs().maxCoeff(), mi = t.I_at(i).cwiseAbs().maxCoeff();
          hmax = std::max(hmax, mh);
          if (t.s[i] >= t.s_max) tail = std::max({tail, mh, mi});
        }
        EXPECT_EQ(tail, 0.0) << "M=" << M << " r=" << r;
        EXPECT_EQ(t.H_at(0).cwiseAbs().maxCoeff(), 0.0);
        const AdmittanceKernels K(s);
        Eigen::MatrixXd H, I;
        for (double x : {1.0 + 1e-12, 1.01, 1.5, 3.0}) {
          K.evaluate(x * t.s_max, H, I);
          EXPECT_EQ(H.cwiseAbs().maxCoeff() + I.cwiseAbs().maxCoeff(), 0.0);
        }
        // continuity at s_max: |H| ~ (s_max - s)^{3/2} (pinned), faster for clamped
        K.evaluate(t.s_max - 1e-4, H, I);
        const double near = H.cwiseAbs().maxCoeff();
        EXPECT_LT(near, 1e-4 * hmax) << "M=" << M << " r=" << r << " |H(s_max-1e-4)| = " << near;
      }
}

TEST(PotentialAdmittance, KernelsMatchWavenumberIntegrals2D) {
  // H, I of M = 1.6, pinned, 2 modes from the corrected eq. (3.39)/(3.40) evaluated by
  // direct wavenumber quadrature (independent code):
  //   /usr/bin/python3 scripts/reference/potential_kernels_spectral.py --mach 1.6
  //       --edge pinned --nx 2 --s 0.5 1.5 2.5 3.0 3.5
  // (values for A = 12000; change A -> 2A <= 1.7e-8).  s = 3.0, 3.5 > s_max = 2.667 give
  // |H| <= 4e-10, |I| <= 4e-14 there: the wavenumber form also has the finite memory.
  struct Row {
    double s;
    double H[4], I[4];
  };
  const Row rows[] = {
      {0.5,
       {-0.418361329369, -0.947077127196, 0.947077127196, 0.590305439282},
       {0.063476744444, -0.113036973453, 0.113036973453, 0.355153922973}},
      {1.5,
       {0.192918970044, 0.123501516873, -0.123501516873, 0.14477713265},
       {0.044417960755, 0.058513088542, -0.058513088542, -0.066319670002}},
      {2.5,
       {0.014248698594, 0.028119889725, -0.028119889725, -0.055488301506},
       {0.000358246465, 0.000711231398, -0.000711231398, -0.001411973816}},
  };
  const AdmittanceKernels K(spec(1.6, 0.0, Edge::Pinned, 2, 1));
  for (const Row& row : rows) {
    Eigen::MatrixXd H, I;
    K.evaluate(row.s, H, I);
    for (int q = 0; q < 4; ++q) {
      EXPECT_NEAR(H(q / 2, q % 2), row.H[q], kSpectralKernelTol) << "H s=" << row.s << " q=" << q;
      EXPECT_NEAR(I(q / 2, q % 2), row.I[q], kSpectralKernelTol) << "I s=" << row.s << " q=" << q;
    }
  }
}

TEST(PotentialAdmittance, LaplaceMatchesFrequencyDomainReference) {
  for (const RefCase& c : reference_cases()) {
    const AdmittanceSpec s = spec(c.mach, c.r, c.edge, c.nx, c.ny, 0.01);
    const Eigen::MatrixXcd ref = ref_matrix(c);
    const cd p = c.p;
    const AdmittanceTable t = compute_admittance(s);
    EXPECT_TRUE(matrix_near_rel(generalized_force_laplace(t, p), ref, kTableLaplaceRelTol,
                                "table " + label(c)));
    const AdmittanceKernels K(s);
    EXPECT_TRUE(matrix_near_rel(K.laplace(p), ref, kExactLaplaceRelTol, "exact " + label(c)));
  }
}

TEST(PotentialAdmittance, RealKernelsGiveConjugateSymmetricForce) {
  const AdmittanceTable t = compute_admittance(spec(1.4, 1.0, Edge::Pinned, 2, 2));
  const cd p(0.1, 0.7);
  EXPECT_LT(max_abs(generalized_force_laplace(t, std::conj(p)) -
                    generalized_force_laplace(t, p).conjugate()),
            1e-14);
}

TEST(PotentialAdmittance, QuasiSteady2DIsAckeret) {
  // 2-D exact results: Qhat(0) = A / beta, dQhat/dp(0) = (M^2 - 2)/beta^3 B
  // (A_ji = int X_i' X_j, B_ji = int X_i X_j): the memory turns 1/M into Ackeret's 1/beta.
  for (double M : {1.2, 2.0, 5.0})
    for (Edge e : {Edge::Pinned, Edge::Clamped}) {
      const AdmittanceSpec s = spec(M, 0.0, e, 4, 1, 0.01);
      const AdmittanceKernels K(s);
      const AdmittanceTable t = compute_admittance(s);
      const double beta = std::sqrt(M * M - 1);
      const Eigen::MatrixXcd A = (t.S * M / beta).cast<cd>();
      const Eigen::MatrixXcd B = (t.D * M * (M * M - 2) / std::pow(beta, 3)).cast<cd>();
      const std::string tag = "M=" + std::to_string(M) + (e == Edge::Pinned ? " P" : " C");
      EXPECT_TRUE(matrix_near_rel(K.laplace(0.0), A, kAckeretRelTol, "Qhat(0) exact " + tag));
      EXPECT_TRUE(matrix_near_rel(generalized_force_laplace(t, 0.0), A, kTableAckeretRelTol,
                                  "Qhat(0) table " + tag));
      const double h = 1e-4;  // central difference: O(h^2 int s^3 |H|) ~ 1e-8
      const Eigen::MatrixXcd dQ = (K.laplace(h) - K.laplace(-h)) / (2 * h);
      EXPECT_TRUE(matrix_near_rel(dQ, B, 1e-6, "dQhat/dp(0) " + tag));
    }
}

TEST(PotentialAdmittance, SmallAspectRatioTendsTo2D) {
  // r -> 0: H_3D[(m,n),(m',n')] -> (int Y_n Y_n') H_2D[m,m'] (error O(r^2)); same for S, D.
  for (Edge e : {Edge::Pinned, Edge::Clamped}) {
    const int nx = 4, ny = 2;
    const AdmittanceKernels K2(spec(1.3, 0.0, e, nx, 1));
    const AdmittanceKernels K3(spec(1.3, 1e-3, e, nx, ny));
    Eigen::MatrixXd S2, D2, S3, D3, By(ny, ny);
    piston_matrices(spec(1.3, 0.0, e, nx, 1), S2, D2);
    piston_matrices(spec(1.3, 1e-3, e, nx, ny), S3, D3);
    for (int a = 0; a < ny; ++a)
      for (int b = 0; b < ny; ++b) By(a, b) = D3(a * nx, b * nx) / D2(0, 0);  // int Y_a Y_b
    double worst = 0.0, scale = 0.0;
    for (double s : {0.05, 0.4, 1.0, 2.2, 3.9}) {
      Eigen::MatrixXd H2, I2, H3, I3;
      K2.evaluate(s, H2, I2);
      K3.evaluate(s, H3, I3);
      for (int nj = 0; nj < ny; ++nj)
        for (int ni = 0; ni < ny; ++ni)
          for (int mj = 0; mj < nx; ++mj)
            for (int mi = 0; mi < nx; ++mi) {
              const int J = nj * nx + mj, I = ni * nx + mi;
              worst = std::max({worst, std::abs(H3(J, I) - By(ni, nj) * H2(mj, mi)),
                                std::abs(I3(J, I) - By(ni, nj) * I2(mj, mi))});
              scale = std::max({scale, std::abs(H2(mj, mi)), std::abs(I2(mj, mi))});
              EXPECT_NEAR(S3(J, I), By(ni, nj) * S2(mj, mi), 1e-13);
            }
    }
    std::printf("r=1e-3 vs 2-D (%s): max |diff| / max|K| = %.2e (tol %.0e)\n",
                e == Edge::Pinned ? "pinned" : "clamped", worst / scale, kSmallAspectRelTol);
    EXPECT_LT(worst / scale, kSmallAspectRelTol);
  }
}

TEST(PotentialAdmittance, HighMachLimit) {
  // S, D are the piston matrices (1/M) for every M.  The memory kernels are O(M^-3):
  //   H(s) ~ -(s / 2M^3) C'''(s),  I(s) ~ (s / 2M^3) C''(s)   (2-D, 0 < s < 1)
  // so Qhat -> piston theory and the difference 1/beta - 1/M = 1/(2M^3) + ... is carried by
  // the kernels.
  const potential_detail::FamilyCorrelation fc(taifun::modes::Family::Pinned, 3);
  for (double M : {50.0, 200.0}) {
    const AdmittanceKernels K(spec(M, 0.0, Edge::Pinned, 3, 1));
    double worst = 0.0, scale = 0.0;
    for (double s : {0.2, 0.5, 0.8}) {
      Eigen::MatrixXd H, I;
      K.evaluate(s, H, I);
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          const int p = i * 3 + j;
          const double h = 1e-4;
          const double c3 = (fc.c2[p].eval(s + h) - fc.c2[p].eval(s - h)) / (2 * h);
          const double Ha = -s / (2 * M * M * M) * c3, Ia = s / (2 * M * M * M) * fc.c2[p].eval(s);
          worst = std::max({worst, std::abs(H(j, i) - Ha), std::abs(I(j, i) - Ia)});
          scale = std::max({scale, std::abs(Ha), std::abs(Ia)});
        }
    }
    const double rel = worst / scale;
    // measured: 2.9e-3 at M = 50, 1.8e-4 at M = 200, i.e. 7.3/M^2
    std::printf(
        "M=%g: kernels vs O(M^-3) asymptote: max rel diff %.2e (bound 10/M^2 = %.1e), "
        "max|K| M^3 = %.3f\n",
        M, rel, 10 / (M * M), scale * M * M * M);
    EXPECT_LT(rel, 10.0 / (M * M));
    const AdmittanceTable t = compute_admittance(spec(M, 1.0, Edge::Pinned, 2, 2));
    double kmax = 0.0;
    for (double x : t.H) kmax = std::max(kmax, std::abs(x));
    EXPECT_LT(kmax, 100.0 / (M * M * M)) << "3-D kernels must vanish like M^-3";
    const Eigen::MatrixXcd piston = (t.S + cd(0, 1) * t.D).cast<cd>();
    // measured: 1.2e-3 at M = 50, 7.4e-5 at M = 200, i.e. 3/M^2
    EXPECT_TRUE(matrix_near_rel(generalized_force_laplace(t, cd(0, 1)), piston, 5.0 / (M * M),
                                "M=" + std::to_string(M) + " Qhat(i) vs piston"));
  }
}

TEST(PotentialAdmittance, QuadratureConverged) {
  // Measures the accuracy claim of AccuracyOptions: default vs refined angle quadrature.
  AccuracyOptions fine;
  fine.min_points = 64;
  fine.points_per_radian = 2.0;
  double worst = 0.0;
  for (double M : {1.05, 1.2, 2.0, 5.0})
    for (double r : {0.0, 0.5, 1.0, 3.0})
      for (Edge e : {Edge::Pinned, Edge::Clamped}) {
        const AdmittanceSpec s = spec(M, r, e, 12, r == 0 ? 1 : 3);
        const AdmittanceKernels K(s), Kf(s, fine);
        double err = 0.0, scale = 0.0;
        for (int q = 1; q <= 12; ++q) {
          const double x = K.s_max() * q / 12.5;
          Eigen::MatrixXd H, I, Hf, If;
          K.evaluate(x, H, I);
          Kf.evaluate(x, Hf, If);
          err = std::max({err, (H - Hf).cwiseAbs().maxCoeff(), (I - If).cwiseAbs().maxCoeff()});
          scale = std::max({scale, Hf.cwiseAbs().maxCoeff(), If.cwiseAbs().maxCoeff()});
        }
        worst = std::max(worst, err / scale);
        EXPECT_LT(err / scale, kQuadratureRelTol) << "M=" << M << " r=" << r;
      }
  std::printf("default vs refined quadrature: worst max|diff|/max|K| = %.2e (tol %.0e)\n", worst,
              kQuadratureRelTol);
}

TEST(PotentialAdmittance, TimingOf12ModeTables) {
  // Information only (no assertion on time): the 12 x 1, M = 1.2, ds = 0.01 tables.
  for (double r : {0.0, 1.0}) {
    const auto t0 = std::chrono::steady_clock::now();
    const AdmittanceTable t = compute_admittance(spec(1.2, r, Edge::Pinned, 12, 1, 0.01));
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("12x1 table, M=1.2, r=%g, ds=0.01, %d steps: %.3f s\n", r, t.spec.nsteps, dt);
    EXPECT_EQ(t.spec.nsteps, 600);
  }
}

}  // namespace
