#include "aero/potential_trajectory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <string>

#include "aero/potential_flow.hpp"
#include "core/error.hpp"

namespace taifun::aero {

std::vector<double> mach_nodes(double m_lo, double m_hi, const std::vector<double>& rows,
                               double relative_spacing) {
  if (!(m_lo > 1.0))
    throw Error(ErrorKind::Input, "Mach number",
                fmt::format("potential flow needs M > 1 along the whole run (M = {})", m_lo));
  if (!(relative_spacing > 0))
    throw Error(ErrorKind::Internal, "mach_nodes", "relative spacing must be > 0");
  const double tol = 1e-12 * m_hi;
  if (m_hi - m_lo <= tol) return {m_lo};
  std::vector<double> base{m_lo, m_hi};
  for (double m : rows)
    if (m > m_lo + tol && m < m_hi - tol) base.push_back(m);
  std::sort(base.begin(), base.end());
  base.erase(std::unique(base.begin(), base.end(),
                         [tol](double a, double b) { return std::abs(a - b) <= tol; }),
             base.end());
  // Refine every gap: the spacing allowed at its left end is relative_spacing (M - 1); a gap
  // is cut into equal parts. Three parts at least overall, so the cubic in M has its 4 nodes.
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < base.size(); ++k) {
    const double a = base[k], b = base[k + 1];
    int parts = static_cast<int>(std::ceil((b - a) / (relative_spacing * (a - 1.0)) - 1e-9));
    parts = std::max(parts, 1);
    for (int j = 0; j < parts; ++j) out.push_back(a + (b - a) * j / parts);
  }
  out.push_back(base.back());
  while (out.size() < 4) {  // halve the widest gap
    std::size_t w = 0;
    for (std::size_t k = 1; k + 1 < out.size(); ++k)
      if (out[k + 1] - out[k] > out[w + 1] - out[w]) w = k;
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(w) + 1, 0.5 * (out[w] + out[w + 1]));
  }
  return out;
}

double trajectory_grid_spacing(double dtau, double lambda_max, double mu) {
  return aerodynamic_step(dtau, {2.0, lambda_max, mu});
}

namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kLmin = -1, kLmax = 3;    // P_l kept for l = -1..3
constexpr int kNP = kLmax - kLmin + 1;  // 5 vectors
constexpr double kGridTol = 1e-9;       // relative: a state this close to a grid point is on it

// Cubic Lagrange weights at x for the nodes x0, x0+1, x0+2, x0+3 (eq. 4.3).
std::array<double, 4> lagrange4(double x, int x0) {
  std::array<double, 4> w{};
  for (int a = 0; a < 4; ++a) {
    double v = 1.0;
    for (int b = 0; b < 4; ++b)
      if (b != a) v *= (x - (x0 + b)) / static_cast<double>(a - b);
    w[a] = v;
  }
  return w;
}

