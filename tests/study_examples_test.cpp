// The thesis's own examples with the default integrator: validation label (tens of
// seconds each).
//  * appendix D as given (only `Analyse solution` and an initial velocity changed): the
//    critical-value search converges, and lambda_crit agrees with the frequency-domain
//    (p-method) value within 1 %;
//  * appendix C (trajectory through the transonic dip): the envelope peak with the exponential
//    default at the file's step equals Adams-Bashforth at a four times smaller step within 0.5 %.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "run/simulation.hpp"
#include "stability/boundary.hpp"
#include "study/study.hpp"
#include "test_util.hpp"
#include "trajectory/trajectory.hpp"

using namespace taifun;

namespace {

// lambda_crit of the same case by the p-method with the exact kernels (lib/stability, what
// taifun-boundary computes; about a second): the frequency-domain reference, computed here.
double pmethod_lambda(const input::Configuration& c) {
  const std::vector<stability::BoundaryPoint> b = stability::flutter_boundary(c, {c.aero.flow.mach});
  EXPECT_TRUE(!b.empty() && b.front().found);
  return b.empty() ? 0.0 : b.front().lambda_crit;
}

}  // namespace

TEST(StudyExamples, AppendixDSearchConvergesToThePMethodBoundary) {
  const std::string file = test::source_dir() + "/examples/appendix-d.inp";
  input::ParameterSet p = input::ParameterSet::parse_file(file);
  p.apply_override("Analyse solution = .true.");
  p.apply_override("Initial velocity (1) = 0.01");
  p.apply_override("Keep interim solutions = .false.");
  const input::Configuration c = input::configure_located(p, file);
  ASSERT_EQ(c.integrator.method, integrate::Method::Exponential);  // the default
  ASSERT_LT(c.integrator.max_tau, c.analysis.options.start_analyse_at_tau);  // the file's Max tau = 0.2: the rule applies
  test::TempDir dir;
  Log log("test", false);
  study::StudyOptions so;
  so.run.progress = false;
  so.run.cache.dir = dir / "cache";
  const double pmethod = pmethod_lambda(c);
  const auto t0 = std::chrono::steady_clock::now();
  const study::AdjustmentResult r = study::run_adjustment(p, c, "", log, so);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "[ appendix ] D: lambda_crit %.4f in [%.4f, %.4f], %zu runs, %.1f s; p-method %.2f "
      "(%+.2f %%)\n",
      r.critical, r.lower, r.upper, r.runs.size(), wall, pmethod, 100 * (r.critical / pmethod - 1));
  ASSERT_EQ(r.status, study::SearchStatus::Converged) << r.message;
  for (const study::Evaluation& e : r.runs) EXPECT_NE(e.status, integrate::Status::Diverged);
  EXPECT_NEAR(r.critical, pmethod, 0.01 * pmethod);
}

namespace {

struct Dip {
  double peak = 0, peak_mach = 0, seconds = 0;
};

// The appendix C run from the shipped input with `method` at `dtau`: the largest |w/h| at
// xi = 0.75 after tau = 10 (the envelope peak in the dip; the first 10 units carry the decaying
// initial excitation).
Dip run_dip(integrate::Method method, double dtau) {
  const std::string file = test::source_dir() + "/examples/appendix-c-dip.inp";
  input::Configuration c = input::configure_located(input::ParameterSet::parse_file(file), file);
  c.integrator.method = method;
  c.integrator.dtau = dtau;
  integrate::AeroResources res;
  res.trajectory = std::make_shared<const trajectory::Trajectory>(trajectory::read(
      test::source_dir() + "/examples/" + c.trajectory.file, c.trajectory.first_data_line));
  for (const aero::AdmittanceSpec& s : integrate::trajectory_admittance_specs(c, *res.trajectory)) {
    res.mach_nodes.mach.push_back(s.mach);
    res.mach_nodes.tables.push_back(
        std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(s)));
  }
  integrate::Simulation sim = integrate::assemble(c, res);
  const Eigen::RowVectorXd row = sim.shapes.row(2);
  Dip d;
  const auto t0 = std::chrono::steady_clock::now();
  integrate::integrate(
      *sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
      [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        const double w = std::abs(row.dot(q));
        if (tau >= 10 && w > d.peak) {
          d.peak = w;
          d.peak_mach = sim.schedule(tau).mach;
        }
        return true;
      },
      sim.schedule);
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

}  // namespace

TEST(StudyExamples, AppendixCPeakWithTheDefaultEqualsAdamsBashforthAtASmallStep) {
  const Dip etd = run_dip(integrate::Method::Exponential, 1e-3);  // the file's step
  const Dip ab = run_dip(integrate::Method::AdamsBashforth, 2.5e-4);
  const Dip ab_same = run_dip(integrate::Method::AdamsBashforth, 1e-3);
  const double rel = std::abs(etd.peak - ab.peak) / ab.peak;
  std::printf(
      "[ appendix ] C peak max|w/h|: exponential dtau 1e-3 %.6e (M %.4f, %.2f s), AB4 dtau "
      "2.5e-4 %.6e (M %.4f, %.2f s), AB4 dtau 1e-3 %.6e (%.2f s): difference %.3f %%\n",
      etd.peak, etd.peak_mach, etd.seconds, ab.peak, ab.peak_mach, ab.seconds, ab_same.peak,
      ab_same.seconds, 100 * rel);
  EXPECT_LT(rel, 5e-3);
  EXPECT_NEAR(etd.peak_mach, ab.peak_mach, 0.011);
}
