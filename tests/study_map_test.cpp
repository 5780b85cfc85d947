// taifun-map's library: Benettin's largest Lyapunov exponent on systems with known
// exponents (Lorenz, a damped oscillator), the keys of a plan (stable, sensitive to the case,
// kept by an extended axis), refused points and studies, the point and map files, and the
// classification of the 2-D pinned panel's points (flat, buckled vs the closed form, lco,
// chaotic with its Lyapunov exponent and the 0-1 test agreeing).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/lyapunov.hpp"
#include "core/error.hpp"
#include "h5/hdf5.hpp"
#include "io/map_file.hpp"
#include "study/map.hpp"
#include "test_util.hpp"

namespace {

using namespace taifun;
constexpr double kPi = std::numbers::pi;

// Classical RK4 steps of dx/dt = f(x) over [t, t + T]; V a fixed-size vector where the
// system allows (no heap allocation per stage: millions of stages, slow under ASan otherwise).
template <class V, class F>
void rk4(V& x, double T, double h, F f) {
  const int n = static_cast<int>(std::lround(T / h));
  for (int i = 0; i < n; ++i) {
    const V k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

TEST(MapLyapunov, LorenzLargestExponentIs0906) {
  // sigma = 10, rho = 28, beta = 8/3: lambda_max = 0.9056 (Sprott, "Chaos and Time-Series
  // Analysis", 2003, table A.1).
  auto lorenz = [](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(10 * (x(1) - x(0)), x(0) * (28 - x(2)) - x(1),
                           x(0) * x(1) - 8.0 / 3.0 * x(2));
  };
  Eigen::Vector3d y0(1, 1, 20);
  rk4(y0, 20, 0.002, lorenz);  // onto the attractor
  const Eigen::VectorXd x0 = y0;
  analysis::Advance adv = [&](Eigen::VectorXd& x, double, double T, bool) {
    Eigen::Vector3d y = x;
    rk4(y, T, 0.002, lorenz);
    x = y;
    return true;
  };
  analysis::LyapunovOptions o;
  o.interval = 0.5;
  const auto r = analysis::largest_lyapunov(adv, x0, 0, 1000, o);
  ASSERT_TRUE(r.complete) << r.reason;
  EXPECT_NEAR(r.exponent, 0.906, 0.04);
  EXPECT_EQ(r.intervals, 1800u);
}

TEST(MapLyapunov, DampedOscillatorExponentIsMinusZetaOmega) {
  // x'' + 2 zeta omega x' + omega^2 x = 0: both exponents are -zeta omega (underdamped).
  const double zeta = 0.05, omega = 3;
  auto f = [&](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(x(1), -2 * zeta * omega * x(1) - omega * omega * x(0));
  };
  analysis::Advance adv = [&](Eigen::VectorXd& x, double, double T, bool) {
    Eigen::Vector2d y = x;
    rk4(y, T, 0.001, f);
    x = y;
    return true;
  };
  Eigen::VectorXd x0(2);
  x0 << 1, 0;
  const auto r = analysis::largest_lyapunov(adv, x0, 0, 100, {});
  EXPECT_NEAR(r.exponent, -zeta * omega, 0.01);
}

TEST(MapLyapunov, DivergenceStopsTheEstimateAndBadOptionsAreRefused) {
  analysis::Advance adv = [](Eigen::VectorXd& x, double t, double, bool) {
    x *= 2;
    return t < 3;
  };
  const auto r = analysis::largest_lyapunov(adv, Eigen::VectorXd::Ones(2), 0, 10, {});
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.reason.find("could not be advanced"), std::string::npos) << r.reason;
  analysis::LyapunovOptions o;
  o.interval = 0;
  EXPECT_THROW(analysis::largest_lyapunov(adv, Eigen::VectorXd::Ones(2), 0, 10, o), Error);
}

// The 2-D pinned panel of Dowell's map: piston theory, mu/M = 0.01, nu = 0.3, immovable
// edges, 6 modes (examples/map-classic.inp with a shorter window where the test allows).
const char* kPanel = R"(Aerodynamic model = 'piston'
Boundary constraints = 'pinned'
Aspect ratio = 0
Mach number = 2
Lambda = 500
Density ratio = 0.02
Poisson ratio = 0.3
Number of modes = 6
Nonlinear = .true.
Zero edge displacement = .true.
Initial displ. (1) = 0.01
Delta tau = 0.0005
Max tau = 60
Analyse sol. at point = 3
Skip until tau = 20
Output to file = .false.
)";

study::MapSpec spec(const std::vector<std::string>& axes, const std::vector<std::string>& sets = {},
                    const std::string& raw = kPanel) {
  study::MapSpec s;
  s.case_file = "panel.inp";
  s.raw = raw;
  s.load.sets = sets;
  s.axes = study::parse_axes(axes);
  return s;
}

TEST(MapPlan, KeysAreStableAndSensitiveToTheCase) {
  Log log("test", false);
  const auto a = study::plan(spec({"Pre-stress Rx=-20,0", "Lambda=100:300:100"}), log);
  const auto b = study::plan(spec({"Pre-stress Rx=-20,0", "Lambda=100:300:100"}), log);
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].key.size(), 16u);
    EXPECT_EQ(a[i].key.find_first_not_of("0123456789abcdef"), std::string::npos);
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(a[i].key, a[j].key);
  }
  EXPECT_EQ(a[1].label, "Pre-stress Rx=-20;Lambda=200");
  // A changed case (a --set of a result-relevant value) changes every key.
  const auto c =
      study::plan(spec({"Pre-stress Rx=-20,0", "Lambda=100:300:100"}, {"Max tau = 61"}), log);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i].key, c[i].key);
  // Output-only settings do not; a value set to its default is no change either.
  const auto d = study::plan(spec({"Pre-stress Rx=-20,0", "Lambda=100:300:100"},
                                  {"Output folder = 'elsewhere'", "Structural Damping = 0"}),
                             log);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].key, d[i].key);
  // An extended axis keeps the keys of the points it shares with the old grid.
  const auto e = study::plan(spec({"Pre-stress Rx=-20,0,5", "Lambda=100:400:100"}), log);
  ASSERT_EQ(e.size(), 12u);
  EXPECT_EQ(e[0].key, a[0].key);  // (-20, 100)
  EXPECT_EQ(e[2].key, a[2].key);  // (-20, 300)
  EXPECT_EQ(e[4].key, a[3].key);  // (0, 100)
  EXPECT_EQ(e[6].key, a[5].key);  // (0, 300)
  // The axis order does not matter to a point's key (the effective case is the same).
  const auto f = study::plan(spec({"Lambda=100:300:100", "Pre-stress Rx=-20,0"}), log);
  EXPECT_EQ(f[1].key, a[3].key);  // (Lambda 100, Rx 0)
}

