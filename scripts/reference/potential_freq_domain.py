#!/usr/bin/python3
"""Independent frequency-domain reference for the linearized-potential generalized force.

This script does NOT use the time-domain kernels of lib/aero/potential.  It evaluates the
Laplace-domain generalized aerodynamic force directly from the transfer function of the
linearized potential equation (thesis eq. 3.28, 3.29, 3.31):

  P^(alpha, gamma, p) = T(alpha, gamma, p) W^(alpha, gamma, p),
  T = (p + i alpha)^2 / sqrt(M^2 (p + i alpha)^2 + alpha^2 + r^2 gamma^2),

with the root of positive real part for Re p > 0 (decaying in z = outgoing waves) and its
limit Re p -> 0+ on the imaginary axis, i.e. for p = i k with z = M^2 (p+i alpha)^2 + kappa^2
real and negative the root is  i sign(k + alpha) sqrt(-z).  The generalized force is

  Qhat_ji(p) = 1/(4 pi^2) int int T Xhat_i(alpha) conj(Xhat_j(alpha)) Yhat_i(gamma)
               conj(Yhat_j(gamma)) dalpha dgamma                      (r > 0)
  Qhat_ji(p) = 1/(2 pi)   int T(alpha, 0, p) Xhat_i conj(Xhat_j) dalpha  (r = 0, 2-D)

with Xhat_m(alpha) = int_0^1 X_m(xi) exp(-i alpha xi) dxi.  Row j = test function, column
i = mode, mode (m, n) -> k = (n-1) Nx + (m-1), exactly as the C++ table.  For q_i(s) = exp(p s)
the time-domain force is Q(s) = Qhat(p) exp(p s) once s > s_max = M/(M-1).

Quadrature: composite Gauss-Legendre panels, geometrically graded towards the integrable
singularities (1/sqrt in 2-D and in the inner gamma integral, log in the outer alpha
integral in 3-D), wavenumbers truncated at |alpha| <= A, |gamma| <= Gamma.  The accuracy is
estimated by re-running with a second, finer set of parameters (--check) and reported in
the JSON ("est_rel_err").

Usage (the JSON files in this folder were produced by exactly these commands):
  /usr/bin/python3 scripts/reference/potential_freq_domain.py --only 2d \
      --out scripts/reference/potential_reference_2d.json
  /usr/bin/python3 scripts/reference/potential_freq_domain.py \
      --case 1.2,1,pinned,2,2,0.2 --case 1.2,1,pinned,2,2,2 --case 1.6,1,clamped,2,2,1 \
      --case 2,1,pinned,2,2,0 --case 2,1,clamped,2,2,0.2 \
      --out scripts/reference/potential_reference_3d.json
  /usr/bin/python3 scripts/reference/potential_freq_domain.py \
      --case 1.2,0,pinned,3,1,0.2+0.8j --case 2,0,clamped,3,1,0.2+0.8j \
      --out scripts/reference/potential_reference_2d_complex_p.json
  /usr/bin/python3 scripts/reference/potential_freq_domain.py --selftest
"""
import argparse
import json
import math
import sys
import time

import numpy as np

PI = math.pi


# ----------------------------------------------------------------------------- modes
def mode_terms(edge, m):
    """X_m(xi) = sum c exp(i pi q xi) on [0,1] as a list of (q, c)."""
    if edge == "pinned":  # sin(m pi xi)
        return [(m, 1 / 2j), (-m, -1 / 2j)]
    if edge == "clamped":  # cos((m-1) pi xi) - cos((m+1) pi xi)
        return [(m - 1, 0.5), (-(m - 1), 0.5), (m + 1, -0.5), (-(m + 1), -0.5)]
    raise ValueError(edge)


def mode_value(edge, m, xi):
    if edge == "pinned":
        return np.sin(m * PI * xi)
    return np.cos((m - 1) * PI * xi) - np.cos((m + 1) * PI * xi)


def E1(x):
    """int_0^1 exp(i x t) dt, stable for small x."""
    x = np.asarray(x, dtype=float)
    out = np.empty(x.shape, dtype=complex)
    small = np.abs(x) < 1e-3
    xs = x[small]
    out[small] = 1 + 1j * xs / 2 - xs**2 / 6 - 1j * xs**3 / 24 + xs**4 / 120
    xl = x[~small]
    out[~small] = np.expm1(1j * xl) / (1j * xl)
    return out


def mode_transform(edge, m, alpha):
    """Xhat_m(alpha) = int_0^1 X_m(xi) exp(-i alpha xi) dxi."""
    alpha = np.asarray(alpha, dtype=float)
    out = np.zeros(alpha.shape, dtype=complex)
    for q, c in mode_terms(edge, m):
        out += c * E1(PI * q - alpha)
    return out


