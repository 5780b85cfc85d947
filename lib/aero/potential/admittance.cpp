#include "aero/potential/admittance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

#include "aero/flow_direction.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"

namespace taifun::aero {

namespace {
constexpr double kPi = std::numbers::pi;
using modes::GaussRule;
using potential_detail::FamilyCorrelation;

std::string num(double x) { return std::to_string(x); }

// Per-thread scratch space of the kernel evaluation.
struct Workspace {
  std::vector<double> csx, snx, csy, sny;
  std::vector<double> cx0, cx1, cx2;  // nx*nx, index mi*nx + mj
  std::vector<double> sy, ay;         // ny*ny, index ni*ny + nj
  std::vector<double> cy0, cy1, cy2;  // ny*ny, index ni*ny + nj (yawed flow)
  // The trig tables up to wave numbers kx, ky and the streamwise correlations of nx modes.
  void size(int kx, int ky, int nx) {
    csx.resize(kx + 1);
    snx.resize(kx + 1);
    csy.resize(ky + 1);
    sny.resize(ky + 1);
    cx0.resize(nx * nx);
    cx1.resize(nx * nx);
    cx2.resize(nx * nx);
  }
  std::map<int, GaussRule> rules;
  const GaussRule& rule(int n) {
    auto it = rules.find(n);
    if (it == rules.end()) it = rules.emplace(n, modes::gauss_legendre(n)).first;
    return it->second;
  }
};

}  // namespace

double admittance_memory_length(double mach) {
  if (!(mach > 1.0))
    throw Error(ErrorKind::Input, "admittance", "Mach number must be > 1, got " + num(mach));
  return mach / (mach - 1.0);
}

double admittance_rows(double mach, double ds, int nsteps) {
  if (nsteps > 0) return nsteps;
  return std::ceil(admittance_memory_length(mach) / ds * (1.0 - 1e-14));
}

// eq. (Y7) of docs/potential-flow.md: the ring (centre s e, e = (|cos L|, |sin L|) by the
// panel's symmetry, radius s/M, lengths in units of a) leaves the rectangle R = [-1, 1] x
// [-1/r, 1/r] of the offsets where both correlations are non-zero when dist(s e, R) = s/M.
// The disc never holds the origin (s/M < s), so the circle misses R exactly when the disc
// does; g(s) = dist(s e, R) - s/M is convex, < 0 just after s = 0 and > 0 beyond
// s = sqrt(1 + 1/r^2) M/(M - 1): one root, found by bisection to round-off.
double admittance_memory_length(const AdmittanceSpec& spec) {
  const double m = spec.mach;
  const double smax0 = admittance_memory_length(m);
  const FlowDirection d = flow_direction(spec.flow_angle);
  if (d.streamwise() || !(spec.aspect_ratio > 0.0)) return smax0;
  const double ex = std::abs(d.c), ey = std::abs(d.s), hy = 1.0 / spec.aspect_ratio;
  auto g = [&](double t) {
    return std::hypot(std::max(0.0, t * ex - 1.0), std::max(0.0, t * ey - hy)) - t / m;
  };
  double lo = 0.0, hi = std::sqrt(1.0 + hy * hy) * smax0 * (1.0 + 1e-12);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < 0.0 ? lo : hi) = mid;
  }
  return hi;
}

double admittance_rows(const AdmittanceSpec& spec) {
  if (spec.nsteps > 0) return spec.nsteps;
  return std::ceil(admittance_memory_length(spec) / spec.ds * (1.0 - 1e-14));
}

// Every member of the spec is in its field list (a new one must be added there): the basis,
// mach, ds, nsteps; and of the accuracy options min_points, points_per_radian, max_points
// (threads changes no value).
static_assert(modes::field_count<AdmittanceSpec>() == 5, "a field of AdmittanceSpec is missing "
              "from admittance_fields()");
static_assert(modes::field_count<modes::Basis>() == 6, "a field of modes::Basis is missing from "
              "modes::basis_fields()");
static_assert(modes::field_count<AccuracyOptions>() == 4, "a field of AccuracyOptions is missing "
              "from accuracy_fields() (or is one, like threads, that changes no value)");

const std::vector<modes::SpecField<AdmittanceSpec>>& admittance_fields() {
  using modes::FieldRole;
  static const std::vector<modes::SpecField<AdmittanceSpec>> fields = [] {
    std::vector<modes::SpecField<AdmittanceSpec>> f = {
        {"mach", "Mach number", FieldRole::Identity, &AdmittanceSpec::mach},
        {"flow_angle", "flow angle", FieldRole::Identity, &AdmittanceSpec::flow_angle, true}};
    for (const auto& b : modes::basis_fields<AdmittanceSpec>()) f.push_back(b);
    f.push_back({"ds", "ds", FieldRole::Resolution, &AdmittanceSpec::ds});
    f.push_back({"nsteps", "steps", FieldRole::Resolution, &AdmittanceSpec::nsteps});
    return f;
  }();
  return fields;
}

const std::vector<modes::SpecField<AccuracyOptions>>& accuracy_fields() {
  using modes::FieldRole;
  static const std::vector<modes::SpecField<AccuracyOptions>> fields = {
      {"min_points", "min_points", FieldRole::Resolution, &AccuracyOptions::min_points},
      {"points_per_radian", "points_per_radian", FieldRole::Resolution,
       &AccuracyOptions::points_per_radian},
      {"max_points", "max_points", FieldRole::Resolution, &AccuracyOptions::max_points}};
  return fields;
}

std::string admittance_identity(const AdmittanceSpec& spec) {
  return modes::fields_text(admittance_fields(), spec, {modes::FieldRole::Identity});
}

