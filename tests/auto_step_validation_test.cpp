// Delta tau = 'auto' (run/auto_step.hpp) against the validation tests' own tolerances, on every
// validation case: each case marched at the step auto_time_step chooses for it.
//  * the growth rates of potential flow against the p-method roots (README: 5e-4 absolute;
//    PotentialMarching.GrowthRatesMatchLaplaceDomainRoots),
//  * table 5.4's onsets confirmed by time marching 3 % below (decays) and above (grows),
//  * the 2-D pinned piston limit cycle, |w/h|(0.75) = 0.756485 (SciPy, README: 1e-6),
//  * appendix D's critical-value search within 1 % of the p-method,
//  * appendix C's envelope peak within 0.5 % of Adams-Bashforth at dtau = 2.5e-4,
//  * the skin panel's limit cycle (tests/run_memory_check_test.cpp) within 1 % of half the step.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/log.hpp"
#include "h5/hdf5.hpp"
#include "run/case_run.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "potential_growth.hpp"
#include "run/auto_step.hpp"
#include "run/simulation.hpp"
#include "stability/boundary.hpp"
#include "stability/potential.hpp"
#include "study/study.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

using namespace taifun;

namespace {

input::Configuration case_of(const std::string& text) {
  return input::configure(input::ParameterSet::parse(text, "case.inp"));
}

std::string pinned_potential(double mach, double r, double lambda) {
  return fmt::format(
      "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = {}\n"
      "Mach number = {}\nLambda = {}\nDensity ratio = 0.1\nNumber of modes = 4\n"
      "Nonlinear = .false.\n",
      r, mach, lambda);
}

double auto_dtau(const input::Configuration& c) {
  const integrate::AutoStep s = integrate::auto_time_step(c);
  std::printf("[ auto     ] %s\n", s.describe().c_str());
  return s.dtau;
}

double max_root(const structure::PlateModel& p, double mach, double lambda) {
  const aero::AdmittanceKernels k(test::kernel_spec(mach, p.spec().aspect_ratio, p.size(), 0.01));
  double g = -1e300;
  for (const auto& z : stability::potential_roots(p, k, lambda, 0.1)) g = std::max(g, z.real());
  return g;
}

double lead_omega(const structure::PlateModel& p, double mach, double lambda) {
  const aero::AdmittanceKernels k(test::kernel_spec(mach, p.spec().aspect_ratio, p.size(), 0.01));
  double g = -1e300, w = 0;
  for (const auto& z : stability::potential_roots(p, k, lambda, 0.1))
    if (z.real() > g) g = z.real(), w = std::abs(z.imag());
  return w;
}

}  // namespace

TEST(AutoStepValidation, GrowthRatesWithinTheReadmeTolerance) {
  struct Case {
    double mach, r, lambda, T;
  };
  for (const Case c : {Case{1.6, 0.0, 440.0, 6.0}, Case{1.2, 0.0, 30.0, 20.0},
                       Case{1.2, 0.0, 15.0, 30.0}, Case{1.8, 1.0, 760.0, 5.0}}) {
    const double dtau = auto_dtau(case_of(pinned_potential(c.mach, c.r, c.lambda)));
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    const double expected = max_root(p, c.mach, c.lambda);
    const double actual =
        test::marched_growth(p, c.mach, c.lambda, 0.1, lead_omega(p, c.mach, c.lambda), dtau, c.T);
    std::printf("[ auto     ] M=%g a/b=%g lambda=%g dtau %.4g: growth %.6f, p-method %.6f (%.1e)\n",
                c.mach, c.r, c.lambda, dtau, actual, expected, actual - expected);
    EXPECT_NEAR(actual, expected, 5e-4) << "M = " << c.mach << " a/b = " << c.r;
  }
}

TEST(AutoStepValidation, Table54OnsetsConfirmed) {
  struct Case {
    double mach, r, lambda_crit;  // the p-method onsets of PotentialMarching.FlutterBoundariesOfTable54
  };
  for (const Case c : {Case{1.6, 0.0, 424.963}, Case{1.8, 0.0, 512.084}, Case{1.6, 1.0, 607.059},
                       Case{1.8, 1.0, 739.104}}) {
    const structure::PlateModel p = test::pinned_panel(c.r, 4);
    for (double f : {0.97, 1.03}) {
      const double lambda = f * c.lambda_crit;
      const double dtau = auto_dtau(case_of(pinned_potential(c.mach, c.r, lambda)));
      const double g = test::marched_growth(p, c.mach, lambda, 0.1, lead_omega(p, c.mach, lambda),
                                            dtau, 8.0);
      std::printf("[ auto     ] table 5.4 M=%g a/b=%g %.2f lambda_crit, dtau %.4g: growth %.5f\n",
                  c.mach, c.r, f, dtau, g);
      if (f < 1)
        EXPECT_LT(g, 0.0);
      else
        EXPECT_GT(g, 0.0);
    }
  }
}

namespace {

// A case run through run_case at its auto step: max |w/h| at the last plot point after tau0.
double lco_at_auto(const std::string& text, double tau0, double* dtau_out, double scale = 1) {
  input::ParameterSet p = input::ParameterSet::parse(text, "case.inp");
  const double dtau = scale * auto_dtau(input::configure(p));
  p.apply_override(fmt::format("Delta tau = {}", dtau));
  const input::Configuration c = input::configure(p);
  test::TempDir dir;
  Log log("test", false);
  integrate::CaseRunOptions o;
  o.output = dir / "h.h5";
  o.progress = false;
  o.verbose = false;
  o.cache.dir = dir / "cache";
  const integrate::CaseRunResult r = integrate::run_case(c, input::Provenance{p, text}, log, o);
  EXPECT_EQ(r.summary.status, integrate::Status::Completed) << r.summary.message;
  io::File f = io::File::open_read(r.output_path);
  const std::vector<double> t = f.open_dataset("time").read_doubles();
  const Eigen::MatrixXd w = f.open_dataset("w").read_matrix();
  double m = 0;
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    if (t[static_cast<std::size_t>(i)] > tau0) m = std::max(m, std::abs(w(i, w.cols() - 1)));
  if (dtau_out) *dtau_out = dtau;
  return m;
}

}  // namespace