TEST(MapPlan, BadPointValueAndStudiesAreRefusedNamingThePoint) {
  Log log("test", false);
  try {
    study::plan(spec({"Mach number=2,0.5"}), log);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    const std::string w = e.what();
    EXPECT_NE(w.find("point 1 (Mach number=0.5)"), std::string::npos) << w;
    EXPECT_NE(w.find("Mach number"), std::string::npos) << w;
  }
  try {
    study::plan(spec({"Lambda=100,200"}, {"Iteration status = .true."}), log);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Iteration status"), std::string::npos) << e.what();
  }
  try {
    study::plan(
        spec({"Lambda=100,200"}, {"Automatic adjustment = .true.", "Analyse solution = .true."}),
        log);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Automatic adjustment"), std::string::npos) << e.what();
  }
}

TEST(MapRun, NegativeThreadCountIsRefusedBeforeAnyPoint) {
  // A negative count once meant "all cores", silently; the CLI refuses it too (-j).
  Log log("test", false);
  const auto p = study::load_point(spec({"Poisson ratio=0.3"}), 0, log);
  int done = 0;
  try {
    study::run_points({&p}, {}, -1, log,
                      [&](const study::MapPoint&, const study::PointResult&) { ++done; });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(e.subject(), "threads") << e.what();
  }
  EXPECT_EQ(done, 0);
}

study::PointResult compute(const std::vector<std::string>& sets, bool lyapunov = true) {
  Log log("test", false);
  // The axis is a no-op (nu is 0.3 already): the point is the case with `sets`.
  const auto s = spec({"Poisson ratio=0.3"}, sets);
  const auto p = study::load_point(s, 0, log);
  study::PointOptions o;
  o.lyapunov = lyapunov;
  return study::compute_point(p, o, log);
}

TEST(MapPoint, FlatBelowTheBoundaryWithNegativeExponent) {
  const auto r = compute({});  // lambda/M = 250, unstressed: below the onset (~ 512/2)
  EXPECT_EQ(r.motion, analysis::Motion::Flat) << r.motion_reason;
  EXPECT_EQ(r.status, "completed");
  EXPECT_LT(std::abs(r.static_deflection), 1e-6);
  EXPECT_LT(r.lyapunov, -0.1) << r.lyapunov_reason;
}

TEST(MapPoint, BuckledAtTheOneModeClosedForm) {
  // Without flow the buckle of a pinned 2-D panel with immovable edges is exactly one sine:
  // pi^4 A + (Rx + 3 (1 - nu^2) pi^2 A^2) pi^2 A = 0, A^2 = -(pi^2 + Rx) / (3 (1 - nu^2) pi^2);
  // Rx = -2.5 pi^2: A = 0.7412, w/h(3/4) = A sin(3 pi/4) = 0.5241. Structural damping makes it
  // settle within the window (it does not change the static state).
  const auto r = compute({"Lambda = 0", "Pre-stress Rx = -24.674011002723397",
                          "Structural Damping = 1", "Max tau = 40"});
  EXPECT_EQ(r.motion, analysis::Motion::Buckled) << r.motion_reason;
  const double A = std::sqrt(1.5 / (3 * (1 - 0.09)));
  EXPECT_NEAR(r.static_deflection, A * std::sin(0.75 * kPi), 2e-4);  // positive: the side of
                                                                     // the initial deflection
  EXPECT_LT(r.lyapunov, -0.05);
}

