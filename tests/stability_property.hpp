#pragma once
// The randomized property test of the certified flutter onset (docs/boundary-method.md), shared
// by tests/stability_property_test.cpp (label unit: 100 cheap cases of the sample) and
// tests/stability_property_validation_test.cpp (label validation: the whole sample, and the
// time-marched growth at 0.98 and 1.02 lambda_crit for 20 cases).
//
// A case: edges x a/b in {0, 0.5, 1, 2, 3} x 4-16 streamwise x 1-4 spanwise modes x mu in
// {0, 1e-6, 0.01, 0.1, 1} x Rx, Ry from -0.9 of the buckling load to +50 x M in [1.05, 5] x
// piston theory (classical, supersonic, third-order) or potential flow (mu > 0: the input's
// rule; at most 8 x 2 modes in CI's sample, the kernels' cost, or the same ranges as piston
// theory in the whole sample, PotentialModes::Full). Drawn from one fixed seed.
// The property: the onset is found without failure (no exit 6), and it is confirmed by a second
// route written independently of the certified code:
//  - piston theory: the eigenvalues of the first-order system (stability::eigenvalues, the
//    2n x 2n real companion of lib/stability/linear.cpp) just below and just above lambda_crit;
//  - potential flow: the number of roots in Re p > floor, by the argument principle on det T
//    along Re p = floor closed by a large half-circle (no roots divided out, its own adaptive
//    rule), is 0 just below and >= 1 just above.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "core/linalg.hpp"
#include "aero/kinds.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "stability/boundary.hpp"
#include "stability/linear.hpp"
#include "stability/potential.hpp"
#include "structure/plate.hpp"

namespace taifun::test {

enum class PropertyAero { Classical, Supersonic, ThirdOrder, Potential };

struct PropertyCase {
  int index = 0;
  modes::Edge edges = modes::Edge::Pinned;
  double r = 0;
  int nx = 4, ny = 1;
  double mu = 0, rx = 0, ry = 0, mach = 2, damping = 0;
  PropertyAero aero = PropertyAero::Classical;
  std::string text() const {  // the input file of the case
    const char* aero_name = aero == PropertyAero::Potential ? "potential" : "piston";
    const char* theory = aero == PropertyAero::Supersonic   ? "supersonic"
                         : aero == PropertyAero::ThirdOrder ? "third-order"
                                                            : "classical";
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "Aerodynamic model = '%s'\nPiston theory = '%s'\nThickness ratio = 0.01\n"
                  "Boundary constraints = '%s'\nAspect ratio = %.17g\nNumber of modes = %d\n"
                  "Spanwise modes = %d\nDensity ratio = %.17g\nPre-stress Rx = %.17g\n"
                  "Pre-stress Ry = %.17g\nMach number = %.17g\nStructural Damping = %.17g\n"
                  "Nonlinear = .false.\nOutput to file = .false.\n",
                  aero_name, theory, edges == modes::Edge::Pinned ? "pinned" : "clamped", r, nx,
                  ny, mu, rx, ry, mach, damping);
    return buf;
  }
  std::string name() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "case %d: %s %s r=%g %dx%d mu=%g Rx=%.4g Ry=%.4g M=%.4g g=%g",
                  index,
                  aero == PropertyAero::Potential    ? "potential"
                  : aero == PropertyAero::Supersonic ? "supersonic"
                  : aero == PropertyAero::ThirdOrder ? "third-order"
                                                     : "classical",
                  edges == modes::Edge::Pinned ? "pinned" : "clamped", r, nx, ny, mu, rx, ry,
                  mach, damping);
    return buf;
  }
  // Cheap enough for the unit label (also under ASan).
  bool cheap() const {
    return aero == PropertyAero::Potential ? nx * ny <= 4 && mach >= 1.2 : nx * ny <= 16;
  }
};

