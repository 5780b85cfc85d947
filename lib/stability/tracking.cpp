#include "stability/tracking.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/linalg.hpp"

namespace taifun::stability {

using cd = std::complex<double>;

namespace {

// A scout whose iterate comes this close (relative, with MAC > 0.999) to a held root is
// abandoned: it halves the scouts' Newton iterations; the held test after convergence is 1e-6,
// and the boundaries of tests/stability_pmethod_test.cpp are unchanged to 10 digits.
constexpr double kScoutAbandon = 1e-5;
// Damping ratio -Re p / |p| above which a root found from an extra scout start
// (TrackOptions::scout_frequencies) is not made a branch.
constexpr double kScoutDamping = 0.3;

struct Root {
  cd p;
  Eigen::VectorXcd x;
};

struct Point {
  double lambda = 0;
  std::vector<Root> r;
};

// Eigen's PartialPivLU (3.4: the unblocked LU for n <= 16, then its two triangular solves),
// step by step the same operations on the same expression types, so the factors and the
// solution are bit-identical (the exact-coalescence map test, StabilityBoundaryMap, is
// sensitive to the last bit; a differently ordered LU lost a branch there), with two costs
// removed: Eigen picks each pivot by std::abs (hypot) of every candidate and computes the
// matrix's L1 norm (for rcond, not used here) by |.| of every entry, 260 hypot calls per 13 x 13
// factorization, about 12 % of the appendix D p-method. Here the pivot is found by |.|^2 and
// only candidates within 1e-12 (relative) of the largest |.|^2 are ranked by std::abs, in
// Eigen's order (the first largest wins): hypot's error is below 1 ulp, so no entry outside
// that band can have the largest |.|, and the pivot is Eigen's.
class SmallLU {
 public:
  void compute(const Eigen::MatrixXcd& A) {
    lu_ = A;
    const Eigen::Index rows = lu_.rows(), cols = lu_.cols(), size = std::min(rows, cols);
    tr_.resize(size);
    Eigen::Ref<Eigen::MatrixXcd> lu(lu_);
    for (Eigen::Index k = 0; k < size; ++k) {
      const int rrows = static_cast<int>(rows - k - 1);
      const Eigen::Index piv = pivot(lu, k);
      tr_[k] = piv;
      if (lu.coeff(piv, k) != std::complex<double>(0.0)) {
        if (k != piv) lu.row(k).swap(lu.row(piv));
        lu.col(k).tail(Eigen::fix<Eigen::Dynamic>(rrows)) /= lu.coeff(k, k);
      }
      // The rank-1 update of the trailing block, column by column as Eigen's outer product
      // does it (d -= r_j l_i with (a + ib)(c + id) = (ac - bd) + i(ad + bc), no FMA in this
      // build: the same roundings), written out: Eigen's expression machinery per column was
      // 8 % of the p-method.
      std::complex<double>* a = lu_.data();
      for (Eigen::Index j = k + 1; j < cols; ++j) {
        const double rr = a[k + j * rows].real(), ri = a[k + j * rows].imag();
        for (Eigen::Index i = k + 1; i < rows; ++i) {
          const double lr = a[i + k * rows].real(), li = a[i + k * rows].imag();
          const double pr = rr * lr - ri * li, pi = rr * li + ri * lr;
          a[i + j * rows] =
              std::complex<double>(a[i + j * rows].real() - pr, a[i + j * rows].imag() - pi);
        }
      }
    }
  }
  // dst = A^{-1} rhs (Eigen's _solve_impl: P rhs, then L, then U).
  void solve(const Eigen::VectorXcd& rhs, Eigen::VectorXcd& dst) const {
    dst = rhs;
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(tr_.size()); ++k)
      if (tr_[k] != k) std::swap(dst(k), dst(tr_[k]));
    lu_.triangularView<Eigen::UnitLower>().solveInPlace(dst);
    lu_.triangularView<Eigen::Upper>().solveInPlace(dst);
  }

