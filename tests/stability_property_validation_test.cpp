// The randomized property test of the certified onset, the whole sample (label validation):
// 2000 cases drawn from a fixed seed (tests/stability_property.hpp), each found without failure
// (no exit 6) and confirmed by a second route written independently of the certified code; and
// for 20 of them (flutter, aerodynamic damping, a few modes) the sign of the time-marched growth
// at 0.98 and 1.02 lambda_crit (integrate::integrate, the exponential integrator, the run's own
// aerodynamic models: piston theory, or the potential flow's memory convolution).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "stability_property.hpp"

namespace {

using namespace taifun;
using test::PropertyAero;
using test::PropertyCase;

constexpr int kCases = 2000;
constexpr std::uint64_t kSeed = 20261222;

// The growth rate of the energy norm over the last 60 % of a linear run of the case at lambda,
// from a small initial velocity of every mode.
double marched_growth(const PropertyCase& pc, double lambda, double tau_end) {
  const input::Configuration c =
      input::configure(input::ParameterSet::parse(pc.text(), "property.inp"));
  structure::PlateSpec ps = c.plate;
  ps.nonlinear = false;
  ps.pressure = 0;
  const structure::PlateModel plate(ps);
  const aero::FlowState f{c.aero.flow.mach, lambda, c.aero.flow.mu};
  const double w = stability::natural_frequencies(plate).maxCoeff();
  // 0.2 / omega_n per step; for potential flow also ds = dtau sqrt(lambda/mu) <= 0.01 (the
  // admittance table's step: one per time step; docs/potential-flow.md measured ds = 0.01).
  double dtau = std::min(2e-3, 0.2 / w);
  if (pc.aero == PropertyAero::Potential) dtau = std::min(dtau, 0.01 / std::sqrt(lambda / c.aero.flow.mu));
  std::unique_ptr<aero::AeroModel> a;
  if (pc.aero == PropertyAero::Potential) {
    aero::AdmittanceSpec s = input::admittance_spec(c);
    s.ds = aero::aerodynamic_step(dtau, f);
    s.nsteps = 0;
    auto table = std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(s));
    aero::PotentialFlowOptions po;
    po.dtau = dtau;
    a = aero::make_potential(table, po);
  } else {
    a = aero::make_piston(plate, c.aero.piston);
  }
  integrate::IntegratorOptions o;
  o.dtau = dtau;
  o.max_tau = tau_end;
  o.method = integrate::Method::Exponential;
  o.divergence_bound = 1e6;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(plate.size()), v0 = Eigen::VectorXd::Constant(plate.size(), 1e-4);
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  integrate::integrate(plate, *a, f, o, q0, v0,
                       [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
                         if (t > 0.4 * tau_end) {
                           const double e =
                               std::log(q.dot(plate.stiffness() * q) + v.dot(plate.mass() * v));
                           n += 1, sx += t, sy += e, sxx += t * t, sxy += t * e;
                         }
                         return true;
                       });
  return 0.5 * (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Every case of the sample, each checked (test::check_property) on two threads; prints the
// tally (kinds, confirmations, the potential-flow mode counts and their cost).
void check_sample(const std::vector<PropertyCase>& all, int min_potential_flutter) {
  std::vector<test::PropertyOutcome> out(all.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < all.size();) {
      const auto t0 = std::chrono::steady_clock::now();
      out[i] = test::check_property(all[i]);
      out[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  };
  std::thread t1(work), t2(work);
  t1.join();
  t2.join();
  std::map<std::string, int> kinds;
  std::map<double, int> deltas;
  std::map<std::string, std::pair<int, double>> cost;
  std::map<int, int> potential_nx, potential_ny;  // the mode counts drawn for potential flow
  std::map<int, int> potential_n;                 // nx ny in bins of 8
  std::map<int, double> potential_seconds;        // their time (with the second route)
  std::size_t slowest = 0;
  int failed = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i].aero == PropertyAero::Potential) {
      potential_nx[all[i].nx] += 1;
      potential_ny[all[i].ny] += 1;
      potential_n[(all[i].nx * all[i].ny - 1) / 8 * 8 + 1] += 1;
      potential_seconds[(all[i].nx * all[i].ny - 1) / 8 * 8 + 1] += out[i].seconds;
      if (all[slowest].aero != PropertyAero::Potential || out[i].seconds > out[slowest].seconds)
        slowest = i;
    }
    EXPECT_TRUE(out[i].ok) << out[i].message;
    failed += out[i].ok ? 0 : 1;
    const auto& b = out[i].point;
    const std::string form = all[i].aero == PropertyAero::Potential ? "potential" : "piston";
    kinds[form + " " + (b.found ? stability::to_string(b.kind) : "not found")] += 1;
    cost[form].first += 1;
    if (out[i].delta > 0) deltas[out[i].delta] += 1;
    cost[form].second += out[i].seconds;
  }
  std::printf("[ property ] %zu cases, %d not confirmed\n", all.size(), failed);
  for (const auto& [k, n] : kinds) std::printf("[ property ]   %-32s %d\n", k.c_str(), n);
  for (const auto& [d, n] : deltas)
    std::printf("[ property ]   confirmed at (1 -+ %g) lambda_crit: %d\n", d, n);
  std::printf("[ property ]   potential flow, streamwise modes:");
  for (const auto& [m, n] : potential_nx) std::printf(" %d: %d", m, n);
  std::printf("\n[ property ]   potential flow, spanwise modes:");
  for (const auto& [m, n] : potential_ny) std::printf(" %d: %d", m, n);
  std::printf("\n[ property ]   potential flow, modes in all:");
  for (const auto& [m, n] : potential_n)
    std::printf(" %d-%d: %d (%.1f s)", m, m + 7, n, potential_seconds[m]);
  std::printf("\n[ property ]   slowest potential flow case %.1f s: %s\n", out[slowest].seconds,
              all[slowest].name().c_str());
  for (const auto& [k, c] : cost)
    std::printf("[ property ]   %s: %d cases, %.3f s each on average (with the second route)\n",
                k.c_str(), c.first, c.second / c.first);
  EXPECT_GE(kinds["potential flutter"], min_potential_flutter);
}

}  // namespace

