#!/usr/bin/env bash
# The measured table of docs/structure.md ("Cost of the membrane force"): CPU time (user + sys)
# and peak resident memory of whole taifun-run processes, nonlinear against linear, for the
# square pinned plate, piston theory, immovable edges, dtau 5e-4, tau 5 (10^4 steps).
#   bench/membrane_table.sh [TAIFUN_RUN] [SIZES...]      e.g. bench/membrane_table.sh build/taifun-run 6x3 12x3
# Sizes default to 6x3 12x3 12x5 16x6. Runs one process at a time under nice (shared machine).
set -euo pipefail
run=${1:-build/taifun-run}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(6x3 12x3 12x5 16x6)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/square.inp" <<INP
Output folder = $work/out
Output to shell = .false.
Output to file = .false.
Mach number = 2
Aspect ratio = 1
Lambda = 800
Density ratio = 0.1
Poisson ratio = 0.3
Boundary constraints = 'pinned'
Zero edge displacement = .true.
Aerodynamic model = 'piston'
Delta tau = 5e-4
Max tau = 5
Initial displ. (1) = 0.1
INP
measure() {  # prints "cpu_seconds peak_MB"
  /usr/bin/time -f "%U %S %M" -o "$work/time" nice -n 5 "$run" -q "$work/square.inp" \
    -o "$work/h.h5" "$@" >/dev/null
  awk '{printf "%.2f %.0f\n", $1 + $2, $3 / 1024}' "$work/time"
}
echo "| modes (streamwise x spanwise) | nonlinear | linear | ratio | memory (nonlinear) |"
echo "|---|---|---|---|---|"
for s in "${sizes[@]}"; do
  mx=${s%x*} my=${s#*x}
  set -- --set "Number of modes = $mx" --set "Spanwise modes = $my"
  read -r tn mn < <(measure "$@" --set "Nonlinear = .true.")
  read -r tl ml < <(measure "$@" --set "Nonlinear = .false.")
  ratio=$(awk -v a="$tn" -v b="$tl" 'BEGIN { if (b > 0) printf "%.1f", a / b; else print "-" }')
  echo "| $mx x $my ($((mx * my))) | $tn s | $tl s | $ratio | $mn MB |"
done