TEST(MapPoint, LimitCycleWithExponentNearZero) {
  // lambda/M = 500: the validated LCO (max |w/h|(3/4) = 0.7565 with 8 modes, dtau 1e-4).
  const auto r = compute({"Lambda = 1000"});
  EXPECT_EQ(r.motion, analysis::Motion::Lco) << r.motion_reason;
  EXPECT_EQ(r.peaks_per_period, 1);
  EXPECT_NEAR(r.amplitude, 0.7565, 0.01);
  EXPECT_NEAR(r.max_deflection, r.amplitude, 1e-3);
  // The exponent of a stable limit cycle is 0 (the neutral direction along the orbit): within
  // 0.05 per unit tau over a 40-tau window (the flat point's is about -0.25).
  EXPECT_LT(std::abs(r.lyapunov), 0.05);
}

TEST(MapPoint, ChaoticBuckledPlateHasPositiveExponentAndZeroOneK) {
  // Dowell's chaotic regime of the buckled plate: Rx = -4 pi^2, lambda/M = 120. Chaotic with
  // 6, 8 and 10 modes and Delta tau = 5e-4 and 2.5e-4 alike (exponent 2.0 +- 0.3, K > 0.99;
  // docs/maps.md); lambda/M = 150 is not as robust (quasi-periodic with 6 modes at 2.5e-4).
  const auto r = compute({"Lambda = 240", "Pre-stress Rx = -39.47841760435743", "Max tau = 150",
                          "Skip until tau = 50"});
  EXPECT_EQ(r.motion, analysis::Motion::Chaotic) << r.motion_reason;
  EXPECT_GT(r.chaos_k, 0.9);
  EXPECT_GT(r.lyapunov, 1.0);
}

TEST(MapPoint, DivergedRunIsAResult) {
  const auto r = compute({"Lambda = 1200", "Nonlinear = .false.", "Max tau = 30"});
  EXPECT_EQ(r.motion, analysis::Motion::Diverged);
  EXPECT_EQ(r.status, "diverged");
  EXPECT_TRUE(std::isnan(r.lyapunov));
}

TEST(MapFiles, PointFileRoundTripAndMapLayout) {
  test::TempDir tmp;
  Log log("test", false);
  const auto s = spec({"Pre-stress Rx=-20,0", "Lambda=1000"});
  const auto points = study::plan(s, log);
  std::vector<study::PointResult> results;
  for (const auto& p : points) {
    study::PointResult r = study::compute_point(p, {}, log);
    r.axis_identifiers = {"Pre-stress Rx", "Lambda"};
    const std::string path = tmp / (p.key + ".h5");
    io::write_point_file(path, r, "test", 0, nullptr);
    const study::PointResult back = io::read_point_file(path);
    EXPECT_EQ(back.key, p.key);
    EXPECT_EQ(back.case_text, p.case_text);
    EXPECT_EQ(back.motion, r.motion);
    EXPECT_EQ(back.axis_values, r.axis_values);
    EXPECT_EQ(back.axis_identifiers, r.axis_identifiers);
    EXPECT_DOUBLE_EQ(back.max_deflection, r.max_deflection);
    EXPECT_EQ(std::isnan(back.lyapunov), std::isnan(r.lyapunov));
    results.push_back(back);
  }
  const std::string map = tmp / "map.h5";
  io::write_map_file(map, study::map_axes(s.axes), results, {s.case_file, s.raw, s.load.sets},
                     "test", 0, nullptr);
  io::File f = io::File::open_read(map);
  EXPECT_EQ(f.string_attr("taifun_file_kind"), "map");
  const io::Dataset m = f.open_dataset("motion");
  EXPECT_EQ(m.dims(), (io::Dims{2, 1}));
  EXPECT_EQ(m.string_attr("flag_meanings"), study::kMotionMeanings);
  const auto codes = m.read_ints();
  EXPECT_EQ(codes[0], study::motion_code(results[0].motion));
  EXPECT_EQ(codes[1], study::motion_code(analysis::Motion::Lco));
  EXPECT_EQ(f.open_dataset("pre_stress_rx").read_doubles(), (std::vector<double>{-20, 0}));
  EXPECT_EQ(f.open_dataset("lambda").string_attr("long_name"), "Lambda");
  // A file that is not a point file is refused (Input), not taken for a point.
  EXPECT_THROW(io::read_point_file(map), Error);
}

TEST(MapFiles, MotionCodesRoundTrip) {
  for (int k = 0; k < 7; ++k) EXPECT_EQ(study::motion_code(study::motion_from_code(k)), k);
  EXPECT_THROW(study::motion_from_code(7), Error);
  EXPECT_EQ(analysis::to_string(study::motion_from_code(3)), "quasi-periodic");
}

}  // namespace