void validate(const AdmittanceSpec& sp) {
  flow_direction(sp.flow_angle);  // Error(Input, "Flow angle") outside [-90, 90]
  if (sp.flow_angle != 0.0 && sp.aspect_ratio == 0.0)
    throw Error(ErrorKind::Input, "Flow angle",
                fmt::format("must be 0 for the 2-D panel (aspect ratio 0) with potential flow "
                            "(got {}): the yawed infinite strip is the 2-D flow of the normal "
                            "Mach number M cos L, which these kernels do not model",
                            sp.flow_angle));
  const double smax = admittance_memory_length(sp);
  if (!(sp.aspect_ratio >= 0.0) || !std::isfinite(sp.aspect_ratio))
    throw Error(ErrorKind::Input, "admittance", "aspect ratio a/b must be >= 0");
  if (sp.modes_x < 1 || sp.modes_y < 1)
    throw Error(ErrorKind::Input, "admittance", "nx and ny must be >= 1");
  if (sp.aspect_ratio == 0.0 && sp.modes_y != 1)
    throw Error(ErrorKind::Input, "admittance",
                "aspect ratio 0 (2-D panel) needs ny == 1, got ny = " + std::to_string(sp.modes_y));
  if (!(sp.ds > 0.0) || !std::isfinite(sp.ds))
    throw Error(ErrorKind::Input, "admittance", "ds must be > 0");
  if (sp.nsteps < 0) throw Error(ErrorKind::Input, "admittance", "nsteps must be >= 0");
  if (sp.nsteps > 0 && sp.nsteps * sp.ds < smax * (1.0 - 1e-12))
    throw Error(ErrorKind::Input, "admittance",
                "nsteps*ds = " + num(sp.nsteps * sp.ds) + " does not reach s_max = M/(M-1) = " +
                    num(smax) + " (the memory would be truncated)");
}

void piston_matrices(const AdmittanceSpec& sp, Eigen::MatrixXd& S, Eigen::MatrixXd& D) {
  validate(sp);
  auto gram = [&](const modes::Family& f, int n, bool slope) {
    // G(i, j) = int X_i^(slope) X_j over [0,1]; integrand is a trig polynomial of degree
    // <= 2(n+1) pi (elastic: 2 kElasticSines pi): a 4n+40 point Gauss rule is exact to round-off.
    const GaussRule g = modes::gauss_legendre(4 * modes::quadrature_index(f, n) + 40);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
    std::vector<double> fj(static_cast<std::size_t>(n));  // X_j(xi), each mode once per node
    for (std::size_t q = 0; q < g.x.size(); ++q) {
      const double xi = 0.5 * (g.x[q] + 1.0), w = 0.5 * g.w[q];
      for (int j = 0; j < n; ++j) fj[static_cast<std::size_t>(j)] = modes::eval(f, j + 1, xi);
      for (int i = 0; i < n; ++i) {
        const double fi = modes::eval(f, i + 1, xi, slope ? 1 : 0);
        for (int j = 0; j < n; ++j) G(i, j) += w * fi * fj[static_cast<std::size_t>(j)];
      }
    }
    return G;
  };
  const Eigen::MatrixXd Ax = gram(modes::family_x(sp), sp.modes_x, true);  // int X_i' X_j
  const Eigen::MatrixXd Bx = gram(modes::family_x(sp), sp.modes_x, false);
  const Eigen::MatrixXd By = sp.aspect_ratio == 0.0
                                 ? Eigen::MatrixXd::Ones(1, 1)
                                 : gram(modes::family_y(sp), sp.modes_y, false);
  const int n = sp.modes_x * sp.modes_y;
  S.setZero(n, n);
  D.setZero(n, n);
  const FlowDirection dir = flow_direction(sp.flow_angle);
  if (!dir.streamwise()) {
    // eq. (Y4): S_ji = (1/M) int psi_j (cos L psi_i,xi + r sin L psi_i,eta); validate refused
    // the 2-D panel.
    const Eigen::MatrixXd Ay = gram(modes::family_y(sp), sp.modes_y, true);  // Ay(i, j) = int Y_i' Y_j
    const double ce = dir.c, se = sp.aspect_ratio * dir.s;
    for (int nj = 0; nj < sp.modes_y; ++nj)
      for (int mj = 0; mj < sp.modes_x; ++mj)
        for (int ni = 0; ni < sp.modes_y; ++ni)
          for (int mi = 0; mi < sp.modes_x; ++mi) {
            const int J = nj * sp.modes_x + mj, I = ni * sp.modes_x + mi;
            S(J, I) = (ce * Ax(mi, mj) * By(ni, nj) + se * Bx(mi, mj) * Ay(ni, nj)) / sp.mach;
            D(J, I) = Bx(mi, mj) * By(ni, nj) / sp.mach;
          }
    return;
  }
  for (int nj = 0; nj < sp.modes_y; ++nj)
    for (int mj = 0; mj < sp.modes_x; ++mj)
      for (int ni = 0; ni < sp.modes_y; ++ni)
        for (int mi = 0; mi < sp.modes_x; ++mi) {
          const int J = nj * sp.modes_x + mj, I = ni * sp.modes_x + mi;
          S(J, I) = Ax(mi, mj) * By(ni, nj) / sp.mach;
          D(J, I) = Bx(mi, mj) * By(ni, nj) / sp.mach;
        }
}

