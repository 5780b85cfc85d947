#include "run/memory_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <mutex>

#include "core/error.hpp"
#include "core/linalg.hpp"

namespace taifun::integrate {

namespace {

using cd = std::complex<double>;

// The exact transforms of the kernels, one per (M, r, edges, modes), kept for the process: a
// study checks every run at the same kernels (building one evaluates the kernels at its Gauss
// nodes, 5-60 ms).
std::shared_ptr<const aero::KernelTransform> exact_transform(const aero::AdmittanceSpec& spec) {
  static std::mutex m;
  static std::map<std::string, std::shared_ptr<const aero::KernelTransform>> cache;
  // The kernels depend on the spec's identity without its grid (ds, nsteps).
  aero::AdmittanceSpec s = spec;
  s.ds = 1.0;
  s.nsteps = 0;
  std::lock_guard<std::mutex> lock(m);
  auto& slot = cache[aero::admittance_identity(s)];
  if (!slot) slot = std::make_shared<const aero::KernelTransform>(s);
  return slot;
}

struct Slopes {
  Eigen::MatrixXd dH, dI;
};
Slopes slopes(const aero::AdmittanceSpec& spec) {
  Slopes s;
  aero::kernel_slopes_at_zero(spec, s.dH, s.dI);
  return s;
}

int memory_states(double s_max, double ds) {
  return std::max(0, static_cast<int>(std::ceil(s_max / ds - 1e-12)) - 1);
}

}  // namespace

MemorySamples samples_from_table(const aero::AdmittanceTable& t, double ds,
                                 aero::KernelInterpolation kind, int nodes) {
  MemorySamples m;
  const int n = t.n_modes(), K = memory_states(t.s_max, ds);
  std::vector<double> H(static_cast<std::size_t>(n) * n), I(H.size());
  for (int k = 1; k <= K; ++k) {
    aero::table_kernels(t, k * ds, kind, nodes, H.data(), I.data());
    using Row = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    m.H.emplace_back(Eigen::Map<const Row>(H.data(), n, n));
    m.I.emplace_back(Eigen::Map<const Row>(I.data(), n, n));
  }
  return m;
}

MemorySamples samples_from_kernels(const aero::AdmittanceSpec& spec, double ds) {
  aero::AdmittanceSpec s = spec;
  s.ds = ds;
  s.nsteps = 0;
  const aero::AdmittanceKernels k(s);
  MemorySamples m;
  const int K = memory_states(k.s_max(), ds);
  m.H.resize(K);
  m.I.resize(K);
  for (int j = 1; j <= K; ++j) k.evaluate(j * ds, m.H[j - 1], m.I[j - 1]);
  return m;
}

MemoryCheck check_memory(const structure::PlateModel& plate, const aero::AdmittanceSpec& spec,
                         const aero::FlowState& flow, double dtau, const MemorySamples& samples) {
  MemoryCheck c;
  c.dtau = dtau;
  c.ds = aero::aerodynamic_step(dtau, flow);
  c.s_max = aero::admittance_memory_length(spec);
  c.states = static_cast<int>(samples.H.size());
  const auto exact = exact_transform(spec);
  const Slopes d = slopes(spec);
  Eigen::MatrixXd S, D;
  aero::piston_matrices(spec, S, D);
  const linalg::SymmetricEigen modes =
      linalg::generalized_symmetric_eigen(plate.stiffness(), plate.mass());
  const double to_s = std::sqrt(flow.mu / flow.lambda);  // p_s = p_tau sqrt(mu/lambda)
  Eigen::MatrixXcd Q, Qd;
  for (Eigen::Index k = 0; k < modes.values.size(); ++k) {
    if (!(modes.values(k) > 0)) continue;
    const double w = std::sqrt(modes.values(k));
    const Eigen::VectorXcd x = modes.vectors.col(k).cast<cd>();
    const cd p(0.0, w * to_s);
    exact->evaluate(p, Q, nullptr);
    Qd = S.cast<cd>() + p * D.cast<cd>();
    for (int j = 1; j <= c.states; ++j)
      Qd += (c.ds * std::exp(-p * (j * c.ds))) *
            (samples.H[j - 1].cast<cd>() + p * samples.I[j - 1].cast<cd>());
    Qd += (c.ds * c.ds / 12.0) * (d.dH.cast<cd>() + p * d.dI.cast<cd>());
    const cd A = flow.lambda * x.dot(Q * x);  // x real: dot = x^T (.) x
    const cd E = flow.lambda * x.dot((Qd - Q) * x);
    const double structural = modes.vectors.col(k).dot(plate.damping() * modes.vectors.col(k));
    MemoryModeError m;
    m.mode = static_cast<int>(k) + 1;
    m.omega = w;
    m.decay = (A.imag() + w * structural) / (2.0 * w);
    m.growth_error = -E.imag() / (2.0 * w);
    c.modes.push_back(m);
    const double ratio = std::abs(m.growth_error) / w;
    if (c.worst < 0 || ratio > c.worst_ratio) {
      c.worst = static_cast<int>(c.modes.size()) - 1;
      c.worst_ratio = ratio;
    }
    if (c.worst_growing < 0 || m.growth_error / w > c.worst_growth) {
      c.worst_growing = static_cast<int>(c.modes.size()) - 1;
      c.worst_growth = m.growth_error / w;
    }
    if (m.decay > 0 && m.growth_error > 0.5 * m.decay && !c.destabilising) {
      c.destabilising = true;
      c.destabilised = static_cast<int>(c.modes.size()) - 1;
    }
  }
  return c;
}

std::string MemoryCheck::describe() const {
  std::string s = fmt::format("ds = dtau sqrt(lambda/mu) = {:.4g} ({} memory states over s_max = {:.4g})",
                              ds, states, s_max);
  if (worst < 0) return s + ": no mode to check";
  // The mode that decides: the spurious instability, else the largest destabilising error when
  // it breaks its bound, else the largest error.
  const bool growth = !destabilising && worst_growth > kMemoryRefuseGrowthError;
  const int i = destabilising ? destabilised : growth ? worst_growing : worst;
  const MemoryModeError& m = modes[static_cast<std::size_t>(i)];
  s += fmt::format(
      ": the quadrature changes the growth rate of mode {} ({:.4g} rad per unit tau) by {:+.3g} "
      "per unit tau",
      m.mode, m.omega, m.growth_error);
  if (destabilising)
    s += fmt::format(", more than half of its damping {:.3g}: a spurious instability", m.decay);
  else if (growth)
    s += fmt::format(" ({:.2g} of its frequency; the bound on a destabilising error is {:g})",
                     m.growth_error / m.omega, kMemoryRefuseGrowthError);
  else
    s += fmt::format(" ({:.2g} of its frequency; the bound is {:g})", std::abs(m.growth_error) / m.omega,
                     kMemoryRefuseAnyError);
  return s;
}

double memory_step(const structure::PlateModel& plate, const aero::AdmittanceSpec& spec,
                   const aero::FlowState& flow, double ratio, double upper) {
  auto meets = [&](double dtau) {
    const double ds = aero::aerodynamic_step(dtau, flow);
    const MemoryCheck c = check_memory(plate, spec, flow, dtau, samples_from_kernels(spec, ds));
    return c.accurate(ratio);
  };
  if (meets(upper)) return upper;
  // Bracket from above by factors of 4, then bisect in log dtau to 2 %.
  double hi = upper, lo = upper / 4;
  while (!meets(lo)) {
    hi = lo;
    lo /= 4;
    if (lo < 1e-12)
      throw Error(ErrorKind::Numeric, "Delta tau",
                  "no step down to 1e-12 meets the memory quadrature's accuracy");
  }
  while (hi / lo > 1.02) {
    const double mid = std::sqrt(lo * hi);
    (meets(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace taifun::integrate
