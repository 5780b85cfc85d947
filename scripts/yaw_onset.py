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

CASE = """Boundary constraints = 'pinned'
Density ratio = 0.01
Mach number = 2
Nonlinear = .false.
Output to file = .false.
"""


MODES = {"piston": 8, "potential": 6}


def onsets(build, model, ratio, tmp):
    inp = os.path.join(tmp, "case.inp")
    n = MODES[model]
    with open(inp, "w") as f:
        f.write(CASE + f"Aerodynamic model = '{model}'\nNumber of modes = {n}\n"
                f"Spanwise modes = {n}\nAspect ratio = {ratio}\n")
    out = os.path.join(tmp, f"yaw_{model}_{ratio}.csv")
    subprocess.run([os.path.join(build, "taifun-boundary"), inp, "--grid", "Flow angle=0:90:15",
                    "-j", "2", "-q", "-o", out], check=True, env=dict(os.environ, TAIFUN_CACHE_DIR=tmp))
    rows = list(csv.DictReader(line for line in open(out) if not line.startswith("#")))
    return [float(r["flow_angle"]) for r in rows], [float(r["lambda_crit"]) for r in rows]


def main():
    build, png = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        curves = {(m, r): onsets(build, m, r, tmp) for m in ("piston", "potential")
                  for r in (1.0, 0.5)}
    angles = curves[("piston", 1.0)][0]
    print("| model | a/b | " + " | ".join(f"{a:g}" for a in angles) + " |")
    print("|---" * (len(angles) + 2) + "|")
    for (m, r), (_, lam) in curves.items():
        print(f"| {m} ({MODES[m]}x{MODES[m]}) | {r:g} | " + " | ".join(f"{v:.2f}" for v in lam) + " |")
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for (m, r), (a, lam) in curves.items():
        ax.plot(a, lam, "o-" if m == "piston" else "s--",
                label=f"{m} ({MODES[m]}×{MODES[m]} modes), a/b = {r:g}")
    ax.set_xlabel("flow angle Λ (deg from the edge a)")
    ax.set_ylabel("λ_crit = ρU²a³/D")
    ax.set_title("Pinned plate, M = 2, μ = 0.01: classical piston theory and potential flow",
                 fontsize=10)
    ax.set_xticks(angles)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=110)
    os.replace(png + ".tmp.png", png)


if __name__ == "__main__":
    main()