class PotentialTrajectory final : public AeroModel {
 public:
  PotentialTrajectory(MachNodeTables nodes, const TrajectoryFlowOptions& o)
      : nodes_(std::move(nodes)), opt_(o) {
    if (nodes_.mach.empty() || nodes_.mach.size() != nodes_.tables.size())
      throw Error(ErrorKind::Internal, "make_potential_trajectory", "no Mach node tables");
    const AdmittanceTable& t0 = *nodes_.tables.front();
    n_ = t0.n_modes();
    h_ = t0.spec.ds;
    rows_max_ = 0;
    for (std::size_t j = 0; j < nodes_.tables.size(); ++j) {
      const AdmittanceTable& t = *nodes_.tables[j];
      if (t.n_modes() != n_ || std::abs(t.spec.ds - h_) > 1e-12 * h_ ||
          std::abs(t.spec.mach - nodes_.mach[j]) > 1e-12 * nodes_.mach[j] ||
          (j > 0 && !(nodes_.mach[j] > nodes_.mach[j - 1])))
        throw Error(ErrorKind::Internal, "make_potential_trajectory",
                    "node tables must share modes and ds and have increasing Mach numbers");
      rows_max_ = std::max(rows_max_, t.n_steps() + 1);
    }
    if (rows_max_ < 4)
      throw Error(ErrorKind::Input, "Delta s", "the admittance tables need at least 4 rows");
    S1_ = t0.spec.mach * t0.S;  // S(M) = S(1)/M, D(M) = D(1)/M
    D1_ = t0.spec.mach * t0.D;
    // Moments kept: all the cubic across the node set has (Pmax_); used: P_ <= Pmax_, fixed by
    // the option or chosen at every refresh from the truncation estimate.
    Pmax_ = std::min<int>(3, static_cast<int>(nodes_.mach.size()) - 1);
    if (opt_.moment_order >= 0) Pmax_ = std::min(Pmax_, opt_.moment_order);
    P_ = Pmax_;
    W_ = 2 * n_;
    cap_ = rows_max_ + 8;  // samples older than every table are never kept
    for (int p = 0; p <= Pmax_; ++p) {
      B_[p].setZero(n_, static_cast<Eigen::Index>(rows_max_ + 1) * W_);
      buf_[p].assign(2 * cap_ * static_cast<std::size_t>(W_) + W_, 0.0);
      ep_[p].setZero(W_);
    }
    // H'(0), I'(0) at every node for the end correction of the memory trapezoid.
    for (const auto& t : nodes_.tables) {
      Eigen::MatrixXd dH, dI;
      kernel_slopes_at_zero(t->spec, dH, dI);
      RowMat sl(n_, 2 * n_);
      sl << dH, dI;
      slope_.push_back(std::move(sl));
    }
    for (int p = 0; p <= Pmax_; ++p) bslope_[p].setZero(n_, 2 * n_);
    raw_.assign(cap_ * 2 * static_cast<std::size_t>(n_), 0.0);
    smach_.assign(cap_, 0.0);
    erow_.assign(cap_, 0);
    xexp_.assign(cap_, 0);
    flag_.assign(cap_, 0);
    for (auto& p : Pv_) p.setZero(n_);
    x_.setZero(2 * n_);
    tmp_.setZero(n_);
  }

