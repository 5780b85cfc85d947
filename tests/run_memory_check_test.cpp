// The memory check of potential-flow runs (run/memory_check.hpp) and the convergence checks of
// the motion (analysis/modal_content.hpp), on the two reproductions of a misleading step:
//  * the aluminium skin panel (0.5 x 0.25 m x 2 mm, clamped, 10 km) at M = 2 and 1.2 lambda_crit:
//    Delta tau = 5e-4 (ds = 0.15, 13 memory states) replaced the limit cycle by a growing
//    oscillation of mode 8, 1e-3 diverged;
//  * a 2-D pinned panel with mu = 1e-8 (ds = 100 against s_max = 3 at the default step).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "h5/hdf5.hpp"
#include "input/config.hpp"
#include "run/case_run.hpp"
#include "run/memory_check.hpp"
#include "test_util.hpp"

using namespace taifun;

namespace {

// lambda = 1.2 x 2806.3 (p-method at M = 2), mu = rho a / (rho_m h) of the panel at 10 km.
const std::string kSkinPanel =
    "Mach number = 2\nAspect ratio = 2\nLambda = 3367.6\nDensity ratio = 0.038288\n"
    "Number of modes = 8\nPoisson ratio = 0.33\nBoundary constraints = 'clamped'\n"
    "Aerodynamic model = 'potential'\nInitial velocity (1) = 0.01\nOutput to file = .false.\n";

const std::string kLightFluid =
    "Mach number = 1.5\nAspect ratio = 0\nLambda = 100\nDensity ratio = 1e-8\n"
    "Number of modes = 12\nBoundary constraints = 'pinned'\nAerodynamic model = 'potential'\n"
    "Initial velocity (1) = 0.01\nOutput to file = .false.\n";

input::Configuration case_of(const std::string& text, const std::string& more = "") {
  return input::configure(input::ParameterSet::parse(text + more, "case.inp"));
}

integrate::MemoryCheck check(const input::Configuration& c) {
  const structure::PlateModel p(c.plate);
  const aero::FlowState f = c.aero.flow;
  const aero::AdmittanceSpec s = input::admittance_spec(c);
  return integrate::check_memory(p, s, f, c.integrator.dtau, integrate::samples_from_kernels(s, s.ds));
}

double step_of(const input::Configuration& c) {
  const structure::PlateModel p(c.plate);
  return integrate::memory_step(p, input::admittance_spec(c), c.aero.flow);
}

struct Marched {
  integrate::CaseRunResult r;
  double lco = 0;  // max |w/h| at xi = 3/4 over the last half of the run
};

Marched run(const std::string& text, const test::TempDir& dir, const std::string& tag,
        bool memory_check = true) {
  const input::ParameterSet p = input::ParameterSet::parse(text, "case.inp");
  const input::Configuration c = input::configure(p);
  Log log("test", false);
  integrate::CaseRunOptions o;
  o.output = dir / (tag + ".h5");
  o.progress = false;
  o.verbose = false;
  o.cache.dir = dir / "cache";
  o.memory_check = memory_check;
  Marched out;
  out.r = integrate::run_case(c, input::Provenance{p, text}, log, o);
  io::File f = io::File::open_read(out.r.output_path);
  const std::vector<double> t = f.open_dataset("time").read_doubles();
  const Eigen::MatrixXd w = f.open_dataset("w").read_matrix();
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    if (t[static_cast<std::size_t>(i)] > 0.5 * t.back())
      out.lco = std::max(out.lco, std::abs(w(i, w.cols() - 1)));
  return out;
}

}  // namespace

TEST(MemoryCheck, RefusesTheCoarseStepsOfTheSkinPanel) {
  for (const char* dtau : {"1e-3", "5e-4"}) {
    const integrate::MemoryCheck c = check(case_of(kSkinPanel, std::string("Delta tau = ") + dtau));
    EXPECT_FALSE(c.acceptable()) << dtau << ": " << c.describe();
    EXPECT_TRUE(c.destabilising) << c.describe();
  }
  // 5e-4: it is mode 8, the one that took over the run (13 memory states).
  const integrate::MemoryCheck c5 = check(case_of(kSkinPanel, "Delta tau = 5e-4"));
  EXPECT_EQ(c5.modes.at(static_cast<std::size_t>(c5.destabilised)).mode, 8);
  EXPECT_EQ(c5.states, 13);
  const integrate::MemoryCheck c2 = check(case_of(kSkinPanel, "Delta tau = 2e-4"));
  EXPECT_TRUE(c2.acceptable()) << c2.describe();
  EXPECT_LT(c2.worst_ratio, 1e-4);
}

