#!/usr/bin/python3
"""The random sample of 300 linear cases of docs/boundary-method.md ("Validation"): pinned/clamped,
a/b in {0, 0.5, 1, 1.5, 2}, 4-12 streamwise and 1 or 3 spanwise modes, mu in {0, 0.01, 0.1}
(potential flow: 0.01 for 0, its input rule), Rx in {-5, 0, 10}, M uniform in [1.2, 3], classical
piston theory or potential flow, one seed. Each case is one taifun-boundary process per binary.

  scripts/boundary_sample.py OLD_BINARY NEW_BINARY WORKDIR

prints the exit statuses of both, the agreement where both answer and the wall time per case
(the process, the transform's build included: each binary has its own cache in WORKDIR)."""
import math
import os
import random
import statistics
import subprocess
import sys
import time

CASE = """Aerodynamic model = '{model}'
Boundary constraints = '{edges}'
Aspect ratio = {ab}
Number of modes = {nx}
Spanwise modes = {ny}
Density ratio = {mu}
Pre-stress Rx = {rx}
Nonlinear = .false.
Output to file = .false.
"""


def cases():
    rng = random.Random(20261222)
    out = []
    for _ in range(300):
        ab = rng.choice([0, 0.5, 1, 1.5, 2])
        c = dict(edges=rng.choice(["pinned", "clamped"]), ab=ab, nx=rng.randint(4, 12),
                 ny=1 if ab == 0 else rng.choice([1, 3]), mu=rng.choice([0, 0.01, 0.1]),
                 rx=rng.choice([-5, 0, 10]), mach=round(rng.uniform(1.2, 3.0), 3),
                 model=rng.choice(["piston", "potential"]))
        if c["model"] == "potential" and c["mu"] == 0:
            c["mu"] = 0.01
        out.append(c)
    return out


def run(binary, work, i, c):
    inp = os.path.join(work, f"case{i}.inp")
    with open(inp, "w") as f:
        f.write(CASE.format(**c))
    env = dict(os.environ, TAIFUN_CACHE_DIR=os.path.join(work, "cache"))
    t = time.time()
    try:
        r = subprocess.run([binary, inp, "--mach", str(c["mach"]), "-q", "-o", "-"],
                           capture_output=True, text=True, timeout=600, env=env)
        rc, out, err = r.returncode, r.stdout, r.stderr
    except subprocess.TimeoutExpired:
        rc, out, err = -1, "", "timeout"
    rows = [l.split(",") for l in out.splitlines() if l[:1].isdigit()]
    lam = float(rows[0][1]) if rows else math.nan
    return dict(rc=rc, lam=lam, seconds=time.time() - t, err=err.strip().splitlines()[:1])


def main():
    old_bin, new_bin, work = sys.argv[1:4]
    res = {}
    for tag, binary in (("old", old_bin), ("new", new_bin)):
        d = os.path.join(work, tag)
        os.makedirs(d, exist_ok=True)
        res[tag] = [run(binary, d, i, c) for i, c in enumerate(cases())]
    cs = cases()
    for model in ("piston", "potential", None):
        idx = [i for i, c in enumerate(cs) if model is None or c["model"] == model]
        print(f"{model or 'all'}: {len(idx)} cases")
        for tag in ("old", "new"):
            bad = [i for i in idx if res[tag][i]["rc"] != 0]
            t = [res[tag][i]["seconds"] for i in idx]
            print(f"  {tag}: exit != 0 in {len(bad)}; wall per case median {statistics.median(t):.3f} s,"
                  f" mean {statistics.mean(t):.3f} s")
        both = [i for i in idx if res["old"][i]["rc"] == 0 and res["new"][i]["rc"] == 0]
        rel = [(abs(res["new"][i]["lam"] - res["old"][i]["lam"]) / res["old"][i]["lam"], i)
               for i in both if res["old"][i]["lam"] > 0]
        same = [r for r, _ in rel if r <= 1e-6]
        print(f"  both answered {len(both)}: {len(same)} agree to <= 1e-6 (max "
              f"{max(same, default=0):.2g}); differ:")
        for r, i in rel:
            if r > 1e-6:
                print(f"    case {i} {cs[i]}: old {res['old'][i]['lam']:.8g} new "
                      f"{res['new'][i]['lam']:.8g}")
    for i, c in enumerate(cs):
        for tag in ("old", "new"):
            if res[tag][i]["rc"] != 0:
                print(f"{tag} exit {res[tag][i]['rc']}: case {i} {c}: {res[tag][i]['err']}")


if __name__ == "__main__":
    main()
