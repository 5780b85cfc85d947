#!/usr/bin/env python3
"""The piston-theory flutter onset against the flow angle (docs/piston.md, "Yawed flow"): runs
taifun-boundary --grid 'Flow angle=0:90:15' on pinned plates (a/b = 1 and 0.5, 4 x 4 modes,
M = 2, classical piston theory, mu = 0.01) and writes a table (Markdown, stdout) and a plot.

Usage: /usr/bin/python3 scripts/yaw_onset.py BUILD-DIR OUT.png
"""
import csv
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASE = """Aerodynamic model = 'piston'
Boundary constraints = 'pinned'
Number of modes = 8
Spanwise modes = 8
Density ratio = 0.01
Mach number = 2
Nonlinear = .false.
Output to file = .false.
"""


def onsets(build, ratio, tmp):
    inp = os.path.join(tmp, "case.inp")
    with open(inp, "w") as f:
        f.write(CASE + f"Aspect ratio = {ratio}\n")
    out = os.path.join(tmp, f"yaw_{ratio}.csv")
    subprocess.run([os.path.join(build, "taifun-boundary"), inp, "--grid", "Flow angle=0:90:15",
                    "-q", "-o", out], check=True)
    rows = list(csv.DictReader(line for line in open(out) if not line.startswith("#")))
    return [float(r["flow_angle"]) for r in rows], [float(r["lambda_crit"]) for r in rows]


def main():
    build, png = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        curves = {r: onsets(build, r, tmp) for r in (1.0, 0.5)}
    angles = curves[1.0][0]
    print("| a/b | " + " | ".join(f"{a:g}" for a in angles) + " |")
    print("|---" * (len(angles) + 1) + "|")
    for r, (_, lam) in curves.items():
        print(f"| {r:g} | " + " | ".join(f"{v:.2f}" for v in lam) + " |")
    fig, ax = plt.subplots(figsize=(6, 4))
    for r, (a, lam) in curves.items():
        ax.plot(a, lam, "o-", label=f"a/b = {r:g}")
    ax.set_xlabel("flow angle Λ (deg from the edge a)")
    ax.set_ylabel("λ_crit = ρU²a³/D")
    ax.set_title("Pinned plate, classical piston theory, M = 2, μ = 0.01, 8×8 modes", fontsize=10)
    ax.set_xticks(angles)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=110)
    os.replace(png + ".tmp.png", png)


if __name__ == "__main__":
    main()
