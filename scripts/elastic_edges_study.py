#!/usr/bin/env python3
"""Flutter onset against the rotational edge stiffness k (Boundary constraints = 'elastic'):
the 2-D panel and the square plate, piston theory (coalescence, mu = 0, at M = sqrt 2 so that
lambda_crit / M is the classic lambda / beta) and potential flow (M = 2, mu = 0.1), with the
pinned and clamped onsets of the same mode counts beside. Runs taifun-boundary; writes
docs/elastic-edges-onsets.csv and docs/elastic-edges-onsets.png.

Usage: /usr/bin/python3 scripts/elastic_edges_study.py [BUILD_DIR]
"""
import csv, io, math, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

build = sys.argv[1] if len(sys.argv) > 1 else "build"
tool = os.path.join(build, "taifun-boundary")
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ks = [0, 0.1, 0.3, 1, 3, 10, 30, 100, 300, 1e3, 3e3, 1e4, 1e5, 1e6]
cases = {  # name: (aero, aspect, nx, ny, mach, mu, scale of lambda_crit)
    "2-D piston": ("piston", 0, 12, 1, math.sqrt(2), 0.0, 1 / math.sqrt(2)),
    "square piston": ("piston", 1, 10, 4, math.sqrt(2), 0.0, 1 / math.sqrt(2)),
    "2-D potential": ("potential", 0, 12, 1, 2.0, 0.1, 1.0),
    "square potential": ("potential", 1, 8, 2, 2.0, 0.1, 1.0),
}


def onset(aero, r, nx, ny, mach, mu, edges, k=None):
    text = (f"Aerodynamic model = '{aero}'\nBoundary constraints = '{edges}'\nAspect ratio = {r}\n"
            f"Density ratio = {mu}\nNumber of modes = {nx}\nSpanwise modes = {ny}\n"
            "Nonlinear = .false.\nOutput to file = .false.\n")
    if edges == "elastic":
        text += f"Rotational stiffness x = {k!r}\n"
        if r > 0:
            text += f"Rotational stiffness y = {k!r}\n"
    path = "/tmp/elastic_edges_study.inp"
    with open(path, "w") as f:
        f.write(text)
    out = subprocess.run([tool, path, "--mach", repr(mach), "-q", "-o", "-"], check=True,
                         capture_output=True, text=True).stdout
    rows = [l for l in out.splitlines() if not l.startswith("#")]
    return float(next(csv.DictReader(io.StringIO("\n".join(rows))))["lambda_crit"])


table = []
for name, (aero, r, nx, ny, mach, mu, s) in cases.items():
    pinned = onset(aero, r, nx, ny, mach, mu, "pinned") * s
    clamped = onset(aero, r, nx, ny, mach, mu, "clamped") * s
    for k in ks:
        table.append((name, f"{nx}x{ny}", k, onset(aero, r, nx, ny, mach, mu, "elastic", k) * s,
                      pinned, clamped))
    print(name, "done", file=sys.stderr)

with open(os.path.join(root, "docs/elastic-edges-onsets.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["case", "modes", "k", "onset", "pinned_onset", "clamped_onset"])
    for row in table:
        w.writerow([row[0], row[1], f"{row[2]:g}"] + [f"{v:.6f}" for v in row[3:]])

fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
for ax, kind, ylabel in ((axes[0], "piston", "lambda_crit / M (piston, mu = 0)"),
                         (axes[1], "potential", "lambda_crit (potential, M = 2, mu = 0.1)")):
    for name, color in ((f"2-D {kind}", "C0"), (f"square {kind}", "C1")):
        rows = [t for t in table if t[0] == name and t[2] > 0]
        ax.semilogx([t[2] for t in rows], [t[3] for t in rows], "o-", color=color,
                    label=f"{name} ({rows[0][1]} modes)")
        ax.axhline(rows[0][4], color=color, ls=":", lw=1)
        ax.axhline(rows[0][5], color=color, ls="--", lw=1)
    ax.set_xlabel("rotational edge stiffness k = K_r a / D")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{kind}: dotted pinned, dashed clamped", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(root, "docs/elastic-edges-onsets.png"), dpi=110)