// CI's sample: 2000 cases, 1400 of piston theory over 4-16 x 1-4 modes, 600 of potential flow
// with at most 8 x 2 modes.
TEST(StabilityPropertyValidation, EveryCaseFoundAndConfirmedBySecondRoute) {
  check_sample(test::property_cases(kCases, kSeed), 300);
}

// CI's share of the whole range: the potential-flow cases of the same sample drawn over 4-16 x
// 1-4 modes (below) with at most 24 modes in all (386 of its 600: every streamwise count 4-16,
// every spanwise count 1-4), about 100 s of CPU.
TEST(StabilityPropertyValidation, PotentialFlowOverTheWholeModeRangeUpTo24Modes) {
  std::vector<PropertyCase> share;
  for (const PropertyCase& c : test::property_cases(kCases, kSeed, test::PotentialModes::Full))
    if (c.aero == PropertyAero::Potential && c.nx * c.ny <= 24) share.push_back(c);
  EXPECT_EQ(share.size(), 386u);
  check_sample(share, 300);
}

// The same 2000 cases with the potential-flow ones drawn over the whole 4-16 x 1-4 range (up to
// 64 modes): opt-in (--gtest_also_run_disabled_tests), for a change of the certified search or
// the transform; more than 16 min of CPU (docs/boundary-method.md, Validation).
TEST(StabilityPropertyValidation, DISABLED_EveryCaseOfTheWholeSample) {
  check_sample(test::property_cases(kCases, kSeed, test::PotentialModes::Full), 300);
}

// The sign of the time-marched growth just below and just above the onset, 20 cases of the
// sample with aerodynamic damping (mu >= 0.01) and at most 8 modes: 14 piston, 6 potential.
TEST(StabilityPropertyValidation, TimeMarchedGrowthChangesSignAtTheOnset) {
  const std::vector<PropertyCase> all = test::property_cases(kCases, kSeed);
  int piston = 0, potential = 0;
  for (const PropertyCase& pc : all) {
    const bool pot = pc.aero == PropertyAero::Potential;
    if (pc.mu < 0.01 || pc.nx * pc.ny > 8 || (pot ? potential >= 6 : piston >= 14)) continue;
    if (pot && pc.mach < 1.2) continue;
    const test::PropertyOutcome r = test::check_property(pc);
    ASSERT_TRUE(r.ok) << r.message;
    const auto& b = r.point;
    if (!b.found || b.kind != stability::InstabilityKind::Flutter || !(b.lambda_crit > 0) ||
        b.lambda_crit > 5000)
      continue;
    // Long enough for the growth of the critical root (about 2 % of lambda_crit times its
    // rate) to dominate: at least 40 of its periods.
    // A critical root that grows or decays slowly needs longer: 4 and 16 times as long when the
    // signs are not yet clear (the other modes' transients still dominate the energy).
    double tau = std::max(8.0, 40.0 * 2.0 * std::numbers::pi / std::max(b.frequency, 1.0));
    double below = 0, above = 0;
    for (int k = 0; k < 3; ++k, tau *= 4) {
      below = marched_growth(pc, 0.98 * b.lambda_crit, tau);
      above = marched_growth(pc, 1.02 * b.lambda_crit, tau);
      if (below < 0 && above > 0) break;
    }
    std::printf("[ marching ] %s: lambda_crit %.6g, growth at 0.98: %.3e, at 1.02: %.3e (tau %g)\n",
                pc.name().c_str(), b.lambda_crit, below, above, tau);
    EXPECT_LT(below, 0.0) << pc.name();
    EXPECT_GT(above, 0.0) << pc.name();
    (pot ? potential : piston) += 1;
    if (piston + potential == 20) break;
  }
  EXPECT_EQ(piston + potential, 20);
}