// n = min_points + ceil(points_per_radian * phase) nodes, capped at max_points: at least one
// node, a finite non-negative density and a cap not below the minimum; threads 0 = all cores.
// The subjects are taifun-admittance's options, which set these fields.
void AccuracyOptions::validate() const {
  auto bad = [](const char* field, const std::string& rule) {
    throw Error(ErrorKind::Input, field, rule);
  };
  if (min_points < 1) bad("--min-points", fmt::format("must be >= 1 (got {})", min_points));
  if (!(std::isfinite(points_per_radian) && points_per_radian >= 0))
    bad("--points-per-radian", fmt::format("must be finite and >= 0 (got {})", points_per_radian));
  if (max_points < min_points)
    bad("--max-points",
        fmt::format("must be >= --min-points = {} (got {})", min_points, max_points));
  if (threads < 0) bad("--threads", fmt::format("must be >= 0 (got {})", threads));
}

namespace {
// The checks of a kernels' spec (nsteps 0: resolved from ds as the table would be) and its
// accuracy options, shared by AdmittanceKernels and a KernelTransform that makes its kernels
// later. Returns s_max.
double check_kernel_spec(const AdmittanceSpec& sp, const AccuracyOptions& acc) {
  const double s_max = admittance_memory_length(sp);
  AdmittanceSpec v = sp;
  if (v.nsteps == 0) v.nsteps = 1 + static_cast<int>(std::ceil(s_max / v.ds));
  validate(v);
  acc.validate();
  return s_max;
}
}  // namespace

AdmittanceKernels::AdmittanceKernels(const AdmittanceSpec& sp, const AccuracyOptions& acc)
    : mach_(sp.mach),
      r_(sp.aspect_ratio),
      nx_(sp.modes_x),
      ny_(sp.modes_y),
      s_max_(check_kernel_spec(sp, acc)),
      acc_(acc) {
  const FlowDirection dir = flow_direction(sp.flow_angle);
  cos_l_ = dir.c;
  sin_l_ = dir.s;
  cx_ = FamilyCorrelation(modes::family_x(sp), nx_);
  if (r_ > 0.0) cy_ = FamilyCorrelation(modes::family_y(sp), ny_);
  piston_matrices(sp, S_, D_);
}

namespace {

struct EvalCtx {
  double mach, r;
  double cl, sl;  // the flow direction (cos L, sin L); sl = 0: the flow along x
  int nx, ny;
  double s_max;
  const AccuracyOptions* acc;
  const FamilyCorrelation* cx;
  const FamilyCorrelation* cy;
};

int acc_points(const AccuracyOptions& acc, double phase) {
  const double n = acc.min_points + std::ceil(acc.points_per_radian * phase);
  int np = static_cast<int>(std::min<double>(n, acc.max_points));
  return (np + 3) / 4 * 4;  // few distinct rules
}

// Kernels at s (0 < s < s_max), accumulated into zeroed row-major buffers H, I (n x n).
//   H_ji(s) = -(1/M^2) d_u d_c F,  I_ji(s) = (1/M^2) d_c F,  at u = s, c = s/M,
//   F(c,u)  = (1/2pi) int_0^2pi Cx(u - c cos th) Cy(r c sin th) dth
// (docs/potential-flow.md, eq. (K1)-(K3)); folded onto th in [0, pi] with
//   Sy = Cy_ij(w) + Cy_ji(w),  Ay = Cy'_ij(w) + Cy'_ji(w),  w = r c sin th >= 0.
void eval_kernels_yawed(const EvalCtx& cx, double s, double* H, double* I, Workspace& ws);

void eval_kernels(const EvalCtx& cx, double s, double* H, double* I, Workspace& ws) {
  if (cx.sl != 0.0) return eval_kernels_yawed(cx, s, H, I, ws);
  const int nx = cx.nx, ny = cx.ny, n = nx * ny;
  const double c = s / cx.mach, r = cx.r;
  const bool three_d = r > 0.0;
  // angle breakpoints: ends, v = 1, w = 1
  double br[6];
  int nb = 0;
  br[nb++] = 0.0;
  br[nb++] = kPi;
  const double xv = (s - 1.0) / c;
  if (xv > -1.0 && xv < 1.0) br[nb++] = std::acos(xv);
  if (three_d && r * c > 1.0) {
    const double t = std::asin(1.0 / (r * c));
    br[nb++] = t;
    br[nb++] = kPi - t;
  }
  std::sort(br, br + nb);
  const int kx = cx.cx->kmax, ky = three_d ? cx.cy->kmax : 0;
  ws.size(kx, ky, nx);
  ws.sy.assign(ny * ny, 2.0);
  ws.ay.assign(ny * ny, 0.0);
  const double pref = 1.0 / (2.0 * kPi * cx.mach * cx.mach);
  for (int b = 0; b + 1 < nb; ++b) {
    const double ta = br[b], tb = br[b + 1];
    if (!(tb - ta > 1e-15)) continue;
    const double tm = 0.5 * (ta + tb);
    if (s - c * std::cos(tm) >= 1.0) continue;             // ring beyond the trailing edge
    if (three_d && r * c * std::sin(tm) >= 1.0) continue;  // beyond the side edges
    const double dv = c * std::abs(std::cos(ta) - std::cos(tb));
    double smax = std::max(std::sin(ta), std::sin(tb)), smin = std::min(std::sin(ta), std::sin(tb));
    if (ta < 0.5 * kPi && tb > 0.5 * kPi) smax = 1.0;
    const double dw = three_d ? r * c * (smax - smin) : 0.0;
    const double phase = kPi * (kx * dv + ky * dw) + (tb - ta);
    const int np = acc_points(*cx.acc, phase);
    const GaussRule& g = ws.rule(np);
    const double half = 0.5 * (tb - ta), mid = 0.5 * (ta + tb);
    for (int q = 0; q < np; ++q) {
      const double th = mid + half * g.x[q];
      const double W = half * g.w[q] * pref;
      const double ct = std::cos(th), st = std::sin(th);
      const double v = s - c * ct;
      potential_detail::trig_table(v, kx, ws.csx.data(), ws.snx.data());
      for (int p = 0; p < nx * nx; ++p) {
        ws.cx0[p] = cx.cx->c0[p].eval(v, ws.csx.data(), ws.snx.data());
        ws.cx1[p] = cx.cx->c1[p].eval(v, ws.csx.data(), ws.snx.data());
        ws.cx2[p] = cx.cx->c2[p].eval(v, ws.csx.data(), ws.snx.data());
      }
      if (three_d) {
        const double w = r * c * st;
        potential_detail::trig_table(w, ky, ws.csy.data(), ws.sny.data());
        for (int i = 0; i < ny; ++i)
          for (int j = 0; j < ny; ++j) {
            const int ij = i * ny + j, ji = j * ny + i;
            ws.sy[ij] = cx.cy->c0[ij].eval(w, ws.csy.data(), ws.sny.data()) +
                        cx.cy->c0[ji].eval(w, ws.csy.data(), ws.sny.data());
            ws.ay[ij] = cx.cy->c1[ij].eval(w, ws.csy.data(), ws.sny.data()) +
                        cx.cy->c1[ji].eval(w, ws.csy.data(), ws.sny.data());
          }
      }
      for (int nj = 0; nj < ny; ++nj)
        for (int ni = 0; ni < ny; ++ni) {
          const double a1 = W * ct * ws.sy[ni * ny + nj];
          const double a2 = W * r * st * ws.ay[ni * ny + nj];
          for (int mj = 0; mj < nx; ++mj) {
            double* Hrow = H + static_cast<std::size_t>(nj * nx + mj) * n + ni * nx;
            double* Irow = I + static_cast<std::size_t>(nj * nx + mj) * n + ni * nx;
            for (int mi = 0; mi < nx; ++mi) {
              const int p = mi * nx + mj;
              Hrow[mi] += a1 * ws.cx2[p] - a2 * ws.cx1[p];
              Irow[mi] += -a1 * ws.cx1[p] + a2 * ws.cx0[p];
            }
          }
        }
    }
  }
}

// C_ij(v) of a family, the order-th derivative, for |v| < 1 (0 beyond): C_ij(-v) = C_ji(v),
// so C'_ij(-v) = -C'_ji(v) and C''_ij(-v) = C''_ji(v). `out` is index i*n + j.
void correlations(const FamilyCorrelation& f, double v, double* cs, double* sn, double* c0,
                  double* c1, double* c2) {
  const int n = f.n;
  const bool neg = v < 0.0;
  const double a = std::abs(v);
  potential_detail::trig_table(a, f.kmax, cs, sn);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int ij = i * n + j, src = neg ? j * n + i : ij;
      c0[ij] = f.c0[src].eval(a, cs, sn);
      c1[ij] = (neg ? -1.0 : 1.0) * f.c1[src].eval(a, cs, sn);
      c2[ij] = f.c2[src].eval(a, cs, sn);
    }
}

