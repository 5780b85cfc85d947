// The integrators and the eigenvalue path see only the modal system (structure/modal_system.hpp):
// a 1-DOF oscillator, no plate, marched by AB-4 and ETD-AB-4 against its closed form, and its
// eigenvalues against -zeta omega +- i omega sqrt(1 - zeta^2).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "aero/aero_model.hpp"
#include "integrate/integrate.hpp"
#include "stability/linear.hpp"
#include "structure/modal_system.hpp"

namespace {

using namespace taifun;

// m q'' + c q' + k q + eps k q^3 = 0 with m = 1, k = omega^2, c = 2 zeta omega.
class Oscillator : public structure::ModalSystem {
 public:
  Oscillator(double omega, double zeta, double eps = 0.0)
      : M_(Eigen::MatrixXd::Identity(1, 1)),
        C_(Eigen::MatrixXd::Constant(1, 1, 2.0 * zeta * omega)),
        K_(Eigen::MatrixXd::Constant(1, 1, omega * omega)),
        F_(Eigen::VectorXd::Zero(1)),
        eps_(eps) {}
  int size() const override { return 1; }
  const Eigen::MatrixXd& mass() const override { return M_; }
  const Eigen::MatrixXd& damping() const override { return C_; }
  const Eigen::MatrixXd& stiffness() const override { return K_; }
  const Eigen::VectorXd& load() const override { return F_; }
  const Eigen::MatrixXd& reference_stiffness() const override { return K_; }
  void nonlinear_force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const override {
    f.resize(1);
    f(0) = eps_ * K_(0, 0) * q(0) * q(0) * q(0);
  }
  double deflection_bound(const Eigen::VectorXd& q) const override { return std::abs(q(0)); }

 private:
  Eigen::MatrixXd M_, C_, K_;
  Eigen::VectorXd F_;
  double eps_;
};

// q(t) of the linear oscillator from q(0) = 1, q'(0) = 0.
double exact(double omega, double zeta, double t) {
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * omega * t) * (std::cos(wd * t) + zeta * omega / wd * std::sin(wd * t));
}

double march(const Oscillator& osc, integrate::Method method, double dtau, double T,
             double* energy_end = nullptr) {
  auto aero = aero::make_no_aero(osc);
  integrate::IntegratorOptions o;
  o.method = method;
  o.order = 4;
  o.dtau = dtau;
  o.max_tau = T;
  Eigen::VectorXd q0(1), v0(1);
  q0 << 1.0;
  v0 << 0.0;
  double last_q = 0, last_v = 0;
  const integrate::RunSummary s = integrate::integrate(
      osc, *aero, {}, o, q0, v0,
      [&](std::size_t, double, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
        last_q = q(0);
        last_v = v(0);
        return true;
      });
  EXPECT_EQ(s.status, integrate::Status::Completed) << s.message;
  if (energy_end) *energy_end = 0.5 * last_v * last_v;
  return last_q;
}

TEST(IntegrateModalSystem, OneDegreeOfFreedomOscillatorMatchesItsClosedForm) {
  const double omega = 2.0 * 3.14159265358979323846, zeta = 0.05, T = 3.0;
  const Oscillator osc(omega, zeta);
  for (const integrate::Method m : integrate::kMethods) {
    SCOPED_TRACE(integrate::to_string(m));
    // Fourth order: halving the step divides the error by about 16.
    const double e1 = std::abs(march(osc, m, 2e-3, T) - exact(omega, zeta, T));
    const double e2 = std::abs(march(osc, m, 1e-3, T) - exact(omega, zeta, T));
    std::printf("[ oscillator ] %s: error %.3e (dtau 2e-3), %.3e (1e-3), ratio %.1f\n",
                integrate::to_string(m).c_str(), e1, e2, e1 / e2);
    EXPECT_LT(e2, m == integrate::Method::Exponential ? 1e-12 : 1e-8);
    if (m == integrate::Method::AdamsBashforth) {
      EXPECT_NEAR(e1 / e2, 16.0, 3.0);
    }
  }
}

TEST(IntegrateModalSystem, TheNonlinearForceOfTheSystemIsMarched) {
  // A hardening spring (eps > 0) raises the frequency: after the same time the phase differs
  // from the linear one, and both schemes agree on it.
  const double omega = 2.0 * 3.14159265358979323846, T = 2.0;
  const Oscillator lin(omega, 0.0), hard(omega, 0.0, 0.5);
  const double ql = march(lin, integrate::Method::AdamsBashforth, 5e-4, T);
  const double qa = march(hard, integrate::Method::AdamsBashforth, 5e-4, T);
  const double qe = march(hard, integrate::Method::Exponential, 5e-4, T);
  EXPECT_GT(std::abs(qa - ql), 0.05);
  EXPECT_NEAR(qa, qe, 1e-8);
}

TEST(IntegrateModalSystem, EigenvaluesAndFrequenciesOfTheSystem) {
  const double omega = 3.0, zeta = 0.1;
  const Oscillator osc(omega, zeta);
  const Eigen::VectorXcd s = stability::eigenvalues(osc, Eigen::MatrixXd::Zero(1, 1),
                                                    Eigen::MatrixXd::Zero(1, 1));
  ASSERT_EQ(s.size(), 2);
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  for (const std::complex<double> z : {s(0), s(1)}) {
    EXPECT_NEAR(z.real(), -zeta * omega, 1e-12);
    EXPECT_NEAR(std::abs(z.imag()), wd, 1e-12);
  }
  EXPECT_NEAR(stability::natural_frequencies(osc)(0), omega, 1e-12);
}

}  // namespace