// The buckling loads of the flat panel: Rx (alone) at which K = Kb + Rx Gx is singular, the
// same for r^2 Ry Gy (infinite for the 2-D panel's Ry).
inline void buckling_loads(const PropertyCase& c, double& bx, double& by) {
  structure::PlateSpec ps;
  ps.edges = c.edges;
  ps.aspect_ratio = c.r;
  ps.modes_x = c.nx;
  ps.modes_y = c.ny;
  ps.nonlinear = false;
  const structure::PlateModel p(ps);
  const Eigen::MatrixXd& K = p.bending_stiffness();
  bx = linalg::generalized_symmetric_eigen(K, p.stretch_x()).values.minCoeff();
  by = 1e300;
  if (c.r > 0)
    by = linalg::generalized_symmetric_eigen(K, c.r * c.r * p.stretch_y()).values.minCoeff();
}

// The mode counts of the potential-flow cases: at most 8 x 2 (CI's sample) or 4-16 x 1-4 (the
// whole range, opt-in). The two samples consume the generator alike: only those counts differ.
enum class PotentialModes { UpTo8x2, Full };

inline std::vector<PropertyCase> property_cases(int count, std::uint64_t seed,
                                                PotentialModes pm = PotentialModes::UpTo8x2) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double a, double b) {
    return a + (b - a) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  };
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const double ratios[] = {0, 0.5, 1, 2, 3};
  const double mus[] = {0, 1e-6, 0.01, 0.1, 1};
  std::vector<PropertyCase> out;
  for (int i = 0; i < count; ++i) {
    PropertyCase c;
    c.index = i;
    const int a = pick(10);
    c.aero = a < 3   ? PropertyAero::Classical
             : a < 5 ? PropertyAero::Supersonic
             : a < 7 ? PropertyAero::ThirdOrder
                     : PropertyAero::Potential;
    const bool potential = c.aero == PropertyAero::Potential;
    c.edges = pick(2) ? modes::Edge::Clamped : modes::Edge::Pinned;
    c.r = ratios[pick(5)];
    const bool narrow = potential && pm == PotentialModes::UpTo8x2;
    c.nx = 4 + pick(narrow ? 5 : 13);
    c.ny = c.r == 0 ? 1 : 1 + pick(narrow ? 2 : 4);
    c.mu = potential ? mus[1 + pick(4)] : mus[pick(5)];
    c.mach = uniform(1.05, 5.0);
    double bx = 0, by = 0;
    buckling_loads(c, bx, by);
    // A third of the cases without pre-stress; else uniform from -0.9 of the buckling load
    // (alone) to +50 (tension).
    if (pick(3)) c.rx = uniform(-0.9 * bx, 50.0);
    if (c.r > 0 && pick(3)) c.ry = uniform(-0.9 * by, 50.0);
    if (pick(4) == 0) c.damping = uniform(0.0, 0.1);
    out.push_back(c);
  }
  return out;
}

// ---- the second routes ----

// The largest growth rate of the first-order system with the piston model's own linearized
// operators at lambda (stability::eigenvalues: linear.cpp's companion, not certified.cpp's).
inline double piston_growth(const structure::PlateModel& plate, const input::Configuration& c,
                            double lambda) {
  auto model = aero::make_piston(plate, c.aero.piston);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(plate.size());
  model->init({c.aero.flow.mach, lambda, c.aero.flow.mu}, 0.0, z, z);
  Eigen::MatrixXd Ka, Ca;
  model->linearization(Ka, Ca);
  return stability::eigenvalues(plate, Ka, Ca).real().maxCoeff();
}