// Kernels at s of a yawed flow (docs/potential-flow.md eq. (Y5), (Y6)), accumulated into zeroed
// row-major buffers H, I (n x n), over the whole circle th in [0, 2 pi):
//   v = cos L s - c cos th,  w = r (sin L s - c sin th),  c = s/M,
//   I = (1/2pi M^2) int [-cos th Cx'(v) Cy(w) - r sin th Cx(v) Cy'(w)] dth,
//   H = (1/2pi M^2) int [cos th (cos L Cx'' Cy + r sin L Cx' Cy')
//                        + r sin th (cos L Cx' Cy' + r sin L Cx Cy'')] dth.
// Split where v or w is -1, 0 or 1 (the correlations vanish beyond |v| = 1 and change branch
// at 0, both now reachable), Gauss-Legendre on each piece.
void eval_kernels_yawed(const EvalCtx& cx, double s, double* H, double* I, Workspace& ws) {
  const int nx = cx.nx, ny = cx.ny, n = nx * ny;
  const double c = s / cx.mach, r = cx.r, cl = cx.cl, sl = cx.sl;
  const double two_pi = 2.0 * kPi;
  std::vector<double> br = {0.0, two_pi};
  auto wrap = [&](double t) {
    t = std::fmod(t, two_pi);
    if (t < 0.0) t += two_pi;
    br.push_back(t);
  };
  for (const double t : {-1.0, 0.0, 1.0}) {
    const double X = (cl * s - t) / c;  // v = t: cos th = X
    if (X > -1.0 && X < 1.0) {
      wrap(std::acos(X));
      wrap(-std::acos(X));
    }
    const double Y = (sl * s - t / r) / c;  // w = t: sin th = Y
    if (Y > -1.0 && Y < 1.0) {
      wrap(std::asin(Y));
      wrap(kPi - std::asin(Y));
    }
  }
  std::sort(br.begin(), br.end());
  const int kx = cx.cx->kmax, ky = cx.cy->kmax;
  ws.size(kx, ky, nx);
  ws.cy0.resize(ny * ny);
  ws.cy1.resize(ny * ny);
  ws.cy2.resize(ny * ny);
  const double pref = 1.0 / (2.0 * kPi * cx.mach * cx.mach);
  for (std::size_t b = 0; b + 1 < br.size(); ++b) {
    const double ta = br[b], tb = br[b + 1];
    if (!(tb - ta > 1e-15)) continue;
    const double tm = 0.5 * (ta + tb);
    if (std::abs(cl * s - c * std::cos(tm)) >= 1.0) continue;     // beyond the x edges
    if (std::abs(r * (sl * s - c * std::sin(tm))) >= 1.0) continue;  // beyond the y edges
    const double span = std::min(2.0, tb - ta);
    const double phase = kPi * (kx * c * span + ky * r * c * span) + (tb - ta);
    const int np = acc_points(*cx.acc, phase);
    const GaussRule& g = ws.rule(np);
    const double half = 0.5 * (tb - ta);
    for (int q = 0; q < np; ++q) {
      const double th = tm + half * g.x[q];
      const double W = half * g.w[q] * pref;
      const double ct = std::cos(th), st = std::sin(th);
      const double v = cl * s - c * ct, w = r * (sl * s - c * st);
      correlations(*cx.cx, v, ws.csx.data(), ws.snx.data(), ws.cx0.data(), ws.cx1.data(),
                   ws.cx2.data());
      correlations(*cx.cy, w, ws.csy.data(), ws.sny.data(), ws.cy0.data(), ws.cy1.data(),
                   ws.cy2.data());
      for (int nj = 0; nj < ny; ++nj)
        for (int ni = 0; ni < ny; ++ni) {
          const int py = ni * ny + nj;
          const double y0 = ws.cy0[py], y1 = ws.cy1[py], y2 = ws.cy2[py];
          for (int mj = 0; mj < nx; ++mj) {
            double* Hrow = H + static_cast<std::size_t>(nj * nx + mj) * n + ni * nx;
            double* Irow = I + static_cast<std::size_t>(nj * nx + mj) * n + ni * nx;
            for (int mi = 0; mi < nx; ++mi) {
              const int p = mi * nx + mj;
              const double x0 = ws.cx0[p], x1 = ws.cx1[p], x2 = ws.cx2[p];
              Irow[mi] += W * (-ct * x1 * y0 - r * st * x0 * y1);
              Hrow[mi] += W * (ct * (cl * x2 * y0 + r * sl * x1 * y1) +
                               r * st * (cl * x1 * y1 + r * sl * x0 * y2));
            }
          }
        }
    }
  }
}

}  // namespace

