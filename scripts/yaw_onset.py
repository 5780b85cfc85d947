#!/usr/bin/env python3
"""The flutter onset against the flow angle (docs/piston.md "Yawed flow", docs/potential-flow.md
section 6): runs taifun-boundary --grid 'Flow angle=0:90:15' on pinned plates (a/b = 1 and 0.5,
M = 2, mu = 0.01) with classical piston theory (8 x 8 modes) and potential flow (6 x 6 modes,
undamped and with a modal damping ratio of 0.001) and writes a table (Markdown, stdout) and a
plot.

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


def onsets(build, model, ratio, zeta, tmp):
    inp = os.path.join(tmp, "case.inp")
    n = MODES[model]
    with open(inp, "w") as f:
        f.write(CASE + f"Aerodynamic model = '{model}'\nNumber of modes = {n}\n"
                f"Spanwise modes = {n}\nAspect ratio = {ratio}\n")
        if zeta > 0:
            f.write(f"Modal damping ratio = {zeta}\n")
    out = os.path.join(tmp, f"yaw_{model}_{ratio}_{zeta}.csv")
    subprocess.run([os.path.join(build, "taifun-boundary"), inp, "--grid", "Flow angle=0:90:15",
                    "-j", "2", "-q", "-o", out], check=True, env=dict(os.environ, TAIFUN_CACHE_DIR=tmp))
    rows = list(csv.DictReader(line for line in open(out) if not line.startswith("#")))
    return [float(r["flow_angle"]) for r in rows], [float(r["lambda_crit"]) for r in rows]


def main():
    build, png = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        # Potential flow also with a modal damping ratio of 0.001: undamped, the onset of some
        # angles is a weak flutter of the highest modes kept (docs/potential-flow.md section 6).
        curves = {(m, r, z): onsets(build, m, r, z, tmp)
                  for m, zs in (("piston", (0.0,)), ("potential", (0.0, 0.001)))
                  for r in (1.0, 0.5) for z in zs}
    angles = curves[("piston", 1.0, 0.0)][0]
    print("| model | a/b | ζ | " + " | ".join(f"{a:g}" for a in angles) + " |")
    print("|---" * (len(angles) + 3) + "|")
    for (m, r, z), (_, lam) in curves.items():
        print(f"| {m} ({MODES[m]}x{MODES[m]}) | {r:g} | {z:g} | "
              + " | ".join(f"{v:.2f}" for v in lam) + " |")
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for (m, r, z), (a, lam) in curves.items():
        if m == "potential" and z == 0:
            ax.plot(a, lam, "x", color="0.45",
                    label="potential, undamped" if r == 1.0 else None)
            continue
        ax.plot(a, lam, "o-" if m == "piston" else "s--",
                label=f"{m} ({MODES[m]}×{MODES[m]} modes{', ζ = 0.001' if z else ''}), a/b = {r:g}")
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