TEST(AutoStepValidation, PistonLimitCycleWithinTheReadmeTolerance) {
  const std::string text =
      "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
      "Mach number = 2\nLambda = 1000\nDensity ratio = 0.02\nPoisson ratio = 0.3\n"
      "Number of modes = 8\nZero edge displacement = .true.\nMax tau = 20\n"
      "Initial velocity (1) = 0.01\nOutput to file = .false.\n";
  double dtau = 0;
  const double lco = lco_at_auto(text, 15.0, &dtau);
  std::printf("[ auto     ] piston LCO |w/h|(0.75) at dtau %.4g: %.7f (SciPy 0.756485)\n", dtau, lco);
  EXPECT_TRUE(test::near_rel(lco, 0.756485, 1e-6));
}

TEST(AutoStepValidation, SkinPanelLimitCycleConverged) {
  const std::string text =
      "Mach number = 2\nAspect ratio = 2\nLambda = 3367.6\nDensity ratio = 0.038288\n"
      "Number of modes = 8\nPoisson ratio = 0.33\nBoundary constraints = 'clamped'\n"
      "Aerodynamic model = 'potential'\nInitial velocity (1) = 0.01\nOutput to file = .false.\n"
      "Max tau = 4\n";
  double dtau = 0, half = 0;
  const double a = lco_at_auto(text, 2.0, &dtau), b = lco_at_auto(text, 2.0, &half, 0.5);
  std::printf("[ auto     ] skin panel LCO |w/h|(3/4) at dtau %.4g: %.6f, at half: %.6f\n", dtau, a, b);
  EXPECT_TRUE(test::near_rel(a, b, 0.01));
}

TEST(AutoStepValidation, AppendixDSearchWithinOnePercent) {
  const std::string file = test::source_dir() + "/examples/appendix-d.inp";
  input::ParameterSet p = input::ParameterSet::parse_file(file);
  p.apply_override("Analyse solution = .true.");
  p.apply_override("Initial velocity (1) = 0.01");
  p.apply_override("Keep interim solutions = .false.");
  // The search's runs reach its upper end (Upper range value 500): the step of the most
  // demanding run, as every run of the search shares one Delta tau.
  input::ParameterSet upper = p;
  upper.apply_override("Lambda = 500");
  const double dtau = auto_dtau(input::configure_located(upper, file));
  p.apply_override(fmt::format("Delta tau = {}", dtau));
  const input::Configuration c = input::configure_located(p, file);
  test::TempDir dir;
  Log log("test", false);
  study::StudyOptions so;
  so.run.progress = false;
  so.run.cache.dir = dir / "cache";
  const std::vector<stability::BoundaryPoint> b = stability::flutter_boundary(c, {c.aero.flow.mach});
  ASSERT_TRUE(!b.empty() && b.front().found);
  const study::AdjustmentResult r = study::run_adjustment(p, c, "", log, so);
  std::printf("[ auto     ] appendix D at dtau %.4g: lambda_crit %.4f, p-method %.4f (%+.3f %%)\n",
              dtau, r.critical, b.front().lambda_crit, 100 * (r.critical / b.front().lambda_crit - 1));
  ASSERT_EQ(r.status, study::SearchStatus::Converged) << r.message;
  EXPECT_NEAR(r.critical, b.front().lambda_crit, 0.01 * b.front().lambda_crit);
}

TEST(AutoStepValidation, AppendixCPeakWithinHalfAPercent) {
  const std::string file = test::source_dir() + "/examples/appendix-c-dip.inp";
  auto peak_at = [&](integrate::Method method, double dtau, double* chosen) {
    input::Configuration c = input::configure_located(input::ParameterSet::parse_file(file), file);
    c.integrator.method = method;
    integrate::AeroResources res;
    res.trajectory = std::make_shared<const trajectory::Trajectory>(trajectory::read(
        test::source_dir() + "/examples/" + c.trajectory.file, c.trajectory.first_data_line));
    c.integrator.dtau = dtau > 0 ? dtau : integrate::auto_time_step(c, res.trajectory).dtau;
    c.aero.potential.dtau = c.integrator.dtau;
    if (chosen) *chosen = c.integrator.dtau;
    for (const aero::AdmittanceSpec& s : integrate::trajectory_admittance_specs(c, *res.trajectory)) {
      res.mach_nodes.mach.push_back(s.mach);
      res.mach_nodes.tables.push_back(
          std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(s)));
    }
    integrate::Simulation sim = integrate::assemble(c, res);
    const Eigen::RowVectorXd row = sim.shapes.row(2);
    double peak = 0;
    integrate::integrate(
        *sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
        [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
          if (tau >= 10) peak = std::max(peak, std::abs(row.dot(q)));
          return true;
        },
        sim.schedule);
    return peak;
  };
  double dtau = 0;
  const double a = peak_at(integrate::Method::Exponential, 0, &dtau);
  const double ref = peak_at(integrate::Method::AdamsBashforth, 2.5e-4, nullptr);
  std::printf("[ auto     ] appendix C peak at dtau %.4g: %.6e, AB4 at 2.5e-4: %.6e (%.3f %%)\n",
              dtau, a, ref, 100 * std::abs(a / ref - 1));
  EXPECT_LT(std::abs(a / ref - 1), 5e-3);
}
