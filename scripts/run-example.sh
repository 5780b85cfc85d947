#!/usr/bin/env bash
# Builds TAIFUN and runs the shipped example case (thesis appendix D) end to end:
# the time history goes to example-out/history.h5 and its log next to it.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/bootstrap.sh" "$here/build"
out="${TAIFUN_EXAMPLE_OUT:-$here/example-out}"
mkdir -p "$out"
"$here/build/taifun-run" "$here/examples/appendix-d.inp" \
  --set "Aerodynamic model = 'piston'" --set "Initial velocity (1) = 0.01" \
  --set "Delta tau = 0.00025" --set "Max tau = 2" \
  -o "$out/history.h5"
echo "example: wrote $out/history.h5" >&2