void AdmittanceKernels::evaluate(double s, double* H, double* I) const {
  const int n = n_modes();
  std::fill(H, H + n * n, 0.0);
  std::fill(I, I + n * n, 0.0);
  if (!(s > 0.0) || s >= s_max_) return;
  Workspace ws;
  const EvalCtx ctx{mach_, r_, cos_l_, sin_l_, nx_, ny_, s_max_, &acc_, &cx_, &cy_};
  eval_kernels(ctx, s, H, I, ws);
}

void AdmittanceKernels::evaluate(double s, Eigen::MatrixXd& H, Eigen::MatrixXd& I) const {
  const int n = n_modes();
  std::vector<double> h(n * n), i(n * n);
  evaluate(s, h.data(), i.data());
  H.resize(n, n);
  I.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      H(a, b) = h[a * n + b];
      I(a, b) = i[a * n + b];
    }
}

namespace {
// s values in (0, s_max) where the kernels of a panel of aspect ratio r at Mach number M are not
// analytic (AdmittanceKernels::breakpoints).
std::vector<double> kernel_breakpoints(double M, double r, double s_max, double cl = 1.0,
                                       double sl = 0.0) {
  std::vector<double> b;
  auto add = [&](double x) {
    if (x > 0.0 && x < s_max) b.push_back(x);
  };
  if (sl != 0.0) {
    // A yawed flow (eq. (Y8)): the ring (centre s (cl, sl), radius s/M, units of a) touches a
    // line x = t (v = t) or y = t/r (w = t), t in {-1, 0, 1}, or passes through a point
    // (t1, t2/r) where two of them cross.
    const double k = 1.0 / M;
    for (const double t : {-1.0, 1.0}) {
      for (const double sg : {-1.0, 1.0}) {
        if (cl + sg * k != 0.0) add(t / (cl + sg * k));
        if (sl + sg * k != 0.0) add(t / r / (sl + sg * k));
      }
    }
    const double A = 1.0 - k * k;
    for (const double t1 : {-1.0, 0.0, 1.0})
      for (const double t2 : {-1.0, 0.0, 1.0}) {
        if (t1 == 0.0 && t2 == 0.0) continue;
        const double y = t2 / r, B = -2.0 * (cl * t1 + sl * y), C = t1 * t1 + y * y;
        const double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
          add((-B - std::sqrt(disc)) / (2.0 * A));
          add((-B + std::sqrt(disc)) / (2.0 * A));
        }
      }
  } else {
  add(M / (M + 1.0));  // s + c = 1: the rear of the ring reaches the trailing edge
  if (r > 0.0) {
    add(M / r);  // r c = 1: the ring reaches the side edges
    // the ring passes through the corner (v, w) = (1, 1): (s-1)^2 + 1/r^2 = s^2/M^2
    const double A = 1.0 - 1.0 / (M * M), B = -2.0, C = 1.0 + 1.0 / (r * r);
    const double disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      add((-B - std::sqrt(disc)) / (2.0 * A));
      add((-B + std::sqrt(disc)) / (2.0 * A));
    }
  }
  }
  std::sort(b.begin(), b.end());
  // Coincident points are one: at r = M the side-edge point M/r and a corner root are both
  // s = 1, at r = M + 1 M/r equals M/(M+1), and a double corner root (disc = 0) is added
  // twice. A piece of zero length between them had half-length 0, so the Legendre form divided
  // 0 by 0 and the compressed transform held NaN (a/b = 2 at M = 2, a/b = 3 at M = 2, a/b = 1.5
  // at M = 1.5). Points closer than 1e-9 s_max are merged: moving a non-analytic point of the
  // kernels by that much changes a Gauss sum by far less than its own accuracy.
  std::vector<double> merged;
  for (double x : b)
    if (merged.empty() || x - merged.back() > 1e-9 * s_max) merged.push_back(x);
  return merged;
}
}  // namespace

