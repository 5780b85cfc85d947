#!/usr/bin/python3
"""2-D admittance kernels H(s), I(s) straight from the (corrected) wavenumber integrals.

Independent of the C++ ring/correlation evaluation.  For the 2-D panel (r = 0, Y == 1)
eq. (3.39)/(3.40) of the thesis, corrected as derived in docs/potential-flow.md, read

  H_ji(s) = -1/(2 pi M^2) int i alpha |alpha| exp(-i alpha s) J1(|alpha| s/M) G_ji dalpha
  I_ji(s) = -1/(2 pi M^2) int      |alpha| exp(-i alpha s) J1(|alpha| s/M) G_ji dalpha
  G_ji(alpha) = Xhat_i(alpha) conj(Xhat_j(alpha)),   Xhat(alpha) = int_0^1 X e^{-i alpha xi}

(row j = test function, column i = mode).  The integrand at -alpha is the complex conjugate
of the one at +alpha, so the kernels are real: H = -1/(pi M^2) Re int_0^inf ... .
The integrals converge slowly (|integrand| ~ alpha^-2.5 for pinned modes) and are
truncated at alpha = A; estimated error printed (A vs 2A).

Usage:
  /usr/bin/python3 scripts/reference/potential_kernels_spectral.py \
      --mach 1.6 --edge pinned --nx 2 --s 0.5 1.5 2.5 3.0
For s > s_max = M/(M-1) the result is zero up to the truncation error (finite memory).
"""
import argparse
import math
import os
import sys

import numpy as np
from scipy.special import j1

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import potential_freq_domain as ref  # noqa: E402  (mode transforms only)


def kernels_2d(M, edge, nx, s, A=6000.0, h=0.2, n=12):
    x0, w0 = ref.gl(n)
    edges = np.arange(0.0, A + h / 2, h)
    lo, hi = edges[:-1, None], edges[1:, None]
    al = (0.5 * (hi - lo) * x0[None, :] + 0.5 * (hi + lo)).ravel()
    w = (0.5 * (hi - lo) * w0[None, :]).ravel()
    Xh = [ref.mode_transform(edge, m, al) for m in range(1, nx + 1)]
    ker = al * np.exp(-1j * al * s) * j1(al * s / M)
    H = np.zeros((nx, nx))
    I = np.zeros((nx, nx))
    for j in range(nx):
        for i in range(nx):
            G = Xh[i] * np.conj(Xh[j])
            H[j, i] = -np.real(np.sum(w * 1j * al * ker * G)) / (math.pi * M * M)
            I[j, i] = -np.real(np.sum(w * ker * G)) / (math.pi * M * M)
    return H, I


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mach", type=float, default=1.6)
    ap.add_argument("--edge", default="pinned")
    ap.add_argument("--nx", type=int, default=2)
    ap.add_argument("--s", type=float, nargs="+", default=[0.5, 1.5, 2.5])
    ap.add_argument("--A", type=float, default=6000.0)
    a = ap.parse_args()
    print(f"M={a.mach} edge={a.edge} nx={a.nx} s_max={a.mach/(a.mach-1):.6f}")
    for s in a.s:
        H, I = kernels_2d(a.mach, a.edge, a.nx, s, A=a.A)
        H2, I2 = kernels_2d(a.mach, a.edge, a.nx, s, A=2 * a.A)
        eh = np.max(np.abs(H - H2))
        ei = np.max(np.abs(I - I2))
        np.set_printoptions(precision=12, linewidth=160)
        print(f"s={s}: (truncation change A->2A: H {eh:.1e}, I {ei:.1e})")
        print(" H (A=2*A0) =", repr(H2.ravel()))
        print(" I (A=2*A0) =", repr(I2.ravel()))


if __name__ == "__main__":
    main()
