#include "stability/boundary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <memory>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "integrate/simulation.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"

namespace taifun::stability {

namespace {

// Smallest lambda with growth(lambda) > 0 above a stable start: a geometric scan up from
// `start` (down first while `start` itself is unstable), then the bisection of find_onset
// inside the last bracket.
BoundaryPoint scan(const std::function<double(double, double*)>& growth, double mach, double start,
                   const BoundaryOptions& o) {
  BoundaryPoint b;
  b.mach = mach;
  double f = 0, lo = start;
  while (growth(lo, &f) > 0) {
    lo /= o.growth_factor;
    if (lo < 1e-6 * o.lambda_start) {  // unstable without flow: report 0
      b.found = true;
      return b;
    }
  }
  for (double hi = lo * o.growth_factor; hi <= o.lambda_limit; lo = hi, hi *= o.growth_factor) {
    if (growth(hi, &f) <= 0) continue;
    OnsetOptions oo;
    oo.start = lo;
    oo.step = hi - lo;
    oo.limit = hi * (1 + 1e-12);
    oo.rel_tolerance = o.rel_tolerance;
    const OnsetResult r = find_onset(growth, oo);
    b.found = r.found;
    b.lambda_crit = r.value;
    b.frequency = r.frequency;
    return b;
  }
  return b;
}

}  // namespace

std::vector<BoundaryPoint> flutter_boundary(const input::Case& c, const std::vector<double>& machs,
                                            const BoundaryOptions& options) {
  if (c.aero == input::AeroModelKind::None)
    throw Error(ErrorKind::Input, "Aerodynamic model",
                "'none' has no flutter boundary; use 'piston' or 'potential'");
  structure::PlateSpec ps = integrate::plate_spec(c);
  ps.nonlinear = false;
  ps.pressure = 0;  // the static load does not enter the linear stability of the flat panel
  const structure::PlateModel plate(ps);
  std::vector<BoundaryPoint> out;
  // Continuation: the next Mach number starts its scan below the last boundary.
  double start = options.lambda_start;
  for (double m : machs) {
    if (!out.empty() && out.back().found && out.back().lambda_crit > 0)
      start = std::max(options.lambda_start, out.back().lambda_crit / 1.3);
    if (c.aero == input::AeroModelKind::Piston) {
      if (!(m >= 1.0))
        throw Error(ErrorKind::Input, "Mach number",
                    fmt::format("piston theory needs M >= 1 (got {})", m));
      // Piston theory: the eigenvalues of the linear model with the run's own operators.
      const std::unique_ptr<aero::AeroModel> piston = aero::make_piston(plate);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(plate.size());
      Eigen::MatrixXd Ks, Cs;
      auto growth = [&](double lambda, double* freq) {
        piston->init({m, lambda, c.mu}, 0.0, z, z);
        piston->linearization(Ks, Cs);
        const Eigen::VectorXcd ev = eigenvalues(plate, Ks, Cs);
        double g = -1e300;
        for (Eigen::Index i = 0; i < ev.size(); ++i)
          if (ev(i).real() > g) g = ev(i).real(), *freq = std::abs(ev(i).imag());
        return g;
      };
      out.push_back(scan(growth, m, start, options));
    } else {
      if (!(m > 1.0))
        throw Error(ErrorKind::Input, "Mach number",
                    fmt::format("potential flow needs M > 1 (got {})", m));
      input::Case cm = c;
      cm.mach = m;
      aero::AdmittanceSpec s = integrate::admittance_spec(cm);
      s.ds = 0.01;  // the p-method uses the exact kernels; ds only sets the breakpoints' table
      s.nsteps = 0;
      const aero::AdmittanceKernels k(s);
      const double wmax = natural_frequencies(plate).maxCoeff();
      int failures = 0;
      auto growth = [&](double lambda, double* freq) {
        double g = -1e300;
        for (const auto& p : potential_roots(plate, k, lambda, c.mu)) {
          if (!std::isfinite(std::abs(p)) || std::abs(p) > 10 * wmax) {
            ++failures;
            continue;
          }
          if (p.real() > g) g = p.real(), *freq = std::abs(p.imag());
        }
        return g;
      };
      out.push_back(scan(growth, m, start, options));
      out.back().root_failures = failures;
    }
  }
  return out;
}

}  // namespace taifun::stability