std::vector<double> AdmittanceKernels::breakpoints() const {
  return kernel_breakpoints(mach_, r_, s_max_, cos_l_, sin_l_);
}

Eigen::MatrixXcd AdmittanceKernels::laplace(std::complex<double> p, int npp) const {
  const int n = n_modes();
  Eigen::MatrixXcd Q = S_.cast<std::complex<double>>() + p * D_.cast<std::complex<double>>();
  std::vector<double> pts{0.0};
  for (double x : breakpoints()) pts.push_back(x);
  pts.push_back(s_max_);
  const GaussRule g = modes::gauss_legendre(npp);
  std::vector<double> h(n * n), ii(n * n);
  Workspace ws;
  const EvalCtx ctx{mach_, r_, cos_l_, sin_l_, nx_, ny_, s_max_, &acc_, &cx_, &cy_};
  for (std::size_t b = 0; b + 1 < pts.size(); ++b) {
    const double half = 0.5 * (pts[b + 1] - pts[b]), mid = 0.5 * (pts[b + 1] + pts[b]);
    for (int q = 0; q < npp; ++q) {
      const double s = mid + half * g.x[q];
      std::fill(h.begin(), h.end(), 0.0);
      std::fill(ii.begin(), ii.end(), 0.0);
      eval_kernels(ctx, s, h.data(), ii.data(), ws);
      const std::complex<double> e = half * g.w[q] * std::exp(-p * s);
      for (int a = 0; a < n; ++a)
        for (int c = 0; c < n; ++c) Q(a, c) += e * (h[a * n + c] + p * ii[a * n + c]);
    }
  }
  return Q;
}

struct KernelTransform::Cache {
  std::mutex m;
  std::vector<std::unique_ptr<Rule>> rules;  // ascending w; never removed (stable references)
  std::atomic<long> unresolved{0};
  // The compressed forms (coarse, fine): built or adopted once, under `m`, never replaced.
  std::unique_ptr<const CompressedTransform> compressed[2];
};

namespace {
constexpr int kMaxPointsPerPiece = 4096;
}

KernelTransform::KernelTransform(const AdmittanceKernels& k, int npp)
    : n_(k.n_modes()), npp_(npp), acc_(k.acc_), S_(k.S_), D_(k.D_), cache_(new Cache) {
  if (npp < 2) throw Error(ErrorKind::Input, "KernelTransform", "points_per_piece must be >= 2");
  pieces_.push_back(0.0);
  for (double x : k.breakpoints()) pieces_.push_back(x);
  pieces_.push_back(k.s_max_);
  set_kernels(std::make_shared<const AdmittanceKernels>(k));
  // No rule yet: a transform whose compressed forms come from a store may never need one.
}

KernelTransform::KernelTransform(const AdmittanceSpec& spec, const AccuracyOptions& acc, int npp)
    : n_(spec.modes_x * spec.modes_y), npp_(npp), acc_(acc), spec_(spec), cache_(new Cache) {
  if (npp < 2) throw Error(ErrorKind::Input, "KernelTransform", "points_per_piece must be >= 2");
  // The checks of AdmittanceKernels' constructor, which runs on the first rule.
  const double s_max = check_kernel_spec(spec, acc_);
  piston_matrices(spec, S_, D_);  // what AdmittanceKernels computes
  pieces_.push_back(0.0);
  const FlowDirection dir = flow_direction(spec.flow_angle);
  for (double x : kernel_breakpoints(spec.mach, spec.aspect_ratio, s_max, dir.c, dir.s))
    pieces_.push_back(x);
  pieces_.push_back(s_max);
}

void KernelTransform::set_kernels(std::shared_ptr<const AdmittanceKernels> k) const {
  const int ky = k->r_ > 0.0 ? k->cy_.kmax : 0;
  kernel_rate_ =
      k->sin_l_ == 0.0
          ? kPi * (k->cx_.kmax * (1.0 + 1.0 / k->mach_) + ky * k->r_ / k->mach_)
          // a yawed flow: v and w change at |cos L| + 1/M and r (|sin L| + 1/M) per unit s
          : kPi * (k->cx_.kmax * (std::abs(k->cos_l_) + 1.0 / k->mach_) +
                   ky * k->r_ * (std::abs(k->sin_l_) + 1.0 / k->mach_));
  kernels_ = std::move(k);
}

KernelTransform::~KernelTransform() = default;

long KernelTransform::unresolved() const { return cache_->unresolved.load(); }

const KernelTransform::Rule& KernelTransform::rule_for(double w) const {
  std::lock_guard<std::mutex> lock(cache_->m);
  auto& rules = cache_->rules;
  // The base rule first, whatever w: the rules are then the same whichever |Im p| is asked
  // first (the base one serves every p it resolves, as when it was built at construction).
  if (rules.empty() && w > 0.0) rule_locked(0.0);
  return rule_locked(w);
}

