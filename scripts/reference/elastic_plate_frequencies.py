#!/usr/bin/env python3
"""Natural frequencies of the rectangular plate with rotational edge springs, independently of
TAIFUN's Ritz family: Galerkin with products of the EXACT eigenfunctions of the restrained beam
(X'''' = beta^4 X, X(0) = X(1) = 0, X'' = k X' at 0, X'' = -k X' at 1), in the hyperbolic form
  symmetric:     X = cos(beta u) - (cos(beta/2)/cosh(beta/2)) cosh(beta u),   u = x - 1/2
  antisymmetric: X = sin(beta u) - (sin(beta/2)/sinh(beta/2)) sinh(beta u)
with beta from the frequency equations 2 beta c + k (s + c t) = 0 and 2 beta s - k (c - s/t) = 0
(c, s, t = cos, sin, tanh of beta/2). Energy over D a^3/b (docs/structure.md):
  int [W_xx^2 + 2 r^2 W_xy^2 + r^4 W_yy^2] + k_x int [W_x(0,y)^2 + W_x(1,y)^2] dy
                                          + r^4 k_y int [W_y(x,0)^2 + W_y(x,1)^2] dx,
kinetic int W^2; omega = sqrt of the Rayleigh quotient (omega a^2 sqrt(rho h / D) for r = 1).
Integrals by 400-point Gauss-Legendre.

Usage: /usr/bin/python3 scripts/reference/elastic_plate_frequencies.py
"""
import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq

X, W = np.polynomial.legendre.leggauss(400)
X = 0.5 * (X + 1); W = 0.5 * W


def beta(k, m):
    if k == 0:
        return m * np.pi
    def f(b):
        c, s, t = np.cos(b / 2), np.sin(b / 2), np.tanh(b / 2)
        if np.isinf(k):
            return s + c * t if m % 2 else c - s / t
        return 2 * b * c + k * (s + c * t) if m % 2 else 2 * b * s - k * (c - s / t)
    return brentq(f, m * np.pi + 1e-9, (m + 0.5) * np.pi + 0.03, xtol=1e-15)


def beam(k, n, x):
    """values and derivatives 0..2 of the first n functions at x, and X'(0), X'(1)"""
    out = np.zeros((3, n, len(x))); ends = np.zeros((2, n))
    for m in range(1, n + 1):
        b = beta(k, m); u = x - 0.5
        if m % 2:
            a = np.cos(b / 2) / np.cosh(b / 2)
            f = [np.cos(b * u) - a * np.cosh(b * u), -b * np.sin(b * u) - a * b * np.sinh(b * u),
                 -b * b * np.cos(b * u) - a * b * b * np.cosh(b * u)]
            d = lambda uu: -b * np.sin(b * uu) - a * b * np.sinh(b * uu)
        else:
            a = np.sin(b / 2) / np.sinh(b / 2)
            f = [np.sin(b * u) - a * np.sinh(b * u), b * np.cos(b * u) - a * b * np.cosh(b * u),
                 -b * b * np.sin(b * u) - a * b * b * np.sinh(b * u)]
            d = lambda uu: b * np.cos(b * uu) - a * b * np.cosh(b * uu)
        for i in range(3): out[i, m - 1] = f[i]
        ends[0, m - 1], ends[1, m - 1] = d(-0.5), d(0.5)
    return out, ends


def plate(kx, ky, r, nx, ny, count=6):
    fx, ex = beam(kx, nx, X); fy, ey = beam(ky, ny, X)
    I = lambda A, B: (A * W) @ B.T
    x00, x11, x22 = I(fx[0], fx[0]), I(fx[1], fx[1]), I(fx[2], fx[2])
    y00, y11, y22 = I(fy[0], fy[0]), I(fy[1], fy[1]), I(fy[2], fy[2])
    sx = np.outer(ex[0], ex[0]) + np.outer(ex[1], ex[1])
    sy = np.outer(ey[0], ey[0]) + np.outer(ey[1], ey[1])
    # mode index j = n * nx + m (streamwise fastest, as TAIFUN)
    K = (np.kron(y00, x22) + 2 * r**2 * np.kron(y11, x11) + r**4 * np.kron(y22, x00)
         + (kx * np.kron(y00, sx) if np.isfinite(kx) else 0)
         + (r**4 * ky * np.kron(sy, x00) if np.isfinite(ky) else 0))
    M = np.kron(y00, x00)
    return np.sqrt(eigh(K, M, eigvals_only=True)[:count])


if __name__ == "__main__":
    for k in [0.0, 1.0, 10.0, 100.0, 1e3, 1e4, 1e6, np.inf]:
        print(f"square, k = {k:g}, 8x8:", np.array2string(plate(k, k, 1.0, 8, 8), precision=8))
    print("rectangle r = 2, kx = 10, ky = 100, 8x8:", np.array2string(plate(10.0, 100.0, 2.0, 8, 8), precision=8))