TEST(MemoryCheck, RefusesAMemoryStepLongerThanTheMemory) {
  const integrate::MemoryCheck c = check(case_of(kLightFluid));  // default Delta tau = 1e-3
  EXPECT_NEAR(c.ds, 100.0, 1e-9);
  EXPECT_EQ(c.states, 0);
  EXPECT_FALSE(c.acceptable()) << c.describe();
  // The step that does resolves the memory (s_max = 3) with tens of states.
  const double dtau = step_of(case_of(kLightFluid));
  const double ds = dtau * std::sqrt(100.0 / 1e-8);
  EXPECT_GT(3.0 / ds, 20.0) << "dtau " << dtau;
  EXPECT_TRUE(check(case_of(kLightFluid, fmt::format("Delta tau = {}", dtau))).accurate(
      integrate::kMemoryAutoError));
}

// The step the refusal names is right: the limit cycle at it equals the one at half of it to
// 1 %, and the run is refused (Input error naming Delta tau) at the coarse step.
TEST(MemoryCheck, TheSuggestedStepGivesTheConvergedLimitCycle) {
  test::TempDir dir;
  const std::string base = kSkinPanel + "Max tau = 4\n";
  try {
    run(base + "Delta tau = 5e-4\n", dir, "coarse");
    ADD_FAILURE() << "Delta tau = 5e-4 was not refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(e.subject(), "Delta tau");
    EXPECT_NE(e.reason().find("use Delta tau <= "), std::string::npos) << e.what();
  }
  const double dtau = step_of(case_of(base));
  const Marched a = run(base + fmt::format("Delta tau = {}\n", dtau), dir, "suggested");
  const Marched b = run(base + fmt::format("Delta tau = {}\n", dtau / 2), dir, "half");
  std::printf("[ memory   ] skin panel LCO |w/h|(3/4) at the suggested dtau %.4g: %.5f, at half: %.5f\n",
              dtau, a.lco, b.lco);
  EXPECT_TRUE(test::near_rel(a.lco, b.lco, 0.01));
  EXPECT_GT(a.lco, 0.5);  // a limit cycle, not the decayed start
  EXPECT_FALSE(a.r.content.spurious);
  EXPECT_FALSE(a.r.content.truncation);
}

// Run anyway (--no-memory-check), Delta tau = 5e-4 ends in the spurious oscillation of the
// highest modes, which the convergence check flags; the converged step shows none.
TEST(MemoryCheck, FlagsTheSpuriousHighFrequencyComponent) {
  test::TempDir dir;
  const std::string base = kSkinPanel + "Max tau = 10\n";
  const Marched coarse = run(base + "Delta tau = 5e-4\n", dir, "coarse", false);
  EXPECT_TRUE(coarse.r.content.spurious);
  EXPECT_GT(coarse.r.content.high_share_end, 0.5);
  EXPECT_TRUE(std::any_of(coarse.r.warnings.begin(), coarse.r.warnings.end(), [](const auto& w) {
    return w.find("spurious high-frequency component") != std::string::npos;
  }));
  const Marched fine = run(base + "Delta tau = 2e-4\n", dir, "fine");
  EXPECT_FALSE(fine.r.content.spurious);
  EXPECT_LT(fine.r.content.high_share_max, analysis::kHighShareWarn);
  EXPECT_LT(fine.r.content.max_deflection, analysis::kDeflectionBound);
}

// Exit 3 is physical divergence only. The 2-D pinned piston limit cycle of the validation
// (lambda/M = 500, mu/M = 0.01, 8 modes, immovable edges) is converged at Delta tau = 1.6e-3 and
// breaks down at 3.2e-3 (omega_8 dtau = 2: the explicit membrane force's step): a panel with
// membrane stiffening cannot grow without bound, so that is numerical; the same panel without
// membrane forces above its flutter onset diverges physically.
TEST(MemoryCheck, DivergenceIsPhysicalOnlyWhenTheModelCanDiverge) {
  test::TempDir dir;
  const std::string lco =
      "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Mach number = 2\nLambda = 1000\nDensity ratio = 0.02\nPoisson ratio = 0.3\n"
      "Number of modes = 8\nZero edge displacement = .true.\nMax tau = 20\n"
      "Initial velocity (1) = 0.01\nOutput to file = .false.\n";
  const Marched ok = run(lco + "Delta tau = 1.6e-3\n", dir, "ok");
  EXPECT_EQ(ok.r.summary.status, integrate::Status::Completed);
  EXPECT_TRUE(test::near_rel(ok.lco, 0.756485, 1e-6)) << "the validated limit cycle";
  const Marched broken = run(lco + "Delta tau = 3.2e-3\n", dir, "broken");
  EXPECT_EQ(broken.r.summary.status, integrate::Status::Diverged);
  EXPECT_TRUE(broken.r.numerical_divergence) << broken.r.divergence_reason;
  EXPECT_NE(broken.r.divergence_reason.find("membrane stiffening"), std::string::npos);
  const Marched linear = run(lco + "Delta tau = 1e-3\nNonlinear = .false.\nMax tau = 30\n", dir, "linear");
  EXPECT_EQ(linear.r.summary.status, integrate::Status::Diverged);
  EXPECT_FALSE(linear.r.numerical_divergence) << linear.r.divergence_reason;
}