const KernelTransform::Rule& KernelTransform::rule_locked(double w) const {
  auto& rules = cache_->rules;
  for (const auto& r : rules)
    if (r->w >= w) return *r;
  // The kernels themselves on the first rule (0.6 ms for appendix D's correlations and piston
  // matrices: a transform served from a store may never need them).
  if (!kernels_) set_kernels(std::make_shared<const AdmittanceKernels>(spec_, acc_));
  auto points = [&](double W, std::size_t b) {
    const double L = pieces_[b + 1] - pieces_[b];
    const double n = std::ceil(0.35 * (W + kernel_rate_) * L + 20.0);
    return static_cast<int>(std::clamp<double>(n, npp_, kMaxPointsPerPiece));
  };
  // The base rule resolves W0: the largest |Im p| that keeps every piece at npp (at least 8).
  double W = 1e300;
  for (std::size_t b = 0; b + 1 < pieces_.size(); ++b) {
    const double L = pieces_[b + 1] - pieces_[b];
    if (L > 0) W = std::min(W, (npp_ - 20.0) / (0.35 * L) - kernel_rate_);
  }
  W = std::max(W, 8.0);
  if (!rules.empty()) W = 2.0 * rules.back()->w;
  while (W < w) W *= 2.0;
  bool capped = false;
  for (std::size_t b = 0; b + 1 < pieces_.size(); ++b)
    if (points(W, b) >= kMaxPointsPerPiece) capped = true;
  if (capped && !rules.empty() && rules.back()->w >= 1e300) return *rules.back();
  const AdmittanceKernels& k = *kernels_;
  auto rule = std::make_unique<Rule>();
  rule->w = capped ? 1e300 : W;
  int nq = 0;
  for (std::size_t b = 0; b + 1 < pieces_.size(); ++b) nq += points(W, b);
  const int nn = n_ * n_;
  rule->s.resize(nq);
  rule->wt.resize(nq);
  rule->HI.setZero(nn, 2 * nq);
  Workspace ws;
  const EvalCtx ctx{k.mach_, k.r_, k.cos_l_, k.sin_l_, k.nx_, k.ny_, k.s_max_, &k.acc_, &k.cx_, &k.cy_};
  int q = 0;
  for (std::size_t b = 0; b + 1 < pieces_.size(); ++b) {
    const int np = points(W, b);
    rule->count.push_back(np);
    const GaussRule& g = ws.rule(np);
    const double half = 0.5 * (pieces_[b + 1] - pieces_[b]);
    const double mid = 0.5 * (pieces_[b + 1] + pieces_[b]);
    for (int i = 0; i < np; ++i, ++q) {
      rule->s(q) = mid + half * g.x[i];
      rule->wt(q) = half * g.w[i];
      eval_kernels(ctx, rule->s(q), rule->HI.col(q).data(), rule->HI.col(nq + q).data(), ws);
    }
  }
  rules.push_back(std::move(rule));
  return *rules.back();
}

namespace {
// One tolerance per level of KernelTransform's compressed forms.
constexpr double kLevelTolerance[2] = {kCoarseTolerance, kFineTolerance};
}  // namespace

const CompressedTransform& KernelTransform::compressed_level(int level) const {
  {
    std::lock_guard<std::mutex> lock(cache_->m);
    if (cache_->compressed[level]) return *cache_->compressed[level];
  }
  // Built outside the lock (the build asks rule_for, which takes it); two threads may both
  // build, the first stored wins: the builds are deterministic, so they are the same.
  CompressionOptions o;
  o.tolerance = kLevelTolerance[level];
  auto c = std::make_unique<const CompressedTransform>(*this, o);
  std::lock_guard<std::mutex> lock(cache_->m);
  if (!cache_->compressed[level]) cache_->compressed[level] = std::move(c);
  return *cache_->compressed[level];
}

const CompressedTransform& KernelTransform::compressed() const { return compressed_level(0); }
const CompressedTransform& KernelTransform::compressed_fine() const { return compressed_level(1); }

std::string KernelTransform::adopt(std::unique_ptr<const CompressedTransform> coarse,
                                   std::unique_ptr<const CompressedTransform> fine) const {
  std::unique_ptr<const CompressedTransform> forms[2] = {std::move(coarse), std::move(fine)};
  // Checked first, adopted only when both match: a store holds the two as one entry.
  for (int level = 0; level < 2; ++level) {
    if (!forms[level]) continue;
    const CompressedForm f = forms[level]->form();
    const char* name = level == 0 ? "coarse" : "fine";
    if (f.n_modes != n_) return fmt::format("{} form: {} modes, wanted {}", name, f.n_modes, n_);
    if (f.tolerance != kLevelTolerance[level] || f.max_rank != 0)
      return fmt::format("{} form: tolerance {} (max_rank {}), wanted {} (0)", name, f.tolerance,
                         f.max_rank, kLevelTolerance[level]);
    if (f.s_max != pieces_.back()) return fmt::format("{} form: another memory length", name);
    if (f.piece_mid.size() + 1 != pieces_.size())
      return fmt::format("{} form: {} pieces, wanted {}", name, f.piece_mid.size(),
                         pieces_.size() - 1);
    for (std::size_t b = 0; b + 1 < pieces_.size(); ++b)
      if (f.piece_mid[b] != 0.5 * (pieces_[b + 1] + pieces_[b]) ||
          f.piece_half[b] != 0.5 * (pieces_[b + 1] - pieces_[b]))
        return fmt::format("{} form: piece {} differs", name, b);
    if (f.S != S_ || f.D != D_) return fmt::format("{} form: other S or D", name);
  }
  std::lock_guard<std::mutex> lock(cache_->m);
  for (int level = 0; level < 2; ++level)
    if (forms[level] && !cache_->compressed[level])
      cache_->compressed[level] = std::move(forms[level]);
  return "";
}

const AccuracyOptions& KernelTransform::accuracy() const { return acc_; }

int KernelTransform::rules_built() const {
  std::lock_guard<std::mutex> lock(cache_->m);
  return static_cast<int>(cache_->rules.size());
}

int KernelTransform::nodes_at(std::complex<double> p) const {
  return static_cast<int>(rule_for(std::abs(p.imag())).s.size());
}

