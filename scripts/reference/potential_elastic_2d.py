#!/usr/bin/python3
"""Independent reference for the potential-flow force of ELASTICALLY RESTRAINED edges, 2-D panel.

The restrained beam's functions (docs/structure.md, "Elastically restrained edges") are built
here again in numpy, from their definition alone: the Ritz eigenvectors of
int X''^2 + k [X'(0)^2 + X'(1)^2] over int X^2 in {sin q pi x, q = 1..32} U {1 - cos 2 pi x,
cos pi x - cos 3 pi x}, normalized to int X^2 = 1/2 with int X_m sin(m pi x) > 0. The force is
then the direct wavenumber integral of potential_freq_domain.py (its force_2d, the transfer
function nu^2 / sqrt(M^2 nu^2 + alpha^2), nothing of TAIFUN's ring kernels or correlations),
with these functions' transforms in closed form. The accuracy is estimated from a second run with
twice the wavenumber range and finer panels ("est_rel_err").

Usage (the JSON in this folder was produced by exactly this command):
  /usr/bin/python3 scripts/reference/potential_elastic_2d.py \
      --out scripts/reference/potential_reference_elastic_2d.json
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import scipy.linalg

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import potential_freq_domain as pfd  # noqa: E402

PI = math.pi
SINES = 32
CLAMPED = [{0: 1.0, 2: -1.0}, {1: 1.0, 3: -1.0}]  # cosine coefficients of the two clamped functions


def elastic_coefficients(k, count):
    """Sine (q = 1..SINES) and cosine (p = 0..3) coefficients of X_1..X_count."""
    x, w = np.polynomial.legendre.leggauss(400)
    x, w = 0.5 * (x + 1), 0.5 * w
    V0, V2 = [], []
    for q in range(1, SINES + 1):
        V0.append(np.sin(q * PI * x))
        V2.append(-(q * PI) ** 2 * np.sin(q * PI * x))
    for c in CLAMPED:
        V0.append(sum(a * np.cos(p * PI * x) for p, a in c.items()))
        V2.append(sum(-a * (p * PI) ** 2 * np.cos(p * PI * x) for p, a in c.items()))
    V0, V2 = np.array(V0), np.array(V2)
    Mm = (V0 * w) @ V0.T
    K = (V2 * w) @ V2.T
    s0 = np.array([q * PI for q in range(1, SINES + 1)] + [0.0, 0.0])          # X'(0)
    s1 = np.array([q * PI * (-1) ** q for q in range(1, SINES + 1)] + [0.0, 0.0])  # X'(1)
    K = K + k * (np.outer(s0, s0) + np.outer(s1, s1))
    lam, U = scipy.linalg.eigh(K, Mm)
    out = []
    for m in range(count):
        u = U[:, m] / math.sqrt(2.0 * U[:, m] @ Mm @ U[:, m])
        if (Mm @ u)[m] < 0:
            u = -u
        cos = np.zeros(4)
        for c, a in zip(CLAMPED, u[SINES:]):
            for p, v in c.items():
                cos[p] += v * a
        out.append((u[:SINES], cos, math.sqrt(lam[m])))
    return out


def install_elastic(k, count):
    """potential_freq_domain.mode_terms for the word 'elastic': the functions of stiffness k."""
    coef = elastic_coefficients(k, count)
    base = pfd.mode_terms

    def terms(edge, m):
        if edge != "elastic":
            return base(edge, m)
        s, c, _ = coef[m - 1]
        t = []
        for q in range(1, SINES + 1):  # sin = (e^{i q pi x} - e^{-i q pi x}) / 2i
            t += [(q, s[q - 1] / 2j), (-q, -s[q - 1] / 2j)]
        t.append((0, c[0]))
        for p in range(1, 4):
            t += [(p, c[p] / 2), (-p, c[p] / 2)]
        return t

    pfd.mode_terms = terms
    return coef


CASES = [  # M, k, modes, p
    (2.0, 10.0, 4, 0.5 + 1.0j),
    (1.3, 1.0, 3, 0.2 + 0.8j),
    (3.0, 100.0, 4, 1.0 + 0.5j),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    out = []
    for M, k, n, p in CASES:
        coef = install_elastic(k, n)
        q1 = pfd.force_2d(M, "elastic", n, p, A=4000.0, h=0.5, n=16)
        q2 = pfd.force_2d(M, "elastic", n, p, A=8000.0, h=0.25, n=16)
        err = float(np.abs(q2 - q1).max() / np.abs(q2).max())
        print(f"M={M} k={k} {n} modes p={p}: est_rel_err={err:.2e}, omega={[round(c[2], 6) for c in coef]}")
        out.append({"mach": M, "stiffness": k, "nx": n, "p": [p.real, p.imag], "est_rel_err": err,
                    "omega": [c[2] for c in coef], "re": q2.real.tolist(), "im": q2.imag.tolist()})
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