 private:
  static Eigen::Index pivot(const Eigen::Ref<Eigen::MatrixXcd>& lu, Eigen::Index k) {
    const Eigen::Index rows = lu.rows();
    double big2 = -1;
    bool finite = true;
    for (Eigen::Index i = k; i < rows; ++i) {
      const double a2 = std::norm(lu.coeff(i, k));
      finite = finite && std::isfinite(a2);
      big2 = std::max(big2, a2);
    }
    // Eigen's rule: the first entry whose std::abs is the largest (strict >), over all
    // candidates where an |.|^2 is not finite (overflow or NaN), else over the band.
    const double band = finite ? (1.0 - 1e-12) * big2 : -1.0;
    Eigen::Index best = -1;
    double res = 0;
    for (Eigen::Index i = k; i < rows; ++i) {
      if (finite && !(std::norm(lu.coeff(i, k)) >= band)) continue;
      const double a = std::abs(lu.coeff(i, k));
      if (best < 0 || a > res) res = a, best = i;
    }
    return best;
  }
  Eigen::MatrixXcd lu_;
  std::vector<Eigen::Index> tr_;
};

// Newton's method on [T(p) x; v^H x - 1] = 0 from r (v = the starting vector, scaled so that
// v^H x0 = 1). Returns the iterations used, or -1 when it did not converge in max_it, or -2
// when `abandon` (if given) says so after an iteration.
int newton(const Characteristic& T, double lambda, Root& r, int max_it,
           const std::function<bool(const Root&)>& abandon = {}) {
  const Eigen::Index n = r.x.size();
  const Eigen::VectorXcd v = r.x / r.x.squaredNorm();
  Eigen::MatrixXcd A, dA, J(n + 1, n + 1);
  Eigen::VectorXcd rhs(n + 1), d(n + 1);
  SmallLU lu;  // reused: no allocation per iteration
  for (int it = 1; it <= max_it; ++it) {
    T(lambda, r.p, A, dA);
    J.topLeftCorner(n, n) = A;
    J.topRightCorner(n, 1) = dA * r.x;
    J.bottomLeftCorner(1, n) = v.adjoint();
    J(n, n) = 0.0;
    rhs.head(n) = -A * r.x;
    rhs(n) = 1.0 - v.dot(r.x);
    lu.compute(J);
    lu.solve(rhs, d);
    r.x += d.head(n);
    r.p += d(n);
    if (!std::isfinite(std::abs(r.p)) || !r.x.allFinite()) return -1;
    // The update just applied converges quadratically: its size bounds the error before it,
    // so the remaining error is of the order of its square.
    // Not stopped earlier on an estimate of the remaining error (the quadratic model): at
    // M = 1.05 (2-D pinned, 8 modes) the last digits of the roots decide which root of the
    // aerodynamic memory a scout finds first, and the onset changed (20.09 -> 271.6).
    if (std::abs(d(n)) <= 1e-10 * std::max(1.0, std::abs(r.p)) &&
        d.head(n).norm() <= 1e-8 * r.x.norm())
      return it;
    if (abandon && abandon(r)) return -2;
  }
  return -1;
}

Root lerp(const Root& a, const Root& b, double t) {
  return Root{a.p + t * (b.p - a.p), a.x + t * (b.x - a.x)};
}

}  // namespace

double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double na = a.squaredNorm(), nb = b.squaredNorm();
  if (!(na > 0) || !(nb > 0)) return 0.0;
  return std::norm(a.dot(b)) / (na * nb);
}

Eigen::VectorXcd normalize_mode(const Eigen::VectorXcd& x) {
  Eigen::Index k = 0;
  x.cwiseAbs().maxCoeff(&k);
  if (x(k) == cd(0)) return x;
  return x / x(k);
}

// The rules the tracker needs: a positive start (the steps are in log lambda), finite limits
// (the continuation runs until it reaches them), a step factor > 1 and a tolerance the
// Illinois refinement can meet.
void TrackOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (!(std::isfinite(lambda_start) && lambda_start > 0))
    bad("lambda_start", fmt::format("must be finite and > 0 (got {})", lambda_start));
  if (!(std::isfinite(lambda_limit) && lambda_limit > lambda_start))
    bad("lambda_limit",
        fmt::format("must be finite and > lambda_start = {} (got {})", lambda_start, lambda_limit));
  if (!std::isfinite(onset_from))
    bad("onset_from", fmt::format("must be finite (got {})", onset_from));
  if (!(std::isfinite(max_factor) && max_factor > 1))
    bad("max_factor", fmt::format("must be finite and > 1 (got {})", max_factor));
  if (!(rel_tolerance > 0 && rel_tolerance < 1))
    bad("rel_tolerance", fmt::format("must lie in (0, 1) (got {})", rel_tolerance));
  for (std::size_t k = 0; k < locus.size(); ++k)
    if (!std::isfinite(locus[k]))
      bad("locus", fmt::format("must be finite (value {}: {})", k + 1, locus[k]));
}

