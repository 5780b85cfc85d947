#!/usr/bin/python3
"""Independent reference for the 2-D pinned panel limit cycle with piston theory.

Closed-form Galerkin matrices (sin modes, no quadrature) and SciPy's DOP853 integrator
(no Adams-Bashforth): W(xi=0.75) LCO amplitude for lambda/M = 500, mu/M = 0.01, nu = 0.3,
immovable edges (n_x = 6 (1-nu^2) int W'^2). Used by tests/integrate_marching_test.cpp.
Run: /usr/bin/python3 scripts/reference/lco_2d_pinned.py [modes ...]
"""
import sys

import numpy as np
from scipy.integrate import solve_ivp


def amplitude(n, lm=500.0, mom=0.01, nu=0.3, T=20.0):
    k = np.arange(1, n + 1)
    K = np.diag((k * np.pi) ** 4 / 2)
    A = np.zeros((n, n))
    for j in range(1, n + 1):
        for m in range(1, n + 1):
            if (j + m) % 2 == 1:
                A[j - 1, m - 1] = 2.0 * j * m / (j * j - m * m)
    g = np.sqrt(lm * mom)
    kk = (k * np.pi) ** 2 / 2

    def rhs(t, y):
        q, v = y[:n], y[n:]
        nx = 6 * (1 - nu * nu) * np.sum(q * q * kk)
        f = K @ q + lm * A @ q + nx * kk * q
        return np.concatenate([v, -g * v - 2 * f])

    y0 = np.zeros(2 * n)
    y0[0] = 1e-4
    sol = solve_ivp(rhs, (0, T), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(0.75 * T, T, 200001)
    w = np.sin(k * np.pi * 0.75) @ sol.sol(t)[:n]
    return np.max(np.abs(w))


if __name__ == "__main__":
    for n in [int(a) for a in sys.argv[1:]] or [4, 6, 8]:
        print(f"modes {n}: max |W(0.75)| = {amplitude(n):.6f}")