  std::string name() const override { return "potential"; }

  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    count_ = 0;
    head_ = 0;
    descents_ = 0;
    std::fill(flag_.begin(), flag_.end(), 0);
    J_ = -1;
    for (auto& p : Pv_) p.setZero();
    recent_.clear();
    set_ref_ = -1;
    apply_flow(flow);
  }

  void set_flow(const FlowState& flow) override { apply_flow(flow); }
  const FlowState& flow() const override { return flow_; }

  void force(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             Eigen::VectorXd& f) override {
    f.noalias() = Ks_ * q;
    f.noalias() += Cs_ * qdot;
    if (J_ < 0) return;
    const double s = recent_.back().s + (tau - recent_.back().tau) * r_;
    const double theta = snap((s - static_cast<double>(J_) * h_) / h_);
    // Grid part: P_l combined with the cubic weights in s at theta, eq. (4.3).
    const int l0 = std::clamp(static_cast<int>(std::floor(theta)) - 1, kLmin, kLmax - 3);
    const std::array<double, 4> w = lagrange4(theta, l0);
    tmp_.setZero();
    for (int a = 0; a < 4; ++a) tmp_ += w[a] * Pv_[l0 + a - kLmin];
    // Trapezoid: the newest sample carries h/2 on the grid side; the rest of [sigma_J, s] is
    // covered by the marched states since sigma_J (the current one has age 0 and H(0) = 0).
    const double a_J = theta * h_;
    double prev_age = a_J;
    const double* prev_x = newest_raw();
    double prev_m = smach_[slot(0)];
    add_kernel(a_J, prev_m, prev_x, -0.5 * h_, tmp_);
    for (std::size_t k = 0; k < recent_.size(); ++k) {
      const State& st = recent_[k];
      if (st.s <= static_cast<double>(J_) * h_ * (1 + kGridTol) + kGridTol * h_) continue;
      const double age = s - st.s;
      const double len = prev_age - age;
      add_kernel(prev_age, prev_m, prev_x, 0.5 * len, tmp_);
      add_kernel(age, st.mach, st.x.data(), 0.5 * len, tmp_);
      prev_age = age;
      prev_x = st.x.data();
      prev_m = st.mach;
    }
    add_kernel(prev_age, prev_m, prev_x, 0.5 * prev_age, tmp_);
    f.noalias() += flow_.lambda * tmp_;
  }

  void commit(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) override {
    State st;
    st.tau = tau;
    st.r = r_;
    st.mach = flow_.mach;
    st.x.resize(2 * n_);
    st.qdot = qdot;
    for (int i = 0; i < n_; ++i) {
      st.x[i] = q(i);
      st.x[n_ + i] = qdot(i) / r_;  // q_s = dq/ds
    }
    if (recent_.empty()) {
      st.s = 0.0;
      recent_.push_back(std::move(st));
      push_sample(recent_.back().x.data(), recent_.back().mach);
      return;
    }
    const State& pv = recent_.back();
    st.s = pv.s + (tau - pv.tau) * pv.r;
    // Grid points in (s_prev, s]: cubic Hermite in tau from (q, qdot) at both ends.
    for (;;) {
      const double sig = static_cast<double>(J_ + 1) * h_;
      if (sig > st.s + kGridTol * h_) break;
      const double t = std::clamp((sig - pv.s) / (st.s - pv.s), 0.0, 1.0);
      if (t > 1 - kGridTol) {
        push_sample(st.x.data(), st.mach);
        continue;
      }
      const double dt = st.tau - pv.tau;
      const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
      const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
      const double d00 = 6 * t * t - 6 * t, d10 = 3 * t * t - 4 * t + 1;
      const double d01 = -d00, d11 = 3 * t * t - 2 * t;
      const double rr = pv.r + t * (st.r - pv.r);
      for (int i = 0; i < n_; ++i) {
        const double q0 = pv.x[i], q1 = st.x[i], v0 = pv.qdot(i), v1 = st.qdot(i);
        x_(i) = h00 * q0 + h10 * dt * v0 + h01 * q1 + h11 * dt * v1;
        const double v = (d00 * q0 + d10 * dt * v0 + d01 * q1 + d11 * dt * v1) / dt;
        x_(n_ + i) = v / rr;
      }
      push_sample(x_.data(), pv.mach + t * (st.mach - pv.mach));
    }
    recent_.push_back(std::move(st));
    // Keep the marched states after the newest grid point, and the last one before it.
    while (recent_.size() > 1 &&
           recent_[1].s <= static_cast<double>(J_) * h_ * (1 + kGridTol) + kGridTol * h_)
      recent_.pop_front();
  }

  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Ks_;
    Cs = Cs_;
  }

  std::string summary() const override {
    std::string orders;
    for (int p = 0; p <= Pmax_; ++p)
      if (order_steps_[p] > 0)
        orders += fmt::format("{}{} x order {}", orders.empty() ? "" : ", ", order_steps_[p], p);
    return fmt::format(
        "potential flow along the trajectory: {} Mach nodes, s-grid {:.6g}, {} "
        "samples kept at most; {} reference Mach numbers ({})",
        nodes_.mach.size(), h_, cap_, refreshes_, orders);
  }

 private:
  struct State {
    double tau = 0, s = 0, r = 1, mach = 0;
    std::vector<double> x;  // q, q_s
    Eigen::VectorXd qdot;
  };

  static double snap(double x) {
    const double r = std::round(x);
    return std::abs(x - r) < kGridTol ? r : x;
  }

  std::size_t slot(int t) const { return (head_ / W_ + static_cast<std::size_t>(t)) % cap_; }
  const double* newest_raw() const { return raw_.data() + slot(0) * 2 * n_; }

  void apply_flow(const FlowState& flow) {
    if (!(flow.mach > 1.0))
      throw Error(ErrorKind::Input, "Mach number",
                  fmt::format("potential flow needs M > 1 (M = {})", flow.mach));
    if (flow.mach < nodes_.mach.front() * (1 - 1e-9) || flow.mach > nodes_.mach.back() * (1 + 1e-9))
      throw Error(ErrorKind::Internal, "potential trajectory",
                  fmt::format("M = {} outside the Mach nodes [{}, {}]", flow.mach,
                              nodes_.mach.front(), nodes_.mach.back()));
    flow_ = flow;
    r_ = std::sqrt(flow.lambda / flow.mu);
    if (!(r_ > 0))
      throw Error(ErrorKind::Input, "Lambda", "potential flow needs lambda > 0 and mu > 0");
    maybe_refresh(flow.mach);
    Ks_ = (flow.lambda / flow.mach) * S1_;
    Cs_ = (std::sqrt(flow.lambda * flow.mu) / flow.mach) * D1_;
    // Euler-Maclaurin end correction (as for constant flow, potential_flow.hpp): the grid
    // trapezoid (spacing h) misses (h^2/12) f'(a_J) at the newest sample's age a_J, the local
    // trapezoid over the marched states in [0, a_J] (total length < h) adds only O(h^3), so
    // int = sum + (h^2/12) (H'(0; M) q + I'(0; M) q_s) + O(h^3) with the current state and Mach
    // number; q_s = qdot / r. The slopes across the Mach nodes by the same cubic as the kernels.
    const double d = flow.mach - mref_;
    double pw = 1;
    slope_now_.setZero(n_, 2 * n_);
    for (int p = 0; p <= Pmax_; ++p, pw *= d) slope_now_ += pw * bslope_[p];
    const double c = flow.lambda * h_ * h_ / 12.0;
    Ks_ += c * slope_now_.leftCols(n_);
    Cs_ += (c / r_) * slope_now_.rightCols(n_);
  }

  // The 4 consecutive nodes around M (fewer when there are fewer nodes).
  int node_set(double m) const {
    const int N = static_cast<int>(nodes_.mach.size());
    if (N <= 4) return 0;
    const int hi = static_cast<int>(std::upper_bound(nodes_.mach.begin(), nodes_.mach.end(), m) -
                                    nodes_.mach.begin());
    return std::clamp(hi - 2, 0, N - 4);
  }

  void maybe_refresh(double m) {
    const int set = node_set(m);
    const int N = static_cast<int>(nodes_.mach.size());
    const int cnt = std::min(N, 4);
    double spacing = 0;
    if (cnt > 1) spacing = (nodes_.mach[set + cnt - 1] - nodes_.mach[set]) / (cnt - 1);
    if (set == set_ref_ && std::abs(m - mref_) <= 0.25 * spacing) return;
    set_ref_ = set;
    mref_ = cnt > 1 ? m : nodes_.mach.front();
    build_blended(set, cnt);
    // Moments of the kept samples about the new M_ref, and the P_l from scratch.
    double dmax = 0.25 * spacing;  // new samples stay this close until the next refresh
    for (int t = 0; t < count_; ++t) {
      write_entry(t);
      dmax = std::max(dmax, std::abs(smach_[slot(t)] - mref_));
    }
    // Active order: the smallest whose dropped terms sum_p>P |d|^p max|B_p| stay below
    // moment_tolerance max|B_0| for every sample until the next refresh.
    P_ = Pmax_;
    if (opt_.moment_order < 0) {
      while (P_ > 0) {
        double dropped = 0;
        for (int p = P_; p <= Pmax_; ++p) dropped += std::pow(dmax, p) * bmax_[p];
        if (dropped > opt_.moment_tolerance * bmax_[0]) break;
        --P_;
      }
    }
    ++refreshes_;
    order_steps_[P_] += 1;
    for (int l = kLmin; l <= kLmax; ++l) Pv_[l - kLmin] = convolution(l);
  }

  // B_p block(row) at row -1..rows_max-1; B_p = sum_j a_jp T_j with
  // c_j(M) = sum_p a_jp (M - M_ref)^p the Lagrange basis over the node set (eq. 4.3).
  void build_blended(int set, int cnt) {
    for (int p = 0; p <= Pmax_; ++p) B_[p].setZero(), bslope_[p].setZero();
    const int nn = n_ * n_;
    for (int j = 0; j < cnt; ++j) {
      // Coefficients of c_j(M_ref + d) in powers of d: product of (d - (m_b - M_ref))/(m_j - m_b).
      std::array<double, 4> poly{1, 0, 0, 0};
      double denom = 1;
      for (int b = 0; b < cnt; ++b) {
        if (b == j) continue;
        const double root = nodes_.mach[set + b] - mref_;
        std::array<double, 4> next{0, 0, 0, 0};
        for (int p = 0; p < 3; ++p) {
          next[p + 1] += poly[p];
          next[p] -= root * poly[p];
        }
        poly = next;
        denom *= nodes_.mach[set + j] - nodes_.mach[set + b];
      }
      const AdmittanceTable& T = *nodes_.tables[set + j];
      const int rows = T.n_steps() + 1;
      for (int p = 0; p <= Pmax_; ++p) {
        const double a = poly[p] / denom;
        if (a == 0) continue;
        bslope_[p] += a * slope_[static_cast<std::size_t>(set + j)];
        RowMat& B = B_[p];
        for (int m = 0; m < rows; ++m) {
          const double* H = T.H.data() + static_cast<std::size_t>(m) * nn;
          const double* I = T.I.data() + static_cast<std::size_t>(m) * nn;
          const Eigen::Index c0 = static_cast<Eigen::Index>(m + 1) * W_;
          for (int r = 0; r < n_; ++r)
            for (int c = 0; c < n_; ++c) {
              B(r, c0 + c) += a * H[r * n_ + c];
              B(r, c0 + n_ + c) += a * I[r * n_ + c];
            }
        }
      }
    }
    for (int p = 0; p <= Pmax_; ++p) {
      RowMat& B = B_[p];
      // Row -1 continues the cubic through rows 0..3 (the kernels are smooth at s = 0+), so
      // that the 4 nodes -1..2 interpolate ages in [0, h) like the centred nodes elsewhere.
      B.middleCols(0, W_) = 4 * B.middleCols(W_, W_) - 6 * B.middleCols(2 * W_, W_) +
                            4 * B.middleCols(3 * W_, W_) - B.middleCols(4 * W_, W_);
      bmax_[p] = B.cwiseAbs().maxCoeff();
    }
  }

  // The moments d^p u of sample t (0 = newest) in every moment ring, both copies.
  void write_entry(int t) {
    const std::size_t sl = slot(t);
    const double d = smach_[sl] - mref_;
    const double* u = raw_.data() + sl * 2 * n_;
    double pw = 1;
    for (int p = 0; p <= Pmax_; ++p) {
      double* e1 = buf_[p].data() + sl * W_;
      double* e2 = e1 + cap_ * static_cast<std::size_t>(W_);
      for (int i = 0; i < 2 * n_; ++i) e1[i] = e2[i] = pw * u[i];
      pw *= d;
    }
  }

  // Row `row` of sample t is inside the sample's own memory: row h < s_max(M_t).
  bool included(int t, int row) const { return row >= -1 && row < erow_[slot(t)]; }

  // h sum_t K[t + l] e_t over the kept samples whose row t + l is inside their own memory.
  Eigen::VectorXd convolution(int l) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n_);
    // Leading samples that are all included: one contiguous product. Without descents the
    // excluded samples are the oldest ones only, found from the old end.
    int prefix = 0;
    if (descents_ == 0) {
      prefix = count_;
      while (prefix > 0 && !included(prefix - 1, prefix - 1 + l)) --prefix;
    } else {
      while (prefix < count_ && included(prefix, prefix + l)) ++prefix;
    }
    for (int p = 0; p <= P_; ++p) {
      if (prefix > 0) {
        const Eigen::Map<const Eigen::VectorXd> win(buf_[p].data() + head_,
                                                    static_cast<Eigen::Index>(prefix) * W_);
        out.noalias() += B_[p].middleCols(static_cast<Eigen::Index>(l + 1) * W_,
                                          static_cast<Eigen::Index>(prefix) * W_) *
                         win;
      }
      for (int t = prefix; t < count_; ++t)
        if (included(t, t + l)) {
          const Eigen::Map<const Eigen::VectorXd> e(
              buf_[p].data() + head_ + static_cast<std::size_t>(t) * W_, W_);
          out.noalias() += B_[p].middleCols(static_cast<Eigen::Index>(t + l + 1) * W_, W_) * e;
        }
    }
    return h_ * out;
  }

  void push_sample(const double* x, double mach) {
    ++J_;
    // Newest first: the head moves back one entry.
    head_ = (head_ + cap_ * W_ - W_) % (cap_ * W_);
    const std::size_t sl = slot(0);
    std::copy_n(x, 2 * n_, raw_.data() + sl * 2 * n_);
    smach_[sl] = mach;
    // First row outside the sample's own memory: the smallest row with row h >= s_max.
    const double smax = admittance_memory_length(mach);
    int first_out = static_cast<int>(std::min<double>(rows_max_, std::ceil(smax / h_)));
    while (first_out > 0 && (first_out - 1) * h_ >= smax) --first_out;
    while (first_out < rows_max_ && first_out * h_ < smax) ++first_out;
    erow_[sl] = first_out;
    xexp_[sl] = J_ + first_out;  // excluded from every P_l with J + l >= J_i + e
    count_ = std::min(count_ + 1, static_cast<int>(cap_));
    flag_[sl] = count_ > 1 && xexp_[sl] < xexp_[slot(1)];
    descents_ += flag_[sl];
    write_entry(0);
    // P_l(J+1) = P_l+1(J) + h K[l] e_new (l = -1..2); P_3 from the full product.
    for (int l = kLmin; l < kLmax; ++l) {
      Pv_[l - kLmin].swap(Pv_[l + 1 - kLmin]);
      if (!included(0, l)) continue;
      for (int p = 0; p <= P_; ++p) {
        const Eigen::Map<const Eigen::VectorXd> e(buf_[p].data() + head_, W_);
        Pv_[l - kLmin].noalias() +=
            h_ * (B_[p].middleCols(static_cast<Eigen::Index>(l + 1) * W_, W_) * e);
      }
    }
    Pv_[kLmax - kLmin] = convolution(kLmax);
    // Forget samples whose age exceeds their own s_max for every row still to come.
    while (count_ > 1 && !included(count_ - 1, count_ - 2)) {
      --count_;
      if (flag_[slot(count_ - 1)]) {  // its older partner is gone
        flag_[slot(count_ - 1)] = 0;
        --descents_;
      }
    }
  }

  // out += weight * K(age; mach) x, K by the cubic in s (rows around age/h) of the blended
  // moments -- the same interpolation as the grid part.
  void add_kernel(double age, double mach, const double* x, double weight, Eigen::VectorXd& out) {
    if (weight == 0 || age <= 0) return;
    const double d = mach - mref_;
    double pw = 1;
    for (int p = 0; p <= P_; ++p) {
      for (int i = 0; i < 2 * n_; ++i) ep_[p](i) = pw * x[i];
      pw *= d;
    }
    const double xs = snap(age / h_);
    const int m0 = std::clamp(static_cast<int>(std::floor(xs)) - 1, -1, rows_max_ - 4);
    const std::array<double, 4> w = lagrange4(xs, m0);
    for (int p = 0; p <= P_; ++p)
      for (int a = 0; a < 4; ++a)
        out.noalias() +=
            (weight * w[a]) *
            (B_[p].middleCols(static_cast<Eigen::Index>(m0 + a + 1) * W_, W_) * ep_[p]);
  }

  MachNodeTables nodes_;
  TrajectoryFlowOptions opt_;
  int n_ = 0, P_ = 0, Pmax_ = 0, W_ = 0, rows_max_ = 0;
  double h_ = 0;
  Eigen::MatrixXd S1_, D1_, Ks_, Cs_;
  FlowState flow_;
  double r_ = 1;
  int set_ref_ = -1;
  double mref_ = 0;
  std::array<RowMat, 4> B_;                 // blended moment tables B_p, p <= Pmax_
  std::vector<RowMat> slope_;               // [H'(0) | I'(0)] at each Mach node
  std::array<RowMat, 4> bslope_;            // blended like B_p
  RowMat slope_now_;                        // at the current Mach number
  std::array<std::vector<double>, 4> buf_;  // moment rings d^p u, newest first, doubled
  std::array<Eigen::VectorXd, 4> ep_;       // scratch moments of one state
  std::array<double, 4> bmax_{};            // max |B_p|
  long refreshes_ = 0;
  std::array<long, 4> order_steps_{};  // refreshes that chose each order
  std::size_t cap_ = 0, head_ = 0;
  int count_ = 0;
  long J_ = -1;
  std::vector<double> raw_, smach_;
  std::vector<int> erow_, flag_;  // first row outside the memory; descent marker
  std::vector<long> xexp_;        // J at push + erow
  int descents_ = 0;              // samples newer than their neighbour yet expiring earlier
  std::array<Eigen::VectorXd, kNP> Pv_;
  Eigen::VectorXd x_, tmp_;
  std::deque<State> recent_;
};

}  // namespace

// The Mach expansion has the terms p = 0..3 (the exact cubic across four nodes); the adaptive
// order compares the dropped terms with a relative tolerance, which must be positive.
void TrajectoryFlowOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (moment_order < -1 || moment_order > 3)
    bad("moment_order", fmt::format("must be -1 (adaptive) or 0..3 (got {})", moment_order));
  if (!(std::isfinite(moment_tolerance) && moment_tolerance > 0))
    bad("moment_tolerance", fmt::format("must be finite and > 0 (got {})", moment_tolerance));
}

std::unique_ptr<AeroModel> make_potential_trajectory(MachNodeTables nodes,
                                                     const TrajectoryFlowOptions& options) {
  options.validate();
  return std::make_unique<PotentialTrajectory>(std::move(nodes), options);
}

}  // namespace taifun::aero