void KernelTransform::evaluate(std::complex<double> p, Eigen::MatrixXcd& Q,
                               Eigen::MatrixXcd* dQ) const {
  using cd = std::complex<double>;
  const Rule& R = rule_for(std::abs(p.imag()));
  if (R.w < std::abs(p.imag())) ++cache_->unresolved;
  const Eigen::Index nq = R.s.size();
  // One real product HI * E with the weights folded in, e_q = w_q exp(-p s_q):
  //   Q^ - S - p D   = sum_q e_q H_q + (p e_q) I_q
  //   dQ^/dp - D     = sum_q (-s_q e_q) H_q + e_q (1 - p s_q) I_q
  // E's columns are (Re, Im) of the H-row and I-row weights of each sum (2 or 4 columns; a
  // block layout with separate H and I sums would multiply by zeros half of the time).
  const int cols = dQ ? 4 : 2;
  thread_local Eigen::MatrixXd E, P;
  E.resize(2 * nq, cols);
  for (Eigen::Index q = 0; q < nq; ++q) {
    const cd e = R.wt(q) * std::exp(-p * R.s(q));
    const cd ei = p * e;
    E(q, 0) = e.real();
    E(q, 1) = e.imag();
    E(nq + q, 0) = ei.real();
    E(nq + q, 1) = ei.imag();
    if (dQ) {
      const cd dh = -R.s(q) * e, di = e - R.s(q) * ei;
      E(q, 2) = dh.real();
      E(q, 3) = dh.imag();
      E(nq + q, 2) = di.real();
      E(nq + q, 3) = di.imag();
    }
  }
  P.noalias() = R.HI * E;  // nn x cols
  auto col = [&](int c) {  // the complex column (Re, Im) c of P, as n x n row-major
    Eigen::MatrixXcd m(n_, n_);
    for (int a = 0; a < n_; ++a)
      for (int b = 0; b < n_; ++b) m(a, b) = cd(P(a * n_ + b, c), P(a * n_ + b, c + 1));
    return m;
  };
  Q = S_.cast<cd>() + p * D_.cast<cd>() + col(0);
  if (dQ) *dQ = D_.cast<cd>() + col(2);
}

Eigen::MatrixXcd KernelTransform::operator()(std::complex<double> p) const {
  Eigen::MatrixXcd Q;
  evaluate(p, Q, nullptr);
  return Q;
}

AdmittanceTable compute_admittance(const AdmittanceSpec& spec, const AccuracyOptions& acc) {
  acc.validate();
  AdmittanceTable t;
  t.spec = spec;
  t.s_max = admittance_memory_length(spec);
  if (t.spec.nsteps == 0) {
    if (!(spec.ds > 0.0)) throw Error(ErrorKind::Input, "admittance", "ds must be > 0");
    t.spec.nsteps = static_cast<int>(std::ceil(t.s_max / spec.ds * (1.0 - 1e-14)));
  }
  validate(t.spec);
  const AdmittanceKernels K(t.spec, acc);
  piston_matrices(t.spec, t.S, t.D);
  const int n = t.n_modes(), N = t.spec.nsteps;
  t.s.resize(N + 1);
  for (int i = 0; i <= N; ++i) t.s[i] = i * spec.ds;
  t.H.assign(static_cast<std::size_t>(N + 1) * n * n, 0.0);
  t.I.assign(static_cast<std::size_t>(N + 1) * n * n, 0.0);
  int nt = acc.threads > 0 ? acc.threads : static_cast<int>(std::thread::hardware_concurrency());
  nt = std::clamp(nt, 1, std::max(1, N + 1));
  // A stop signal (core/signals.hpp) ends the table between two rows: a table of minutes is not
  // finished first only to be thrown away.
  auto work = [&](int tid) {
    for (int i = tid; i <= N; i += nt) {
      if (interrupted()) return;
      const std::size_t off = static_cast<std::size_t>(i) * n * n;
      K.evaluate(t.s[i], t.H.data() + off, t.I.data() + off);
    }
  };
  if (nt == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < nt; ++k) pool.emplace_back(work, k);
    for (auto& th : pool) th.join();
  }
  throw_if_interrupted();
  return t;
}

Eigen::MatrixXcd generalized_force_laplace(const AdmittanceTable& t, std::complex<double> p) {
  using cd = std::complex<double>;
  const int n = t.n_modes(), N = t.spec.nsteps;
  if (N < 2 || t.H.size() != static_cast<std::size_t>(N + 1) * n * n)
    throw Error(ErrorKind::Input, "generalized_force_laplace", "table is empty or inconsistent");
  const double ds = t.spec.ds;
  Eigen::MatrixXcd Q = t.S.cast<cd>() + p * t.D.cast<cd>();
  for (int i = 0; i <= N; ++i) {
    const cd e = ds * ((i == 0 || i == N) ? 0.5 : 1.0) * std::exp(-p * t.s[i]);
    const double* h = t.H.data() + static_cast<std::size_t>(i) * n * n;
    const double* ii = t.I.data() + static_cast<std::size_t>(i) * n * n;
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < n; ++c) Q(a, c) += e * (h[a * n + c] + p * ii[a * n + c]);
  }
  // Euler-Maclaurin: int f = T - ds^2/12 (f'(end) - f'(0)); f'(end) = 0 (kernels vanish
  // with zero slope at s_max), f'(0) = K'(0) - p K(0) = K'(0), one-sided 2nd order.
  const double c = ds * ds / 12.0 / (2.0 * ds);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      auto d0 = [&](const std::vector<double>& K) {
        return -3.0 * K[a * n + b] + 4.0 * K[(n + a) * n + b] - K[(2 * n + a) * n + b];
      };
      Q(a, b) += c * (d0(t.H) + p * d0(t.I));
    }
  return Q;
}

}  // namespace taifun::aero
