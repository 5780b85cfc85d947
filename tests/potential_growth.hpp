#pragma once
// Growth rates of linear potential-flow runs against the p-method (Laplace-domain roots with the
// exact kernels), shared by tests/potential_convolution_test.cpp (unit),
// tests/potential_convolution_validation_test.cpp (validation),
// tests/integrate_exponential_test.cpp and bench/convergence_table.cpp. Without GoogleTest (the
// bench does not link it): a failure is NaN, with the reason on stderr, which every caller's
// comparison then reports.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "panel_util.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"

namespace taifun::test {

inline structure::PlateModel pinned_panel(double r, int n) {
  return structure::PlateModel(panel_spec(modes::Edge::Pinned, r, n, false));
}

inline aero::AdmittanceSpec kernel_spec(double mach, double r, int n, double ds) {
  aero::AdmittanceSpec a;
  a.mach = mach;
  a.aspect_ratio = r;
  a.modes_x = n;
  a.ds = ds;
  return a;
}

struct PMethod {
  double lambda_crit = 0;  // flutter onset
  double lambda = 0;       // 1.05 lambda_crit
  double growth = 0;       // largest real part of the roots at lambda
  double omega = 0;        // its frequency
};

// p-method onset (relative tolerance 1e-6) from `start`, and the leading root at 1.05 of it.
inline PMethod pmethod(const structure::PlateModel& p, double mach, double mu, double start) {
  const aero::AdmittanceKernels k(kernel_spec(mach, p.spec().aspect_ratio, p.size(), 0.01));
  stability::OnsetOptions oo;
  oo.start = start;
  oo.step = 0.04 * start;
  oo.limit = 1e4;
  oo.rel_tolerance = 1e-6;
  const auto crit = stability::potential_flutter_onset(p, k, mu, oo);
  PMethod r;
  if (!crit.found) {
    std::fprintf(stderr, "pmethod: no onset found above %g\n", start);
    r.lambda_crit = r.lambda = r.growth = r.omega = std::nan("");
    return r;
  }
  r.lambda_crit = crit.value;
  r.lambda = 1.05 * crit.value;
  r.growth = -1e300;
  for (const auto& z : stability::potential_roots(p, k, r.lambda, mu))
    if (z.real() > r.growth) r.growth = z.real(), r.omega = std::abs(z.imag());
  return r;
}

// Growth rate of a linear run (initial velocity 1e-4 in mode 1) from the energy averaged over one
// period P = pi/omega of its oscillation in two windows a whole number of periods apart (exact
// for one growing mode; a least-squares slope of ln E is biased by the oscillation of E).
inline double marched_growth(const structure::PlateModel& p, double mach, double lambda, double mu,
                             double omega, double dtau, double T,
                             const aero::PotentialFlowOptions& base = {},
                             integrate::Method method = integrate::Method::Exponential) {
  const aero::FlowState f{mach, lambda, mu};
  auto table = std::make_shared<const aero::AdmittanceTable>(aero::compute_admittance(
      kernel_spec(mach, p.spec().aspect_ratio, p.size(), aero::aerodynamic_step(dtau, f))));
  aero::PotentialFlowOptions po = base;
  po.dtau = dtau;
  auto a = aero::make_potential(table, po);
  integrate::IntegratorOptions o;
  o.method = method;
  o.order = 4;
  o.dtau = dtau;
  o.max_tau = T;
  o.divergence_bound = 1e6;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  v0(0) = 1e-4;
  std::vector<double> energy;
  const auto s = integrate::integrate(
      p, *a, f, o, q0, v0,
      [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
        energy.push_back(q.dot(p.stiffness() * q) + v.dot(p.mass() * v));
        return true;
      });
  if (s.status != integrate::Status::Completed) {
    std::fprintf(stderr, "marched_growth: M = %g, lambda = %g, dtau = %g: %s\n", mach, lambda, dtau,
                 s.message.c_str());
    return std::nan("");
  }
  const double P = std::numbers::pi / omega;
  const double t1 = 0.4 * T, t2 = t1 + std::floor((0.95 * T - P - t1) / P) * P;
  auto window = [&](double t) {  // mean of E over [t, t + P], trapezoid, linear at the ends
    auto at = [&](double x) {
      const double u = x / dtau;
      const std::size_t i = static_cast<std::size_t>(u);
      return energy[i] + (u - static_cast<double>(i)) * (energy[i + 1] - energy[i]);
    };
    const std::size_t i0 = static_cast<std::size_t>(std::ceil(t / dtau)),
                      i1 = static_cast<std::size_t>(std::floor((t + P) / dtau));
    double sum = 0.5 * (at(t) + energy[i0]) * (static_cast<double>(i0) * dtau - t) +
                 0.5 * (energy[i1] + at(t + P)) * (t + P - static_cast<double>(i1) * dtau);
    for (std::size_t i = i0; i < i1; ++i) sum += 0.5 * dtau * (energy[i] + energy[i + 1]);
    return sum / P;
  };
  return 0.5 * std::log(window(t2) / window(t1)) / (t2 - t1);
}

// Time-domain onset: the zero of the growth rate, linear through 1.0 and 1.05 lambda_crit of
// the p-method (the growth rate crosses zero linearly there).
inline double marched_onset(const structure::PlateModel& p, double mach, double mu,
                            const PMethod& pm, double dtau, double T) {
  const double g0 = marched_growth(p, mach, pm.lambda_crit, mu, pm.omega, dtau, T);
  const double g1 = marched_growth(p, mach, pm.lambda, mu, pm.omega, dtau, T);
  return pm.lambda_crit - g0 * (pm.lambda - pm.lambda_crit) / (g1 - g0);
}

}  // namespace taifun::test