// The number of roots of det T(.; lambda) with Re p > floor: the argument principle on the
// line Re p = floor from floor + iR down to floor and the quarter circle |p - floor| = R from
// floor + R up to floor + iR (the lower half mirrors it: det T(conj p) = conj det T(p)). Every
// segment's midpoint is evaluated; a segment is accepted when the changes of arg det T over both
// halves are below pi/8 and add up to the change over the whole (principal values), when
// log |det T| changes by less than 1 over each, and when every half's change agrees with the
// trapezoidal integral of d(log det T)/dp = tr(T^-1 T') to 0.05 (two roots inside one half
// change arg det T by 2 pi, which the principal values alone cannot see), and when log |det T|
// has no dip inside (a root near the path); otherwise both halves are examined. -1 when a
// segment cannot be resolved (a root on the path).
inline int nyquist_count(const stability::Characteristic& T, double lambda, double floor,
                         double R, long* evaluations = nullptr) {
  using cd = std::complex<double>;
  constexpr double kPi = std::numbers::pi;
  struct V {
    double t;
    cd p, f, g;  // the point, log det T, d(log det T)/dp
  };
  Eigen::MatrixXcd A, dA;
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu;
  auto eval = [&](double t) {  // t in [0, 2]: [0, 1] the arc, [1, 2] the line
    V v;
    v.t = t;
    v.p = t <= 1.0 ? floor + R * std::exp(cd(0.0, 0.5 * kPi * t)) : cd(floor, R * (2.0 - t));
    T(lambda, v.p, A, dA);
    if (evaluations) ++*evaluations;
    lu.compute(A);
    v.f = lu.permutationP().determinant() < 0 ? cd(0.0, kPi) : cd(0.0);
    for (Eigen::Index i = 0; i < A.rows(); ++i) v.f += std::log(lu.matrixLU()(i, i));
    v.g = lu.solve(dA).trace();
    return v;
  };
  auto darg = [&](const V& a, const V& b) { return std::remainder((b.f - a.f).imag(), 2.0 * kPi); };
  auto fits = [&](const V& a, const V& b) {  // the trapezoid of d(log det)/dp over [a, b]
    const cd est = 0.5 * (b.p - a.p) * (a.g + b.g);
    // A root very near the path is a narrow dip of log |det T| between samples (its arg change
    // is concentrated within its distance from the path, which neither the samples nor the
    // trapezoid see): d log |det T| falling at a and rising at b is halved down to 1e-11 R.
    const double fall_a = (a.g * (b.p - a.p)).real(), rise_b = (b.g * (b.p - a.p)).real();
    const bool dip = fall_a < 0 && rise_b > 0 && std::abs(b.p - a.p) > 1e-11 * R;
    return !dip && std::abs(darg(a, b) - est.imag()) <= 0.05 &&
           std::abs((b.f - a.f).real()) <= 1.0;
  };
  double change = 0;
  const int pieces = 256;
  std::vector<std::pair<V, V>> stack;
  std::vector<V> v(pieces + 1);
  for (int k = 0; k <= pieces; ++k) v[k] = eval(2.0 * k / pieces);
  for (int k = pieces; k >= 1; --k) stack.push_back({v[k - 1], v[k]});
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const V m = eval(0.5 * (a.t + b.t));
    const double d1 = darg(a, m), d2 = darg(m, b), d = darg(a, b);
    if (std::abs(d1) <= kPi / 8 && std::abs(d2) <= kPi / 8 && std::abs(d - d1 - d2) <= 1e-3 &&
        fits(a, m) && fits(m, b)) {
      change += d1 + d2;
      continue;
    }
    if (b.t - a.t < 1e-14) return -1;
    stack.push_back({m, b});
    stack.push_back({a, m});
  }
  const double turns = change / kPi;
  const long n = std::lround(turns);
  if (std::abs(turns - static_cast<double>(n)) > 0.05) return -1;
  return static_cast<int>(n);
}

struct PropertyOutcome {
  bool ok = true;
  std::string message;
  stability::BoundaryPoint point;
  double seconds = 0;
  double delta = 0;  // how close the second route confirmed it (relative; 0: not applicable)
};

// The certified onset of the case and its confirmation by the second route.
// Keeps the transform flutter_point builds (its cache stores it here), for the second route.
class CaptureStore final : public stability::TransformStore {
 public:
  bool load(const aero::AdmittanceSpec&, const aero::KernelTransform&) override { return false; }
  void store(const aero::AdmittanceSpec&, const aero::KernelTransform& q) override { last = &q; }
  const aero::KernelTransform* last = nullptr;
};