# ----------------------------------------------------------------------------- quadrature
_GL = {}


def gl(n):
    if n not in _GL:
        _GL[n] = np.polynomial.legendre.leggauss(n)
    return _GL[n]


def panels_uniform(a, b, h, n):
    """Composite GL nodes/weights on [a,b] with panels of length <= h."""
    if b <= a:
        return np.zeros(0), np.zeros(0)
    npan = max(1, int(math.ceil((b - a) / h)))
    x0, w0 = gl(n)
    edges = np.linspace(a, b, npan + 1)
    lo, hi = edges[:-1, None], edges[1:, None]
    x = 0.5 * (hi - lo) * x0[None, :] + 0.5 * (hi + lo)
    w = 0.5 * (hi - lo) * w0[None, :]
    return x.ravel(), w.ravel()


def panels_graded(s, d, n, levels):
    """GL nodes on [s, s + d] (d may be negative) graded geometrically towards s.

    The grading stops at a distance eps ~ 1e-11 max(1,|s|) from s (below, the node
    coordinates lose precision); the remaining piece is integrated as c/sqrt(t), i.e.
    one node at s + eps with weight 2 eps (the log case differs by O(eps log eps))."""
    x0, w0 = gl(n)
    xs, ws = [], []
    hi = 1.0
    floor = 1e-11 * max(1.0, abs(s)) / abs(d)
    for _ in range(levels):
        lo = hi / 2
        if lo < floor:
            break
        xs.append(0.5 * (hi - lo) * x0 + 0.5 * (hi + lo))
        ws.append(0.5 * (hi - lo) * w0)
        hi = lo
    xs.append(np.array([hi]))
    ws.append(np.array([2 * hi]))
    t = np.concatenate(xs)
    w = np.concatenate(ws)
    return s + d * t, abs(d) * w


def line_rule(breaks, singular, lo, hi, h, n, ng, levels):
    """Nodes on [lo,hi]; 'breaks' sorted interior points, those in 'singular' get grading."""
    pts = [lo] + [b for b in breaks if lo < b < hi] + [hi]
    xs, ws = [], []
    for a, b in zip(pts[:-1], pts[1:]):
        ga = any(abs(a - s) < 1e-300 for s in singular)
        gb = any(abs(b - s) < 1e-300 for s in singular)
        L = b - a
        if L <= 0:
            continue
        d = min(1.0, L / (2 if (ga and gb) else 1))
        if ga and gb:
            d = L / 2
        a2, b2 = a, b
        if ga:
            x, w = panels_graded(a, d, ng, levels)
            xs.append(x), ws.append(w)
            a2 = a + d
        if gb:
            x, w = panels_graded(b, -d, ng, levels)
            xs.append(x), ws.append(w)
            b2 = b - d
        x, w = panels_uniform(a2, b2, h, n)
        xs.append(x), ws.append(w)
    return np.concatenate(xs), np.concatenate(ws)


# ----------------------------------------------------------------------------- transfer fn
def sqrt_outgoing(z, p, nu_im):
    """Root of z = M^2 nu^2 + kappa^2 decaying in z (Re p > 0) or its limit (Re p = 0)."""
    if p.real > 0:
        return np.sqrt(z.astype(complex))
    zr = z.real
    out = np.where(zr >= 0, np.sqrt(np.abs(zr)) + 0j, 1j * np.sign(nu_im) * np.sqrt(np.abs(zr)))
    return out


def transfer(M, p, alpha, kap2, z=None):
    """T = nu^2 / sqrt(z), z = M^2 nu^2 + kappa^2; z may be passed in (accurately factored)."""
    nu = p + 1j * alpha
    if z is None:
        z = M * M * nu * nu + kap2
    if p.real == 0:
        z = np.real(z) + 0j
    return nu * nu / sqrt_outgoing(z, p, (nu / 1j).real)


def z0_exact(M, p, alpha):
    """alpha^2 + M^2 (p + i alpha)^2 without cancellation near its real roots (p = i k)."""
    if p.real == 0 and p.imag != 0:
        a1, a2 = singular_alphas(M, p)
        return (1 - M * M) * (alpha - a1) * (alpha - a2) + 0j
    nu = p + 1j * alpha
    return M * M * nu * nu + alpha * alpha


# ----------------------------------------------------------------------------- forces
def singular_alphas(M, p):
    if p.real != 0:
        return []
    k = p.imag
    if k == 0:
        return [0.0]  # double root of z0 = (1 - M^2) alpha^2
    return sorted([-M * k / (M - 1), -M * k / (M + 1)])


