#!/usr/bin/env python3
"""The classical coalescence onsets of the 2-D panel without aerodynamic damping (mu = 0),
independently of TAIFUN: w'''' + (lambda/M) w' + w_tt = 0 on [0, 1] (piston theory, thesis eq.
3.33 with mu = 0), pinned or clamped ends.

1. Galerkin with the beam functions the C++ code uses (pinned sin m pi x, clamped
   cos (m-1) pi x - cos (m+1) pi x), integrals by 1500-point Gauss-Legendre; the onset is the
   smallest lambda/M where an eigenvalue z of M^-1 (K + (lambda/M) S) leaves the positive real
   axis (two frequencies coalesce), by bisection to 1e-12.
2. The continuum limit by Chebyshev collocation (N = 60 .. 80 points), for the converged value.

Usage: /usr/bin/python3 scripts/reference/classical_coalescence.py
"""
import numpy as np
import scipy.linalg as sl
from numpy.polynomial.legendre import leggauss

X, W = leggauss(1500)
X = 0.5 * (X + 1)
W = 0.5 * W


def basis(edge, n):
    f, f1, f2 = [], [], []
    for m in range(1, n + 1):
        if edge == "pinned":
            a = m * np.pi
            f.append(np.sin(a * X)); f1.append(a * np.cos(a * X)); f2.append(-a * a * np.sin(a * X))
        else:
            a, b = (m - 1) * np.pi, (m + 1) * np.pi
            f.append(np.cos(a * X) - np.cos(b * X))
            f1.append(-a * np.sin(a * X) + b * np.sin(b * X))
            f2.append(-a * a * np.cos(a * X) + b * b * np.cos(b * X))
    return np.array(f), np.array(f1), np.array(f2)


def galerkin_onset(edge, n):
    f, f1, f2 = basis(edge, n)
    M = (f * W) @ f.T
    K = (f2 * W) @ f2.T       # int X_j'' X_k'' (both edge kinds: boundary terms vanish)
    S = (f * W) @ f1.T        # int X_j X_k'
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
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


def chebyshev_onset(edge, N):
    x = np.cos(np.pi * np.arange(N + 1) / N)
    c = np.hstack([2, np.ones(N - 1), 2]) * (-1) ** np.arange(N + 1)
    dX = np.subtract.outer(x, x)
    D = np.outer(c, 1 / c) / (dX + np.eye(N + 1))
    D = 2 * (D - np.diag(D.sum(1)))  # d/dx on [0, 1]
    D2 = D @ D
    D4 = D2 @ D2

    def coalesced(lm):
        A, B = D4 + lm * D, -np.eye(N + 1)
        for row, bc in ((0, None), (N, None)):
            A[row] = 0; A[row, row] = 1; B[row] = 0
        A[1] = (D if edge == "clamped" else D2)[0]; B[1] = 0
        A[N - 1] = (D if edge == "clamped" else D2)[N]; B[N - 1] = 0
        z = sl.eigvals(A, B)
        z = z[np.isfinite(z)]
        z = z[np.abs(z) < 1e7]
        return np.abs(z.imag).max() > 1e-9 * np.abs(z).max()

    lo, hi = 200.0, 200.0
    while not coalesced(hi):
        lo, hi = hi, hi * 1.05
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if coalesced(mid) else (mid, hi)
    return hi


if __name__ == "__main__":
    for edge in ("pinned", "clamped"):
        for n in (2, 4, 6, 8, 10, 12, 16, 20):
            print(f"galerkin {edge:7s} {n:2d} modes: lambda/M = {galerkin_onset(edge, n):.9f}")
        for N in (60, 70, 80):
            print(f"chebyshev {edge:7s} N = {N}: lambda/M = {chebyshev_onset(edge, N):.5f}")
