#!/usr/bin/env bash
# Builds TAIFUN and runs the thesis's own example (appendix D: 12 clamped modes, a/b = 1,
# M = 1.35, mu = 0.1, full linearized potential flow, Delta tau = 0.001) as the program's main
# job: the automatic critical-value search of lambda with the in-run analysis (only `Analyse
# solution` and an initial velocity changed), beside the frequency-domain boundary of the same
# case (taifun-boundary, p-method), and a PNG of the last run's history.
# Outputs in example-out/ (TAIFUN_EXAMPLE_OUT): study.h5 (the search), study_runs/ (each run's
# history), boundary.csv, last-history.png, and the logs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/bootstrap.sh" "$here/build"
out="${TAIFUN_EXAMPLE_OUT:-$here/example-out}"
mkdir -p "$out"
rm -rf "$out/study_runs"
case="$here/examples/appendix-d.inp"
t0=$(date +%s.%N)

# 1. The search (time marching, exponential integrator; every run ends when the analysis has
#    identified the motion). Surfaces off: 23 runs x a 50 x 50 grid are not the point here.
set +e
"$here/build/taifun-run" "$case" \
  --set "Analyse solution = .true." --set "Initial velocity (1) = 0.01" \
  --set "Plot surface solution = .false." \
  --json -o "$out/study.h5" >"$out/study.json" 2>"$out/search.log"
rc=$?
set -e
if [[ $rc -ne 0 ]]; then
  tail -5 "$out/search.log" >&2
  echo "example: the critical-value search failed (exit $rc), log: $out/search.log" >&2
  exit "$rc"
fi
t1=$(date +%s.%N)

# 2. The frequency-domain boundary of the same case (linear: membrane forces off; p-method with
#    the exact kernels).
"$here/build/taifun-boundary" "$case" -q -o "$out/boundary.csv" 2>"$out/boundary.log"
t2=$(date +%s.%N)

/usr/bin/python3 - "$out/study.json" "$out/boundary.csv" "$t0" "$t1" "$t2" <<'PY'
import csv, json, sys
j = json.load(open(sys.argv[1]))
search, runs = j["critical"]["value"], len(j["evaluations"])
rows = [line for line in open(sys.argv[2]) if not line.startswith("#")]
boundary = float(next(csv.DictReader(rows))["lambda_crit"])
t0, t1, t2 = map(float, sys.argv[3:6])
print("example: appendix D (12 clamped modes, a/b = 1, M = 1.35, mu = 0.1, potential flow)")
print(f"  lambda_crit, time-marching search:        {search:.2f} ({runs} runs, {t1 - t0:.1f} s)")
print(f"  lambda_crit, p-method (taifun-boundary):  {boundary:.2f} ({t2 - t1:.1f} s)")
print(f"  difference: {100 * (search / boundary - 1):+.2f} %")
PY

# 3. The last run of the search (the last bisection, next to the boundary) as a PNG.
last=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["evaluations"][-1]["history"])' "$out/study.json")
if /usr/bin/python3 -c "import matplotlib, h5py" 2>/dev/null; then
  /usr/bin/python3 "$here/scripts/taifun_plot.py" history --log "$last" -o "$out/last-history.png"
  echo "  history of the last run: $out/last-history.png ($(basename "$last"))"
else
  echo "  no PNG: /usr/bin/python3 has no matplotlib or h5py (apt-get install python3-matplotlib python3-h5py); history: $last"
fi
echo "example: wrote $out/study.h5 and $out/boundary.csv in $(( $(date +%s) - ${t0%.*} )) s" >&2
