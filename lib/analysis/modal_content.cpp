#include "analysis/modal_content.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/linalg.hpp"

namespace taifun::analysis {

ModalContentMonitor::ModalContentMonitor(const Eigen::MatrixXd& stiffness,
                                         const Eigen::MatrixXd& mass, Eigen::MatrixXd shapes,
                                         double window)
    : shapes_(std::move(shapes)), window_(window) {
  if (!(window > 0)) throw Error(ErrorKind::Internal, "ModalContentMonitor", "window must be > 0");
  const linalg::SymmetricEigen e = linalg::generalized_symmetric_eigen(stiffness, mass);
  project_ = e.vectors.transpose() * mass;
  omega2_ = e.values;
  const int n = static_cast<int>(e.values.size());
  const int nh = n < 2 ? 0 : std::max(1, n / 4);
  for (int k = n - nh; k < n; ++k) high_.push_back(k);
}

void ModalContentMonitor::push(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  if (!q.allFinite() || !qdot.allFinite()) return;
  if (!started_) {
    start_ = tau;
    started_ = true;
  }
  const std::size_t wi = static_cast<std::size_t>(std::floor((tau - start_) / window_));
  if (windows_.size() <= wi) windows_.resize(wi + 1);
  eta_.noalias() = project_ * q;
  deta_.noalias() = project_ * qdot;
  double total = 0, high = 0;
  for (Eigen::Index k = 0; k < eta_.size(); ++k) {
    const double e = 0.5 * (deta_(k) * deta_(k) + std::max(omega2_(k), 0.0) * eta_(k) * eta_(k));
    total += e;
  }
  for (int k : high_) high += 0.5 * (deta_(k) * deta_(k) + std::max(omega2_(k), 0.0) * eta_(k) * eta_(k));
  Window& w = windows_[wi];
  w.high = std::max(w.high, high);
  w.low = std::max(w.low, total - high);
  if (shapes_.rows() > 0) {
    w_.noalias() = shapes_ * q;
    const double m = w_.cwiseAbs().maxCoeff();
    if (m > max_w_) {
      max_w_ = m;
      max_w_tau_ = tau;
    }
  }
}

ModalContentResult ModalContentMonitor::result() const {
  ModalContentResult r;
  r.high_modes = static_cast<int>(high_.size());
  r.max_deflection = max_w_;
  r.max_deflection_tau = max_w_tau_;
  r.end_growth = std::numeric_limits<double>::quiet_NaN();
  if (windows_.size() >= 2) {
    const Window& a = windows_[windows_.size() - 2];
    const Window& b = windows_.back();
    if (a.low + a.high > 0 && b.low + b.high > 0)
      r.end_growth = 0.5 * std::log((b.low + b.high) / (a.low + a.high)) / window_;
  }
  // Complete windows only (the last one may hold a few steps).
  std::vector<Window> ws = windows_;
  if (ws.size() > 1) ws.pop_back();
  auto share = [](const Window& w) {
    const double t = w.low + w.high;
    return t > 0 ? w.high / t : 0.0;
  };
  if (!ws.empty() && r.high_modes > 0) {
    for (const Window& w : ws) r.high_share_max = std::max(r.high_share_max, share(w));
    r.high_share_end = share(ws.back());
    // Growth of the highest modes from their smallest window (after the first: the initial
    // condition's transient) to the last.
    double high_min = 0;
    bool first = true;
    for (std::size_t i = ws.size() > 2 ? 1 : 0; i + 1 < ws.size(); ++i) {
      if (first || ws[i].high < high_min) high_min = ws[i].high;
      first = false;
    }
    r.high_growth = high_min > 0 ? ws.back().high / high_min : 0.0;
    const std::size_t n = ws.size();
    // The low modes bounded: their last window within 4x (2x in amplitude) of the largest
    // window of the first half.
    double low_ref = 0;
    for (std::size_t i = 0; i < std::max<std::size_t>(1, n / 2); ++i)
      low_ref = std::max(low_ref, ws[i].low);
    const bool low_bounded = ws.back().low <= 4.0 * low_ref;
    r.spurious = n >= 3 && low_bounded && r.high_growth > kSpuriousGrowth &&
                 r.high_share_end > kSpuriousShare;
  }
  r.truncation = r.high_share_max > kHighShareWarn;
  r.beyond_validity = max_w_ > kDeflectionBound;
  if (r.spurious)
    r.warnings.push_back(fmt::format(
        "spurious high-frequency component: the energy of the highest {} of the natural modes "
        "grew {:.3g}-fold over the run while the lower modes stayed bounded, and ends with {:.0f}% "
        "of the energy; a numerical breakdown (try a smaller Delta tau, or 'auto') or flutter of "
        "the highest modes kept (try more modes): the motion is not converged",
        r.high_modes, r.high_growth, 100 * r.high_share_end));
  else if (r.truncation)
    r.warnings.push_back(fmt::format(
        "modal truncation: the highest {} of the natural modes carry up to {:.0f}% of the energy "
        "(more than {:.0f}%): the result is not converged in the number of modes; add modes",
        r.high_modes, 100 * r.high_share_max, 100 * kHighShareWarn));
  if (r.beyond_validity)
    r.warnings.push_back(fmt::format(
        "amplitude: max |w/h| = {:.3g} at tau = {:.4g}, above {:g}, the range of the moderate-"
        "deflection (von Karman) model and of the mode counts it was validated with; check the "
        "result with more modes",
        max_w_, max_w_tau_, kDeflectionBound));
  return r;
}

}  // namespace taifun::analysis
