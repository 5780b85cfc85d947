#!/usr/bin/env bash
# Map throughput (points per second) of the same points computed five ways:
#   taifun-run loop     a plain shell loop over taifun-run (the time history only: no motion
#                       classification or Lyapunov estimate), 1 core
#   point loop          a plain shell loop over `taifun-map point`, 1 core
#   point xargs -P N    the same commands, N at a time (no workflow engine), N cores
#   taifun-map run -j N the tool's own pool, N cores
#   snakemake --cores N workflows/map.smk, N cores
# Each map method's time includes the gather into the map file (taifun-run gives no map).
# The workflow's overhead per point: its wall time per point minus that of xargs -P N.
# Usage: bench/map_throughput.sh [BUILD_DIR] [RX_VALUES LAMBDA_VALUES [MAX_TAU [CORES]]]
#   default: build, 5 x 4 points (Rx = -40:0:10, lambda = 0:600:200), Max tau = 100, 2 cores
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$here/build}" && pwd)"
rx="${2:--40:0:10}" lam="${3:-0:600:200}" max_tau="${4:-100}" cores="${5:-2}"
work="$(mktemp -d /tmp/map_throughput.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$work"
for t in taifun-map taifun-run; do
  [[ -x $build/$t ]] || { echo "map_throughput: $build/$t not built" >&2; exit 1; }
done
command -v snakemake >/dev/null || { echo "map_throughput: snakemake not found" >&2; exit 1; }
# The shared small case (tests/data/pinned-2d-piston.inp) with this run's Max tau.
sed "s/^Max tau = .*/Max tau = $max_tau/" "$here/tests/data/pinned-2d-piston.inp" >case.inp
axes=(--axis "Pre-stress Rx=$rx" --axis "Lambda=$lam")
"$build/taifun-map" plan case.inp "${axes[@]}" >plan.txt
n=$(wc -l <plan.txt)
now() { date +%s.%N; }
declare -A secs
report() { secs[$1]=$(echo "$3 - $2" | bc -l); }

t=$(now)
mkdir -p runs
while IFS=$'\t' read -r key assignment; do
  sets=()
  IFS=';' read -ra parts <<<"$assignment"
  for p in "${parts[@]}"; do sets+=(--set "${p%%=*} = ${p#*=}"); done
  "$build/taifun-run" case.inp "${sets[@]}" -q -o "runs/$key.h5" 2>/dev/null || [[ $? == 3 ]]
done <plan.txt
report "taifun-run loop (1 core)" "$t" "$(now)"

t=$(now)
mkdir -p loop
while IFS=$'\t' read -r key _; do
  "$build/taifun-map" point case.inp "${axes[@]}" --key "$key" -o "loop/$key.h5" 2>/dev/null
done <plan.txt
"$build/taifun-map" gather case.inp "${axes[@]}" --points loop -o loop.h5 2>/dev/null
report "taifun-map point loop (1 core)" "$t" "$(now)"

t=$(now)
mkdir -p xargs
cut -f1 plan.txt | xargs -P "$cores" -I{} "$build/taifun-map" point case.inp "${axes[@]}" \
  --key {} -o xargs/{}.h5 2>/dev/null
"$build/taifun-map" gather case.inp "${axes[@]}" --points xargs -o xargs.h5 2>/dev/null
report "taifun-map point, xargs -P $cores" "$t" "$(now)"

t=$(now)
"$build/taifun-map" run case.inp "${axes[@]}" -j "$cores" --points pool -o pool.h5 2>/dev/null
report "taifun-map run -j $cores" "$t" "$(now)"

t=$(now)
snakemake -s "$here/workflows/map.smk" --cores "$cores" --quiet all \
  --config case=case.inp axes="Pre-stress Rx=$rx;Lambda=$lam" out=smk bin="$build" >smk.log 2>&1
report "snakemake --cores $cores" "$t" "$(now)"

echo "map throughput: $n points (Rx = $rx x lambda = $lam, 2-D pinned panel, piston theory, Max tau = $max_tau), $(nproc) CPUs"
printf '%-34s %9s %11s %13s\n' "method" "wall [s]" "points/s" "s per point"
for m in "taifun-run loop (1 core)" "taifun-map point loop (1 core)" "taifun-map point, xargs -P $cores" \
  "taifun-map run -j $cores" "snakemake --cores $cores"; do
  s=${secs[$m]}
  printf '%-34s %9.2f %11.2f %13.3f\n' "$m" "$s" "$(echo "$n / $s" | bc -l)" "$(echo "$s / $n" | bc -l)"
done
over=$(echo "(${secs["snakemake --cores $cores"]} - ${secs["taifun-map point, xargs -P $cores"]}) / $n" | bc -l)
printf 'Snakemake overhead: %.3f s wall per point on %s cores (%.3f core-s per point), vs xargs -P %s\n' \
  "$over" "$cores" "$(echo "$over * $cores" | bc -l)" "$cores"
