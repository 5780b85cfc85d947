#pragma once
// What the modal content of a run says about its trust (docs/analysis.md, "Convergence
// checks"): energy of the natural modes over time, grouped into the highest modes kept and the
// rest, and the largest deflection. From it:
//  * a spurious high-frequency component: the energy of the highest modes grows (by more than
//    kSpuriousGrowth from its smallest window to the last) while the low modes stay bounded,
//    and ends with more than kSpuriousShare of the total: a numerical breakdown of the time
//    step (the memory quadrature) or flutter of the highest modes kept; either way the motion
//    is not converged in modes and step;
//  * the modal truncation: the highest modes carry more than kHighShareWarn of the energy;
//  * the model's validity: max |w/h| above kDeflectionBound.
// The energy of natural mode k (K x = w^2 M x, M-orthonormal X) is (eta_k'^2 + w_k^2 eta_k^2)/2,
// eta = X^T M q; the highest modes are the top quarter by frequency (at least one, and none of
// a one-mode run).
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace taifun::analysis {

inline constexpr double kDeflectionBound = 5.0;     // max |w/h| of the moderate-deflection model
inline constexpr double kHighShareWarn = 0.1;       // share of the energy in the highest modes
inline constexpr double kSpuriousGrowth = 100.0;    // growth of their energy (10 in amplitude)
inline constexpr double kSpuriousShare = 0.5;       // their share at the end: they dominate

struct ModalContentResult {
  int high_modes = 0;            // how many natural modes count as "highest"
  double max_deflection = 0;     // max |w/h| seen (at the monitored points)
  double max_deflection_tau = 0;
  double high_share_end = 0;     // share of the energy in the highest modes, last window
  double high_share_max = 0;     // its largest window value
  double high_growth = 0;        // energy of the highest modes: last window / smallest before
  bool spurious = false;         // the rule above
  // Growth rate of the amplitude (1/tau) over the last two windows, the last one possibly
  // incomplete: (1/2) ln(E_last / E_before) / window, E the largest energy of each window;
  // NaN with fewer than two windows.
  double end_growth = 0;
  bool truncation = false;       // high_share_max > kHighShareWarn
  bool beyond_validity = false;  // max_deflection > kDeflectionBound
  // The warnings, one sentence each (empty when none applies).
  std::vector<std::string> warnings;
};

class ModalContentMonitor {
 public:
  // `stiffness`, `mass`: the plate's linear operators (Galerkin coordinates); `shapes`: rows of
  // w/h at the monitored points; `window`: length of one window in tau (> 0).
  ModalContentMonitor(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass,
                      Eigen::MatrixXd shapes, double window);
  void push(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot);
  ModalContentResult result() const;

 private:
  Eigen::MatrixXd project_;  // X^T M
  Eigen::VectorXd omega2_;   // w_k^2 (<= 0: statically unstable mode, energy from eta'^2)
  Eigen::MatrixXd shapes_;
  std::vector<int> high_;    // natural modes of the high group
  double window_ = 1, start_ = 0;
  bool started_ = false;
  struct Window {
    double low = 0, high = 0;  // largest energy of each group in the window
  };
  std::vector<Window> windows_;
  double max_w_ = 0, max_w_tau_ = 0;
  Eigen::VectorXd eta_, deta_, w_;
};

}  // namespace taifun::analysis
