#!/usr/bin/env python3
"""Piston-theory flutter onsets of a pinned rectangular plate in yawed flow, independently of
TAIFUN: D del^4 w + (lambda/M) (cos L w_xi + r sin L w_eta) + w_tt = 0 on the unit square
(xi = x/a, eta = y/b, r = a/b, del^4 = d_xi^4 + 2 r^2 d_xi^2 d_eta^2 + r^4 d_eta^4), no
aerodynamic damping (mu = 0), pinned edges.

Galerkin with psi_mn = sin(m pi xi) sin(n pi eta), m, n = 1..N, every integral by Gauss-Legendre
quadrature of the sampled functions (not the closed forms): the Gram matrix M, the bending
stiffness K = int psi_j del^4 psi_k (by parts: int (psi_j,xixi psi_k,xixi + 2 r^2 psi_j,xieta
psi_k,xieta + r^4 psi_j,etaeta psi_k,etaeta), the Poisson terms cancel on pinned edges) and
the slope along the flow S = int psi_j (cos L psi_k,xi + r sin L psi_k,eta). The onset is the
smallest lambda/M where an eigenvalue of M^-1 (K + (lambda/M) S) leaves the positive real axis
(two frequencies coalesce), by bisection to 1e-12.

Usage: /usr/bin/python3 scripts/reference/yawed_piston.py   (prints the table)
"""
import numpy as np
from numpy.polynomial.legendre import leggauss

X, W = leggauss(400)
X = 0.5 * (X + 1)
W = 0.5 * W


def family(n):
    k = np.pi * np.arange(1, n + 1)[:, None]
    return np.sin(k * X), k * np.cos(k * X), -k * k * np.sin(k * X)


def operators(n, r, angle_deg):
    f, f1, f2 = family(n)
    g = lambda a, b: (a * W) @ b.T  # int a_i b_j
    x00, x01, x22, x11 = g(f, f), g(f, f1), g(f2, f2), g(f1, f1)
    t = np.radians(angle_deg)
    c, s = np.cos(t), np.sin(t)
    if angle_deg == 90:
        c, s = 0.0, 1.0
    if angle_deg == -90:
        c, s = 0.0, -1.0
    # mode k = (m, n) at index (n - 1) N + (m - 1) (m fastest), as in TAIFUN
    kron = lambda ay, ax: np.kron(ay, ax)
    M = kron(x00, x00)
    K = kron(x00, x22) + 2 * r * r * kron(x11, x11) + r**4 * kron(x22, x00)
    S = c * kron(x00, x01) + r * s * kron(x01, x00)
    return M, K, S


def onset(n, r, angle_deg):
    M, K, S = operators(n, r, angle_deg)
    Li = np.linalg.inv(np.linalg.cholesky(M))
    A0, A1 = Li @ K @ Li.T, Li @ S @ Li.T

    def coalesced(lm):
        z = np.linalg.eigvals(A0 + lm * A1)
        return np.abs(z.imag).max() > 1e-10 * np.abs(z).max()

    lo, hi = 1.0, 1.0
    while not coalesced(hi):
        lo, hi = hi, hi * 1.05
    while hi - lo > 1e-12 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if coalesced(mid) else (mid, hi)
    return hi


CASES = [(4, 1.0, a) for a in (0, 15, 30, 45, 60, 75, 90, -30)] + \
        [(4, 0.5, a) for a in (0, 30, -30, 90)] + [(6, 2.0, 40)]

if __name__ == "__main__":
    for n, r, a in CASES:
        print(f"N = {n} x {n}, a/b = {r:g}, Lambda = {a:4g}: lambda/M = {onset(n, r, a):.12g}")
