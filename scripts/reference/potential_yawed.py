#!/usr/bin/env python3
"""Q^(p) of a rectangular panel in a YAWED supersonic flow by the direct wavenumber integral,
independently of TAIFUN's ring/correlation kernels (docs/potential-flow.md section 6, eq. (Y3)):

    Q^_ji(p) = 1/(4 pi^2) int int G_ji(alpha, gamma) nu^2 / sqrt(M^2 nu^2 + kappa^2) dalpha dgamma
    nu = p + i (alpha cos L + r gamma sin L),   kappa^2 = alpha^2 + r^2 gamma^2,
    G_ji = Xhat_mi conj(Xhat_mj) Yhat_ni conj(Yhat_nj)   (row j = test, column i = mode)

for Re p > 0, where the root is the principal one (M^2 nu^2 + kappa^2 is never real and
negative there: its imaginary part 2 M^2 Re(p) Im(nu) vanishes only with Im(nu) = 0, and then
it is M^2 Re(p)^2 + kappa^2 > 0), so the integrand is smooth. Tensor Gauss-Legendre on
[-A, A]^2 (panels of width 1, 10 nodes: besides the mode transforms' period 2 pi, the root is
smallest on strips of width ~ Re p along the Mach cone; width-2 panels left 1.8e-6 there at
Lambda = 30, width 1 differs from width 0.5 by 2e-11); the
truncation error decays as A^-1.5 (measured), removed by Richardson extrapolation
(`extrapolated`; est_rel_err is the size of its last correction relative to max |Q|).

Usage: /usr/bin/python3 scripts/reference/potential_yawed.py [--json OUT]
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from potential_freq_domain import mode_transform  # noqa: E402  (Xhat_m, closed form)

PI = math.pi


def nodes(A, h=1.0, n=10):
    x, w = np.polynomial.legendre.leggauss(n)
    edges = np.arange(-A, A + 1e-9, h)
    a, b = edges[:-1, None], edges[1:, None]
    return (0.5 * (b - a) * x + 0.5 * (a + b)).ravel(), (0.5 * (b - a) * w).ravel() + 0 * a.ravel().repeat(n)


def force(M, r, edge, nx, ny, angle, p, A):
    t = math.radians(angle)
    cl, sl = (0.0, math.copysign(1.0, angle)) if abs(angle) == 90 else (math.cos(t), math.sin(t))
    al, wa = nodes(A)
    ga, wg = nodes(A / max(r, 1e-300) if r < 1 else A)
    Xh = np.array([mode_transform(edge, m, al) for m in range(1, nx + 1)])  # [m, alpha]
    Yh = np.array([mode_transform(edge, m, ga) for m in range(1, ny + 1)])  # [n, gamma]
    Yp = np.array([[wg * Yh[a] * np.conj(Yh[b]) for b in range(ny)] for a in range(ny)])
    Yp = Yp.reshape(ny * ny, -1).T  # [gamma, (ni, nj)]
    g = np.zeros((al.size, ny * ny), dtype=complex)
    chunk = max(1, 4_000_000 // ga.size)
    for s0 in range(0, al.size, chunk):
        a = al[s0:s0 + chunk, None]
        nu = p + 1j * (a * cl + r * ga[None, :] * sl)
        z = M * M * nu * nu + a * a + (r * ga[None, :]) ** 2
        g[s0:s0 + chunk] = (nu * nu / np.sqrt(z)) @ Yp
    n = nx * ny
    Q = np.zeros((n, n), dtype=complex)
    for nj in range(ny):
        for mj in range(nx):
            for ni in range(ny):
                for mi in range(nx):
                    Q[nj * nx + mj, ni * nx + mi] = np.sum(
                        wa * g[:, ni * ny + nj] * Xh[mi] * np.conj(Xh[mj])) / (4 * PI * PI)
    return Q


def extrapolated(M, r, edge, nx, ny, angle, p, A):
    """Richardson in A over A, 2A, 4A, 8A with the measured exponents: the truncation error
    is ~ A^-1.5 (the strips near the Mach cone M^2 Im(nu)^2 = kappa^2, where the root is
    smallest, decay slowest), then ~ A^-2.5. est_rel_err: the last two extrapolations'
    difference over max |Q|."""
    qs = [force(M, r, edge, nx, ny, angle, p, A * 2**k) for k in range(4)]
    e = [qs[i + 1] + (qs[i + 1] - qs[i]) / (2**1.5 - 1) for i in range(3)]
    f = [e[i + 1] + (e[i + 1] - e[i]) / (2**2.5 - 1) for i in range(2)]
    return f[1], float(np.abs(f[1] - f[0]).max() / np.abs(f[1]).max())


CASES = [  # M, a/b, edges, nx, ny, Lambda (deg), p, A (the first of the four ranges A..8A)
    (2.0, 1.0, "pinned", 2, 2, 0.0, 0.5 + 1.0j, 100.0),
    (2.0, 1.0, "pinned", 2, 2, 30.0, 0.5 + 1.0j, 100.0),
    (2.0, 1.0, "pinned", 2, 2, 90.0, 0.5 + 1.0j, 100.0),
    (1.5, 0.5, "clamped", 2, 2, 50.0, 0.3 + 2.0j, 100.0),
    # a/b = 2: the gamma tail (kappa = sqrt(alpha^2 + r^2 gamma^2)) converges slower; at A = 200
    # the last Richardson correction was 7e-6 and the value moved by 2e-6 to A = 400.
    (3.0, 2.0, "pinned", 2, 2, 20.0, 1.0 + 0.5j, 400.0),
]

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", default=None)
    ap.add_argument("--A", type=float, default=None, help="one A for every case (default: each case's)")
    args = ap.parse_args()
    out = []
    for M, r, e, nx, ny, ang, p, A in CASES:
        A = args.A or A
        q, err = extrapolated(M, r, e, nx, ny, ang, p, A)
        print(f"M={M} r={r} {e} {nx}x{ny} L={ang} p={p}: est_rel_err={err:.2e}")
        print(np.array2string(q, precision=9, max_line_width=160))
        out.append({"mach": M, "aspect_ratio": r, "edges": e, "nx": nx, "ny": ny,
                    "flow_angle": ang, "p": [p.real, p.imag], "A0": A, "panel_width": 1.0, "est_rel_err": err,
                    "re": q.real.tolist(), "im": q.imag.tolist()})
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(args.json + ".tmp", args.json)