def force_2d(M, edge, nx, p, A=2000.0, h=0.5, n=16, ng=10, levels=50):
    sing = singular_alphas(M, p)
    alpha, w = line_rule(sing, sing, -A, A, h, n, ng, levels)
    T = transfer(M, p, alpha, None, z0_exact(M, p, alpha))
    Xh = [mode_transform(edge, m, alpha) for m in range(1, nx + 1)]
    Q = np.zeros((nx, nx), dtype=complex)
    for j in range(nx):
        for i in range(nx):
            Q[j, i] = np.sum(w * T * Xh[i] * np.conj(Xh[j])) / (2 * PI)
    return Q


def force_3d(M, r, edge, nx, ny, p, A=600.0, G=200.0, h=1.0, n=12, hg=2.0, ng=8, levels=40):
    sing = singular_alphas(M, p)
    alpha, wa = line_rule(sing, sing, -A, A, h, n, ng, levels)
    Xh = np.array([mode_transform(edge, m, alpha) for m in range(1, nx + 1)])  # [m][alpha]
    nmod = nx * ny
    # inner integral g_{ni,nj}(alpha) = int T Re(Yhat_ni conj Yhat_nj) dgamma, gamma in R
    g = np.zeros((ny, ny, alpha.size), dtype=complex)
    z0all = z0_exact(M, p, alpha)
    for ia, al in enumerate(alpha):
        z0 = z0all[ia]
        if p.real == 0 and z0.real < 0:
            gs = math.sqrt(-z0.real) / r
            if gs < G:
                gam, wg = line_rule([gs], [gs], 0.0, max(G, 2 * gs), hg, n, ng, levels)
            else:
                gam, wg = line_rule([], [], 0.0, G, hg, n, ng, levels)
            z = r * r * (gam - gs) * (gam + gs) + 0j
        else:
            gam, wg = line_rule([], [], 0.0, G, hg, n, ng, levels)
            z = z0 + (r * gam) ** 2
        T = transfer(M, p, np.full(gam.shape, al), None, z)
        Yh = [mode_transform(edge, nn, gam) for nn in range(1, ny + 1)]
        for a in range(ny):
            for b in range(ny):
                g[a, b, ia] = 2 * np.sum(wg * T * np.real(Yh[a] * np.conj(Yh[b])))
    Q = np.zeros((nmod, nmod), dtype=complex)
    for nj in range(ny):
        for mj in range(nx):
            j = nj * nx + mj
            for ni in range(ny):
                for mi in range(nx):
                    i = ni * nx + mi
                    Q[j, i] = np.sum(wa * g[ni, nj] * Xh[mi] * np.conj(Xh[mj])) / (4 * PI**2)
    return Q


def force(M, r, edge, nx, ny, p, fine=False):
    p = complex(p)
    if r == 0:
        if fine:
            return force_2d(M, edge, nx, p, A=4000.0, h=0.25, n=16, ng=14, levels=60)
        return force_2d(M, edge, nx, p)
    if fine:
        return force_3d(M, r, edge, nx, ny, p, A=1000.0, G=300.0, h=0.7, n=14, hg=1.5, ng=10,
                        levels=50)
    return force_3d(M, r, edge, nx, ny, p)


# ----------------------------------------------------------------------------- self tests
def piston_matrices(edge, nx):
    x0, w0 = gl(200)
    xi = 0.5 * (x0 + 1)
    w = 0.5 * w0
    X = np.array([mode_value(edge, m, xi) for m in range(1, nx + 1)])
    dX = np.gradient  # not used; analytic derivative below
    if edge == "pinned":
        Xp = np.array([m * PI * np.cos(m * PI * xi) for m in range(1, nx + 1)])
    else:
        Xp = np.array([-(m - 1) * PI * np.sin((m - 1) * PI * xi) + (m + 1) * PI *
                       np.sin((m + 1) * PI * xi) for m in range(1, nx + 1)])
    A = np.einsum("iq,jq,q->ji", Xp, X, w)  # A_ji = int X_i' X_j
    B = np.einsum("iq,jq,q->ji", X, X, w)
    return A, B