FlutterResult track_roots(const Characteristic& T_in, const Eigen::VectorXd& omega,
                          const Eigen::MatrixXd& phi, const TrackOptions& o) {
  const int nstruct = static_cast<int>(omega.size());
  int n = nstruct;  // grows when a scout finds a root no branch holds
  FlutterResult res;
  const Characteristic T = [&](double lambda, cd p, Eigen::MatrixXcd& A, Eigen::MatrixXcd& dA) {
    ++res.evaluations;
    T_in(lambda, p, A, dA);
  };
  o.validate();
  // "Growing" beyond a relative noise floor: an undamped system has Re p = 0 to round-off.
  const double floor = 1e-9 * std::max(1.0, omega.maxCoeff());
  const double from = std::max(o.onset_from, o.lambda_start);

  // The start: each branch from (i omega_k, phi_k).
  Point cur;
  cur.lambda = o.lambda_start;
  for (int k = 0; k < nstruct; ++k) {
    Root r{cd(0.0, omega(k)), phi.col(k).cast<cd>()};
    int it = newton(T, cur.lambda, r, 50);
    if (it < 0)
      throw Error(ErrorKind::Numeric, "p-method",
                  fmt::format("the root of mode {} did not converge at lambda = {} (start "
                              "lower: --lambda-start)",
                              k + 1, cur.lambda));
    res.newton_iterations += it;
    cur.r.push_back(r);
  }
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < k; ++j)
      if (std::abs(cur.r[k].p - cur.r[j].p) <= 1e-6 * std::abs(cur.r[k].p))
        throw Error(ErrorKind::Numeric, "p-method",
                    fmt::format("modes {} and {} converged to the same root at lambda = {} "
                                "(start lower: --lambda-start)",
                                j + 1, k + 1, cur.lambda));

  auto record = [&](const Point& pt) {
    res.locus.lambda.push_back(pt.lambda);
    std::vector<cd> ps;
    for (const Root& r : pt.r) ps.push_back(r.p);
    res.locus.p.push_back(ps);
  };
  std::vector<double> grid = o.locus;
  std::sort(grid.begin(), grid.end());
  std::size_t next_grid = 0;
  while (next_grid < grid.size() && grid[next_grid] < cur.lambda * (1 - 1e-12)) ++next_grid;
  if (next_grid < grid.size() && std::abs(grid[next_grid] - cur.lambda) <= 1e-12 * cur.lambda) {
    record(cur);
    ++next_grid;
  }
  if (grid.empty()) record(cur);

  auto growing = [&](const Point& pt, int* which) {
    double g = -1e300;
    for (int k = 0; k < n; ++k)
      if (pt.r[k].p.real() - floor > g) g = pt.r[k].p.real() - floor, *which = k;
    return g > 0;
  };
  auto set_onset = [&](double lambda, int b, const Root& r, std::vector<Root> all) {
    res.found = true;
    res.lambda_crit = lambda;
    res.branch = b;
    res.p = r.p;
    res.frequency = std::abs(r.p.imag());
    res.mode = normalize_mode(r.x);
    res.roots.clear();
    for (const Root& a : all) res.roots.push_back(a.p);
  };
  if (cur.lambda >= from * (1 - 1e-12)) {
    int b = -1;
    if (growing(cur, &b)) {
      set_onset(cur.lambda, b, cur.r[b], cur.r);
      res.unstable_at_start = true;
      if (o.stop_at_onset && next_grid >= grid.size()) return res;
    }
  }

  Point prev;
  bool have_prev = false;
  // hmin: at an exceptional point (exact coalescence, mu = 0) two branches meet and no step
  // separates them; below hmin the step is accepted as it is and counted as a failure.
  const double hmax = std::log(o.max_factor), hmin = 1e-7;
  double h = 0.25 * hmax;  // step in log lambda
  const double end_lambda =
      (o.stop_at_onset || grid.empty()) ? o.lambda_limit : std::min(o.lambda_limit, grid.back());
  while (cur.lambda < end_lambda * (1 - 1e-12)) {
    // Next lambda: the step, cut at the forced points (onset_from, the locus, the limit).
    double target = cur.lambda * std::exp(h);
    bool forced = false;
    auto cut = [&](double x) {
      if (x > cur.lambda * (1 + 1e-12) && x <= target) target = x, forced = true;
    };
    cut(end_lambda);
    if (from > cur.lambda) cut(from);
    if (next_grid < grid.size()) cut(grid[next_grid]);
    const double step = std::log(target / cur.lambda);
    // Predictor: secant through the last two accepted points (in log lambda).
    std::vector<Root> pred = cur.r;
    if (have_prev) {
      const double t = step / std::log(cur.lambda / prev.lambda);
      for (int k = 0; k < n; ++k) pred[k] = lerp(cur.r[k], prev.r[k], -t);
    }
    // Corrector and the branch-safety checks.
    Point nxt;
    nxt.lambda = target;
    bool ok = true;
    int worst = 0, its = 0;
    auto taken = [&](const Root& r, int k) {
      for (int j = 0; j < k; ++j)
        if (std::abs(r.p - nxt.r[j].p) <= 1e-6 * std::abs(r.p) && mac(r.x, nxt.r[j].x) > 0.99)
          return true;
      return false;
    };
    for (int k = 0; k < n && ok; ++k) {
      Root r = pred[k];
      const int it = newton(T, target, r, 8);
      if (it < 0) {
        ok = false;
        break;
      }
      its += it;
      worst = std::max(worst, it);
      double dmin = 1e300;
      for (int j = 0; j < n; ++j)
        if (j != k) dmin = std::min(dmin, std::abs(pred[k].p - pred[j].p));
      // Two branches about to meet (an exceptional point: exact coalescence): their identity
      // is ambiguous by nature, the continuity checks cannot hold, distinctness must.
      const bool meeting = dmin <= 1e-3 * std::abs(pred[k].p);
      if (meeting && taken(r, k)) {
        // Newton went to the root an earlier branch holds: the other root nearby is an
        // eigenvalue of the local pencil T(p0) + mu T'(p0).
        Eigen::MatrixXcd A, dA;
        T(target, pred[k].p, A, dA);
        const linalg::ComplexEigen es = linalg::complex_eigen(-dA.partialPivLu().solve(A));
        std::vector<int> order(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) order[i] = i;
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return std::abs(es.values(a)) < std::abs(es.values(b)); });
        for (int c = 0; c < std::min(n, 4); ++c) {
          Root alt{pred[k].p + es.values(order[c]), es.vectors.col(order[c])};
          if (newton(T, target, alt, 20) >= 0 && !taken(alt, k) &&
              std::abs(alt.p - pred[k].p) <= 0.1 * std::abs(pred[k].p)) {
            r = alt;
            break;
          }
        }
      }
      const double corr = std::abs(r.p - pred[k].p);
      if (!meeting && !(corr <= 0.25 * dmin || corr <= 1e-7 * std::abs(pred[k].p))) ok = false;
      if (!meeting && mac(r.x, pred[k].x) < 0.9) ok = false;
      if (taken(r, k)) ok = false;
      nxt.r.push_back(r);
    }
    res.newton_iterations += its;
    if (!ok && step > hmin) {
      ++res.rejected;
      h = 0.5 * step;
      continue;
    }
    if (!ok) {
      // At the smallest step: accept what converged, count the failure; a structural branch
      // whose Newton iteration did not converge even there cannot be followed. A root the
      // scouts added is dropped instead (the appendix C panel at M = 1.10: a memory root
      // found at lambda 3.2, where the memory's roots crowd near p = 0): the scouts find it
      // again where it can be followed, and its growth is checked from there.
      if (static_cast<int>(nxt.r.size()) < n) {
        nxt.r.resize(n);
        std::vector<int> lost;
        for (int k = 0; k < n; ++k) {
          Root r = pred[k];
          if (newton(T, target, r, 50) < 0) {
            if (k < nstruct)
              throw Error(ErrorKind::Numeric, "p-method",
                          fmt::format("branch {} lost at lambda = {}", k + 1, target));
            lost.push_back(k);
            continue;
          }
          nxt.r[k] = r;
        }
        for (auto it = lost.rbegin(); it != lost.rend(); ++it) {
          const auto k = static_cast<std::size_t>(*it);
          nxt.r.erase(nxt.r.begin() + *it);
          cur.r.erase(cur.r.begin() + *it);
          if (prev.r.size() > k) prev.r.erase(prev.r.begin() + *it);
          res.found_by_scout.erase(res.found_by_scout.begin() + (*it - nstruct));
          --n;
          ++res.dropped;
        }
      }
      ++res.failures;
    }
    const bool failed_step = !ok;
    ++res.steps;
    // Scouts: the characteristic equation of potential flow is transcendental and has roots
    // that are no structural branch (they come from the aerodynamic memory; the transonic
    // dip's single-mode flutter is one). At every step Newton's method is started from each
    // (i omega_k, phi_k) at the new lambda; a root that no branch holds becomes a new branch,
    // continued back to the previous lambda so that its growth rate is known on the step.
    const long before_scouts = res.evaluations;
    for (int k = 0; k < nstruct && o.scouts; ++k) {
      // From each natural frequency and 0.7 of it, and (with mode 1's shape) from the
      // frequencies TrackOptions::scout_frequencies gives at this lambda.
      std::vector<double> starts{omega(k), 0.7 * omega(k)};
      if (k == 0 && o.scout_frequencies)
        for (double w : o.scout_frequencies(nxt.lambda)) starts.push_back(w);
      for (std::size_t si = 0; si < starts.size(); ++si) {
        const double w0 = starts[si];
        const bool extra = si >= 2;
        Root sc{cd(0.0, w0), phi.col(k).cast<cd>()};
        // Most scouts run into a root a branch already holds: once an iterate is that close
        // to a held root (and its mode), Newton's quadratic convergence would only confirm it.
        // The same one iteration earlier when the iterates approach that root quadratically
        // (distance d_k <= d_{k-1} / 10) and the quadratic model, d_{k+1} ~ d_k^3 / d_{k-1}^2,
        // puts the next iterate that close: the scouts from 0.7 i omega_k then take 2 instead
        // of 3 iterations (appendix D: 838 -> 690 evaluations, every boundary of the tests and the
        // benchmark unchanged to 1e-15).
        double d_prev = -1;
        int j_prev = -1;
        auto onto_held = [&](const Root& it) {
          int j = -1;
          double d = 1e300;
          for (int i = 0; i < static_cast<int>(nxt.r.size()); ++i) {
            const double di = std::abs(it.p - nxt.r[i].p) / std::abs(it.p);
            if (di < d && mac(it.x, nxt.r[i].x) > 0.999) d = di, j = i;
          }
          const bool quadratic = j >= 0 && j == j_prev && d <= 0.1 * d_prev &&
                                 d * d * d <= kScoutAbandon * d_prev * d_prev;
          d_prev = d;
          j_prev = j;
          return j >= 0 && (d <= kScoutAbandon || (quadratic && !o.confirm_convergence));
        };
        if (newton(T, nxt.lambda, sc, 30, onto_held) < 0 || !(sc.p.imag() > 0)) continue;
        // From the extra starts near p = 0 Newton also reaches the memory's strongly damped
        // roots, which crowd there and cannot be followed (the appendix C panel at M = 1.10:
        // 37 steps accepted at the smallest step): only a lightly damped root (damping ratio
        // below kScoutDamping) becomes a branch; one that nears the axis is found then.
        if (extra && -sc.p.real() > kScoutDamping * std::abs(sc.p)) continue;
        bool held = false;
        for (const Root& r : nxt.r)
          if (std::abs(sc.p - r.p) <= 1e-6 * std::abs(sc.p)) held = true;
        if (held) continue;
        // Back along the step in 8 parts; where that fails, the root is taken as found at
        // nxt only (its growth then counts from nxt on).
        Root back = sc;
        bool ok_back = true;
        for (int i = 1; i <= 8 && ok_back; ++i) {
          const double l = nxt.lambda * std::pow(cur.lambda / nxt.lambda, i / 8.0);
          ok_back = newton(T, l, back, 30) >= 0;
        }
        ++n;
        nxt.r.push_back(sc);
        cur.r.push_back(ok_back ? back : sc);
        prev.r.push_back(ok_back ? back : sc);
        if (!ok_back) ++res.failures;
        res.found_by_scout.push_back(k);
      }
    }
    res.scout_evaluations += res.evaluations - before_scouts;
    // Onset: the first sign change of a branch's growth rate inside this step.
    const bool searching = !res.found && cur.lambda >= from * (1 - 1e-12);
    if (searching) {
      double best = 1e300;
      int bb = -1;
      Root br;
      for (int k = 0; k < n; ++k) {
        const double ga = cur.r[k].p.real() - floor, gb = nxt.r[k].p.real() - floor;
        if (!(ga <= 0 && gb > 0)) continue;
        // Illinois (bracketed secant) in u = log lambda on this branch alone.
        double ua = std::log(cur.lambda), ub = std::log(nxt.lambda), fa = ga, fb = gb;
        Root ra = cur.r[k], rb = nxt.r[k], rm = rb;
        double um = ub;
        int side = 0;
        for (int it = 0; it < 60 && ub - ua > o.rel_tolerance; ++it) {
          um = ub - fb * (ub - ua) / (fb - fa);
          if (!(um > ua && um < ub)) um = 0.5 * (ua + ub);
          const double t = (um - std::log(cur.lambda)) / (std::log(nxt.lambda / cur.lambda));
          rm = lerp(cur.r[k], nxt.r[k], t);
          if (newton(T, std::exp(um), rm, 30) < 0) {  // keep the bracket: bisect instead
            um = 0.5 * (ua + ub);
            rm = lerp(cur.r[k], nxt.r[k],
                      (um - std::log(cur.lambda)) / std::log(nxt.lambda / cur.lambda));
            newton(T, std::exp(um), rm, 50);
          }
          const double fm = rm.p.real() - floor;
          if (fm > 0) {
            ub = um, fb = fm, rb = rm;
            if (side == 1) fa *= 0.5;
            side = 1;
          } else {
            ua = um, fa = fm, ra = rm;
            if (side == -1) fb *= 0.5;
            side = -1;
          }
          if (std::abs(fm) <= 1e-14 * std::abs(rm.p)) break;
        }
        const double lc = std::exp(um);
        if (lc < best) best = lc, bb = k, br = rm;
      }
      if (bb >= 0) {
        std::vector<Root> all(n);
        const double t = std::log(best / cur.lambda) / std::log(nxt.lambda / cur.lambda);
        for (int k = 0; k < n; ++k) {
          if (k == bb) {
            all[k] = br;
            continue;
          }
          all[k] = lerp(cur.r[k], nxt.r[k], t);
          if (newton(T, best, all[k], 30) < 0) all[k] = lerp(cur.r[k], nxt.r[k], t);
        }
        set_onset(best, bb, br, all);
        if (grid.empty()) {
          Point at;
          at.lambda = best;
          at.r = all;
          record(at);
        }
      } else if (nxt.lambda >= from * (1 - 1e-12) && cur.lambda < from * (1 - 1e-12)) {
        int b = -1;
        if (growing(nxt, &b)) set_onset(nxt.lambda, b, nxt.r[b], nxt.r);
      }
    } else if (!res.found && nxt.lambda >= from * (1 - 1e-12)) {
      int b = -1;
      if (growing(nxt, &b)) set_onset(nxt.lambda, b, nxt.r[b], nxt.r);
    }
    if (grid.empty() && !res.found) record(nxt);
    if (next_grid < grid.size() && std::abs(grid[next_grid] - nxt.lambda) <= 1e-12 * nxt.lambda) {
      record(nxt);
      ++next_grid;
    }
    prev = cur;
    cur = nxt;
    have_prev = true;
    if (res.found && o.stop_at_onset && next_grid >= grid.size()) break;
    // Step control: easy steps grow, hard ones shrink; a step cut at a forced point keeps h.
    if (failed_step) {
      h = std::max(h, 1e-3);  // past the meeting point: leave it with a normal step
    } else if (!forced || step >= h) {
      // From a secant prediction Newton needs about 3-4 iterations to 1e-10 (quadratic).
      if (worst <= 4)
        h = std::min(hmax, 2.0 * step);
      else if (worst >= 7)
        h = 0.7 * step;
      else
        h = step;
    }
  }
  if (!res.found) {
    res.roots.clear();
    for (const Root& r : cur.r) res.roots.push_back(r.p);
  }
  return res;
}

}  // namespace taifun::stability
