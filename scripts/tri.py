#!/usr/bin/python3
"""Time resolution index (thesis 5.1, eq. 5.1) of a case: runs taifun-run at a sequence of
halved Delta tau and reports TRI = Fs |eps| r^p / (r^p - 1), eps = (f_coarse - f_fine)/f_fine,
r = 2, p = 1.75, for the critical value (the case's Automatic adjustment, Fs = 3 as in table
5.1) and for the LCO amplitude (a single run with the analysis, Fs = 1 as in table 5.2).

Usage: scripts/tri.py CASE.inp --dtau 0.001 --levels 5 [--what critical|amplitude|both]
       [--lambda-lco VALUE] [--taifun-run PATH] [--json] [--set 'Id = value' ...]
"""
import argparse
import json
import os
import subprocess
import sys

R, P = 2.0, 1.75


def tri(coarse, fine, fs):
    eps = (coarse - fine) / fine
    rp = R ** P
    return 100.0 * fs * abs(eps) * rp / (rp - 1.0), eps


def run(exe, case, sets):
    cmd = [exe, case, "--json", "-q"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode not in (0, 5):
        sys.exit(f"tri.py: {' '.join(cmd)}: exit {out.returncode}: {out.stderr.strip().splitlines()[-1:]}")
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--dtau", type=float, required=True, help="coarsest Delta tau")
    ap.add_argument("--levels", type=int, default=4, help="number of Delta tau values (halved each)")
    ap.add_argument("--what", choices=["critical", "amplitude", "both"], default="both")
    ap.add_argument("--lambda-lco", type=float, help="Lambda of the LCO run (default: 1.5 x the finest critical value)")
    ap.add_argument("--taifun-run", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "taifun-run"))
    ap.add_argument("--set", action="append", default=[], help="extra input override")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    dts = [a.dtau / 2 ** i for i in range(a.levels)]
    tmp = os.environ.get("TMPDIR", "/tmp")
    result = {"dtau": dts}
    crit = []
    if a.what in ("critical", "both"):
        for i, dt in enumerate(dts):
            j = run(a.taifun_run, a.case, a.set + [f"Delta tau = {dt!r}", "Automatic adjustment = .true.",
                    "Analyse solution = .true.", "Iteration status = .false.", "Keep interim solutions = .false.",
                    f"Output folder = '{tmp}/tri-{os.getpid()}-{i}'"])
            crit.append(j["critical"]["value"])
        result["critical"] = crit
        result["tri_critical"] = [tri(crit[i], crit[i + 1], 3.0)[0] for i in range(len(crit) - 1)]
    if a.what in ("amplitude", "both"):
        lam = a.lambda_lco if a.lambda_lco is not None else (1.5 * crit[-1] if crit else None)
        if lam is None:
            sys.exit("tri.py: --lambda-lco is needed with --what amplitude")
        amp = []
        for i, dt in enumerate(dts):
            j = run(a.taifun_run, a.case, a.set + [f"Delta tau = {dt!r}", f"Lambda = {lam!r}", "Automatic adjustment = .false.",
                    "Iteration status = .false.", "Analyse solution = .true.", "Plot solution = .false."])
            amp.append(j["analysis"]["amplitude"])
        result["lambda_lco"] = lam
        result["amplitude"] = amp
        result["tri_amplitude"] = [tri(amp[i], amp[i + 1], 1.0)[0] for i in range(len(amp) - 1)]
    if a.json:
        print(json.dumps(result))
        return
    print(f"{'dtau':>12} {'critical':>14} {'TRI %':>8} {'amplitude':>12} {'TRI %':>8}")
    for i, dt in enumerate(dts):
        c = f"{crit[i]:14.6g}" if crit else " " * 14
        tc = f"{result['tri_critical'][i - 1]:8.3f}" if crit and i else " " * 8
        am = f"{result['amplitude'][i]:12.6g}" if "amplitude" in result else " " * 12
        ta = f"{result['tri_amplitude'][i - 1]:8.3f}" if "amplitude" in result and i else " " * 8
        print(f"{dt:12.6g} {c} {tc} {am} {ta}")


if __name__ == "__main__":
    main()