def selftest():
    ok = True
    # 1. transforms against brute-force quadrature
    x0, w0 = gl(400)
    xi = 0.5 * (x0 + 1)
    w = 0.5 * w0
    for edge in ("pinned", "clamped"):
        for m in (1, 2, 5):
            for al in (0.0, 0.3, PI * m, -7.1, 40.0):
                ref = np.sum(w * mode_value(edge, m, xi) * np.exp(-1j * al * xi))
                got = mode_transform(edge, m, np.array([al]))[0]
                if abs(ref - got) > 1e-12:
                    ok = False
                    print("transform FAIL", edge, m, al, ref, got)
    # 2. steady 2-D limit: Qhat(0) = A / beta (Ackeret)
    for edge in ("pinned", "clamped"):
        for M in (1.2, 2.0):
            A, B = piston_matrices(edge, 3)
            Q = force(M, 0.0, edge, 3, 1, 0.0)
            beta = math.sqrt(M * M - 1)
            err = np.max(np.abs(Q - A / beta)) / np.max(np.abs(A / beta))
            print(f"steady 2-D {edge} M={M}: max rel err vs A/beta = {err:.2e}")
            ok &= err < 1e-7
    # 3. high-frequency limit: Qhat(ik) -> (A + ik B)/M for k -> infinity (piston)
    M = 1.6
    A, B = piston_matrices("pinned", 2)
    k = 200.0
    Q = force(M, 0.0, "pinned", 2, 1, 1j * k)
    P = (A + 1j * k * B) / M
    err = np.max(np.abs(Q - P)) / np.max(np.abs(P))
    print(f"k=200 2-D vs piston: rel diff {err:.2e} (should be small, O(1/k))")
    ok &= err < 2e-2
    # 4. real kernels <=> Qhat(conj p) = conj Qhat(p)  (here p = 0.7 i and -0.7 i)
    Qp = force(1.4, 0.0, "clamped", 2, 1, 0.7j)
    Qm = force(1.4, 0.0, "clamped", 2, 1, -0.7j)
    err = np.max(np.abs(Qm - np.conj(Qp))) / np.max(np.abs(Qp))
    print(f"conjugate symmetry Qhat(-0.7i) vs conj Qhat(0.7i): rel diff {err:.2e}")
    ok &= err < 1e-10
    print("SELFTEST", "OK" if ok else "FAILED")
    return ok


# ----------------------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    ap.add_argument("--selftest", action="store_true")
    ap.add_argument("--no-check", action="store_true", help="skip the fine re-run")
    ap.add_argument("--only", default=None, help="2d or 3d")
    ap.add_argument("--ks", type=float, nargs="+", default=[0.0, 0.05, 0.2, 0.5, 1.0, 2.0],
                    help="reduced frequencies k, p = i k")
    ap.add_argument("--case", action="append", default=None,
                    help="explicit case 'M,r,edge,nx,ny,k' (repeatable); overrides the grid")
    args = ap.parse_args()
    if args.selftest:
        sys.exit(0 if selftest() else 1)
    cases = []
    ks = args.ks
    for edge in ("pinned", "clamped"):
        for M in (1.2, 1.6, 2.0):
            if args.only in (None, "2d"):
                cases.append(dict(mach=M, aspect_ratio=0.0, edges=edge, nx=3, ny=1))
            if args.only in (None, "3d"):
                cases.append(dict(mach=M, aspect_ratio=1.0, edges=edge, nx=2, ny=2))
    out = dict(
        generator="scripts/reference/potential_freq_domain.py",
        convention="Q_ji(p): row j = test function, column i = mode; mode (m,n) -> "
                   "(n-1)*nx+(m-1); q_i(s)=exp(p s); Qhat = S + p D + Laplace(H) + p Laplace(I)",
        cases=[])
    todo = [(c, k) for c in cases for k in ks]
    if args.case:
        todo = []
        for spec in args.case:
            M, r, e, nx, ny, k = spec.split(",")
            # last field: k (p = i k) or a complex p with Re p > 0 written like 0.2+0.8j
            pk = complex(k) if "j" in k else 1j * float(k)
            todo.append((dict(mach=float(M), aspect_ratio=float(r), edges=e, nx=int(nx),
                              ny=int(ny)), pk))
    for c, k in todo:
        if True:
            t0 = time.time()
            p = k if isinstance(k, complex) else 1j * k
            if p.real < 0:
                raise SystemExit("Re p < 0 is not supported (branch of the root)")
            Q = force(c["mach"], c["aspect_ratio"], c["edges"], c["nx"], c["ny"], p)
            est = None
            if not args.no_check:
                Qf = force(c["mach"], c["aspect_ratio"], c["edges"], c["nx"], c["ny"], p,
                           fine=True)
                est = float(np.max(np.abs(Q - Qf)) / np.max(np.abs(Qf)))
                Q = Qf
            rec = dict(c)
            rec.update(p=[p.real, p.imag], re=Q.real.tolist(), im=Q.imag.tolist(), est_rel_err=est)
            out["cases"].append(rec)
            print(f"{c} p={p}: Q00={Q[0,0]:.10f} est_rel_err={est} ({time.time()-t0:.1f}s)",
                  flush=True)
            if args.out:  # written after every case (long runs)
                with open(args.out, "w") as f:
                    json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
