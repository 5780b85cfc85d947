// Convergence table of the time marching (not a unit test, not a Google Benchmark: a program that
// prints a markdown table). For the table 5.4 cases (2-D and a/b = 1, M = 1.6 and 1.8, 4
// pinned modes, mu = 0.1, linear) and M = 1.2: lambda_crit from time marching (zero of the
// growth rate of linear runs, secant on lambda) and the growth rate at 1.05 lambda_crit (of the
// p-method), for dtau = 4e-3 .. 1.25e-4, old (AB4) and new (ETD-AB4) integrator, with the time
// resolution index TRI of thesis eq. 5.1 (F_s = 3, r = 2, p = 1.75) between successive steps,
// beside the p-method (exact kernels, Laplace domain).
//
//   build/convergence_table [DTAU,DTAU,...] [CASES]   e.g. build/convergence_table 2e-3,1e-3 2
//
// CASES: N = the first N cases, or a list of 1-based case numbers with a comma ("5,6", "5,").
//
// The growth rate is measured as in tests/integrate_exponential_test.cpp: the energy averaged
// over one half-period pi/omega in two windows a whole number of half-periods apart (exact for
// one growing mode).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/potential_growth.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "integrate/integrate.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"
#include "study/study.hpp"

using namespace taifun;

namespace {

constexpr double kMu = 0.1;
constexpr double kT = 6.0;  // marched time of one growth-rate run

// The growth rate of a linear run: tests/potential_growth.hpp (the tests' own measurement).
double growth(const structure::PlateModel& p, double mach, double lambda, double omega,
              integrate::Method method, double dtau) {
  return test::marched_growth(p, mach, lambda, kMu, omega, dtau, kT, {}, method);
}

struct PMethod {
  double lambda_crit = 0, growth = 0, omega = 0;
};

double dominant_omega(const structure::PlateModel& p, const aero::AdmittanceKernels& k,
                      double lambda, double* re = nullptr) {
  double g = -1e300, w = 0;
  for (const auto& r : stability::potential_roots(p, k, lambda, kMu))
    if (r.real() > g) g = r.real(), w = std::abs(r.imag());
  if (re) *re = g;
  return w;
}

std::vector<double> parse_list(const char* s) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  return v;
}

std::string cell(double v, const char* f = "{:.4f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> steps = {4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4};
  if (argc > 1) steps = parse_list(argv[1]);
  struct Case {
    double r, mach;
  };
  std::vector<Case> cases = {{0, 1.6}, {0, 1.8}, {1, 1.6}, {1, 1.8}, {0, 1.2}, {1, 1.2}};
  if (argc > 2 && std::string(argv[2]).find(',') != std::string::npos) {
    std::vector<Case> chosen;
    for (double k : parse_list(argv[2]))
      if (k >= 1 && k <= static_cast<double>(cases.size()))
        chosen.push_back(cases[static_cast<std::size_t>(k) - 1]);
    cases = chosen;
  } else if (argc > 2) {
    cases.resize(std::min<std::size_t>(cases.size(), std::atoi(argv[2])));
  }
  std::printf(
      "| a/b | M | method | dtau | lambda_crit | vs p-method | TRI lambda %% | growth at 1.05 "
      "lambda_crit | vs p-method | TRI growth %% |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    structure::PlateSpec ps;
    ps.poisson = 0.3;  // the nu of the references (Dowell's panels)
    ps.aspect_ratio = c.r;
    ps.modes_x = 4;
    ps.nonlinear = false;
    const structure::PlateModel p(ps);
    aero::AdmittanceSpec ks;
    ks.mach = c.mach;
    ks.aspect_ratio = c.r;
    ks.modes_x = 4;
    ks.ds = 0.01;
    const aero::AdmittanceKernels kernels(ks);
    stability::OnsetOptions oo;
    // Below every boundary of these cases (2-D, M = 1.2: lambda_crit = 18.05): the onset is the
    // first crossing above the start, so a start above it would report the start itself.
    oo.start = 1.0;
    oo.step = 16.0;
    oo.limit = 1e4;
    oo.rel_tolerance = 1e-6;
    const auto crit = stability::potential_flutter_onset(p, kernels, kMu, oo);
    if (!crit.found) {
      std::printf("| %g | %g | p-method | - | no boundary below 1e4 | | | | | |\n", c.r, c.mach);
      continue;
    }
    PMethod pm;
    pm.lambda_crit = crit.value;
    pm.omega = dominant_omega(p, kernels, 1.05 * crit.value, &pm.growth);
    std::printf("| %g | %g | p-method | exact | %.3f | | | %.5f | | |\n", c.r, c.mach,
                pm.lambda_crit, pm.growth);
    for (auto method : {integrate::Method::AdamsBashforth, integrate::Method::Exponential}) {
      double prev_l = std::nan(""), prev_g = std::nan("");
      for (double dt : steps) {
        const double g105 = growth(p, c.mach, 1.05 * pm.lambda_crit, pm.omega, method, dt);
        // Secant on lambda for the zero of the marched growth rate, from 0.98 and 1.02 of the
        // p-method value (the growth rate is nearly linear in lambda there).
        double l0 = 0.98 * pm.lambda_crit, l1 = 1.02 * pm.lambda_crit;
        double g0 = growth(p, c.mach, l0, dominant_omega(p, kernels, l0), method, dt);
        double g1 = growth(p, c.mach, l1, dominant_omega(p, kernels, l1), method, dt);
        for (int it = 0; it < 4 && std::isfinite(g0) && std::isfinite(g1) && g1 != g0; ++it) {
          const double l2 = l1 - g1 * (l1 - l0) / (g1 - g0);
          // A coarse step can make the growth rate so inaccurate that the secant leaves the
          // neighbourhood of the boundary (even below 0): no time-domain onset there.
          if (!(l2 > 0.5 * pm.lambda_crit && l2 < 2.0 * pm.lambda_crit)) {
            g1 = std::nan("");
            break;
          }
          if (std::abs(l2 - l1) < 1e-5 * l1) {
            l1 = l2;
            break;
          }
          l0 = l1, g0 = g1;
          l1 = l2;
          g1 = growth(p, c.mach, l1, dominant_omega(p, kernels, l1), method, dt);
        }
        const double lc = std::isfinite(g1) ? l1 : std::nan("");
        const double tri_l =
            std::isfinite(prev_l) ? study::time_resolution_index(prev_l, lc, 3.0) : std::nan("");
        const double tri_g =
            std::isfinite(prev_g) ? study::time_resolution_index(prev_g, g105, 3.0) : std::nan("");
        std::printf(
            "| %g | %g | %s | %g | %s | %s | %s | %s | %s | %s |\n", c.r, c.mach,
            method == integrate::Method::Exponential ? "ETD-AB4" : "AB4", dt,
            cell(lc, "{:.3f}").c_str(), cell(100 * (lc / pm.lambda_crit - 1), "{:+.2f} %").c_str(),
            cell(tri_l, "{:.2f}").c_str(), cell(g105, "{:.5f}").c_str(),
            cell(100 * (g105 / pm.growth - 1), "{:+.2f} %").c_str(), cell(tri_g, "{:.2f}").c_str());
        std::fflush(stdout);
        prev_l = lc;
        prev_g = g105;
      }
    }
  }
  return 0;
}