inline PropertyOutcome check_property(const PropertyCase& pc) {
  PropertyOutcome out;
  auto fail = [&](const std::string& why) {
    out.ok = false;
    out.message = pc.name() + ": " + why;
    return out;
  };
  input::Configuration c;
  try {
    c = input::configure(input::ParameterSet::parse(pc.text(), "property.inp"));
  } catch (const std::exception& e) {
    return fail(std::string("the case does not build: ") + e.what());
  }
  stability::BoundaryPoint& b = out.point;
  auto capture = std::make_shared<CaptureStore>();
  stability::TransformCache cache(capture);
  try {
    b = stability::flutter_point(c, c.aero.flow.mach, {}, &cache);
  } catch (const std::exception& e) {
    return fail(std::string("error (exit ") +
                (dynamic_cast<const Error*>(&e) &&
                         static_cast<const Error&>(e).kind() == ErrorKind::Numeric
                     ? "6"
                     : "!= 0") +
                "): " + e.what());
  }
  if (b.failed) return fail("failed (exit 6): " + b.reason);
  structure::PlateSpec ps = c.plate;
  ps.nonlinear = false;
  ps.pressure = 0;
  const structure::PlateModel plate(ps);
  const Eigen::VectorXd w = stability::natural_frequencies(plate);
  const double floor = 1e-9 * std::max(1.0, w.maxCoeff());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plate.size());
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(plate.size(), plate.size());
  const double structure_growth = stability::eigenvalues(plate, Z, Z).real().maxCoeff();
  if (b.kind == stability::InstabilityKind::UnstableWithoutFlow) {
    if (!(structure_growth > floor))
      return fail("unstable_without_flow, but the structure alone does not grow");
    return out;
  }
  if (!b.found) {
    // Not found below the limit: stable on a grid up to it (piston theory only; the potential
    // flow's limit is far beyond the sample's onsets).
    if (c.aero.kind == aero::ModelKind::Piston)
      for (int k = 0; k <= 40; ++k) {
        const double l = std::pow(1e5, k / 40.0);
        if (piston_growth(plate, c, l) > floor)
          return fail("not found, but unstable at lambda = " + std::to_string(l));
      }
    return out;
  }
  // Just below and just above: 1e-5 relative, or 1e-4, 1e-3 where a second route cannot decide
  // that close (a root whose growth rate crosses the floor very slowly).
  const double lc = b.lambda_crit;
  if (c.aero.kind == aero::ModelKind::Piston) {
    if (lc == 0.0) {
      // "At any flow": stable without flow, unstable already at 1e-5 of omega_1^2.
      const double l = 1e-5 * std::max(1.0, w.minCoeff() * w.minCoeff());
      if (structure_growth > floor) return fail("lambda_crit = 0 and the structure grows");
      if (!(piston_growth(plate, c, l) > floor))
        return fail("lambda_crit = 0, but stable at lambda = " + std::to_string(l));
      return out;
    }
    for (double delta : {1e-5, 1e-4, 1e-3}) {
      const double below = piston_growth(plate, c, lc * (1 - delta));
      const double above = piston_growth(plate, c, lc * (1 + delta));
      if (below <= floor && above > floor) {
        out.delta = delta;
        return out;
      }
      out.message = "lambda_crit = " + std::to_string(lc) + ": growth " + std::to_string(below) +
                    " just below, " + std::to_string(above) + " just above (floor " +
                    std::to_string(floor) + ")";
    }
    return fail(out.message);
  }
  // Potential flow: the root count in Re p > floor just below (0) and just above (>= 1).
  if (!capture->last) return fail("no kernel transform was built");
  const stability::Characteristic T =
      stability::potential_characteristic(plate, *capture->last, c.aero.flow.mu);
  const double R = 4.0 * std::max(b.certificate.radius, 1.0) + 2.0 * w.maxCoeff();
  if (lc == 0.0) return fail("lambda_crit = 0 with potential flow");
  for (double delta : {1e-5, 1e-4, 1e-3}) {
    const int n_below = nyquist_count(T, lc * (1 - delta), floor, R);
    const int n_above = nyquist_count(T, lc * (1 + delta), floor, R);
    if (n_below < 0 || n_above < 0) continue;  // a root on the path: farther away
    if (n_below != 0 || n_above < 1)
      return fail("lambda_crit = " + std::to_string(lc) + ": " + std::to_string(n_below) +
                  " growing roots counted at (1 - " + std::to_string(delta) + ") lambda_crit, " +
                  std::to_string(n_above) + " at (1 + " + std::to_string(delta) + ")");
    out.delta = delta;
    return out;
  }
  return fail("lambda_crit = " + std::to_string(lc) + ": the second count could not be resolved");
}

}  // namespace taifun::test
