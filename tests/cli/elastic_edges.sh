#!/usr/bin/env bash
# Elastically restrained edges (Boundary constraints = 'elastic', docs/structure.md): the limits
# k -> 0 and k -> infinity of the flutter onset (piston theory and potential flow) against the
# pinned and clamped cases, time marching across the onset, the files' records and the input
# errors.
source "$(dirname "$0")/lib.sh"
BND="$BUILD/taifun-boundary"
RUN="$BUILD/taifun-run"
AN="$BUILD/taifun-analyze"
SURF="$BUILD/taifun-surface"
cd "$WORK"
export TAIFUN_CACHE_DIR="$WORK/cache"
# 2-D panel, piston theory without aerodynamic damping (mu = 0): the coalescence onset; at
# M = sqrt 2 (beta = 1) lambda_crit / M = lambda_crit / sqrt 2.
M=1.4142135623730951
cat > e2d.inp <<'INP'
Aerodynamic model = 'piston'
Boundary constraints = 'elastic'
Rotational stiffness x = 10
Aspect ratio = 0
Density ratio = 0
Number of modes = 12
Nonlinear = .false.
Output to file = .false.
INP
sed "s/'elastic'/'pinned'/; /Rotational/d" e2d.inp > pinned.inp
sed "s/'elastic'/'clamped'/; /Rotational/d" e2d.inp > clamped.inp
# lambda_crit of the (last) point of a boundary CSV, by its column name.
onset() { awk -F, '/^#/ {next} !c {for (i = 1; i <= NF; i++) if ($i == "lambda_crit") c = i; next} {v = $c} END {print v}' "$1"; }
close() {  # close NAME A B REL: |A/B - 1| <= REL
  if awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN {d = a / b - 1; exit !(d <= t && -d <= t)}'; then
    pass "$1 ($2 vs $3, rel $4)"
  else
    fail "$1: $2 vs $3 differ by more than $4 relative"
  fi
}

if group piston_limits; then
"$BND" e2d.inp --mach $M -q -o k10.csv --set 'Rotational stiffness x = 0'
"$BND" pinned.inp --mach $M -q -o pinned.csv
expect_rc "pinned onset" 0 $?
close "k = 0 is the pinned onset (343.35 lambda/M)" "$(onset k10.csv)" "$(onset pinned.csv)" 1e-12
"$BND" e2d.inp --mach $M -q -o big.csv --set 'Rotational stiffness x = 1e6'
"$BND" clamped.inp --mach $M -q -o clamped.csv
# The clamped onset: 636.5691 lambda/M in the continuum; with 12 modes the clamped-beam
# eigenfunctions give 636.56555 (scripts/reference/clamped_coalescence_bases.py), the
# restrained family at k = 1e6 5.2e-6 below (the 1/k approach), TAIFUN's trig clamped basis
# 636.6192 (8e-5 above the continuum).
big=$(awk -v l="$(onset big.csv)" 'BEGIN {printf "%.6f", l / sqrt(2)}')
close "k = 1e6 against the clamped-beam Galerkin (12 modes)" "$big" 636.565550 1e-5
close "k = 1e6 against the continuum clamped onset" "$big" 636.5691 1e-4
close "k = 1e6 against today's clamped basis (12 modes)" "$(onset big.csv)" "$(onset clamped.csv)" 1e-4
# In between, monotone in k (stiffer edges flutter later).
"$BND" e2d.inp -q -o grid.csv --set "Mach number = $M" \
  --grid 'Rotational stiffness x=0,1,10,100,1000,10000,1000000'
expect_rc "a map over the edge stiffness" 0 $?
expect_grep "the map's axis is the stiffness" "^rotational_stiffness_x,mach,lambda_crit" grid.csv
if awk -F, '/^#|^rot/ {next} {if (n++ && $3 <= prev) bad = 1; prev = $3} END {exit bad}' grid.csv; then
  pass "onset increases with k"
else
  fail "onset not monotone in k"; cat grid.csv >&2
fi
fi

if group square_limits; then
# The square plate, piston theory, mu = 0, M = 2, 12 x 12 modes (the spanwise coupling makes both
# bases converge slowly: at 12 x 8 they differ by 1e-3; at 12 x 12 the trig clamped basis gives
# 1702.3341, the restrained family at k = 1e6 1702.3065, 1.6e-5 apart, pinned 1025.2658).
cat > sq.inp <<'INP'
Aerodynamic model = 'piston'
Boundary constraints = 'elastic'
Rotational stiffness x = 0
Rotational stiffness y = 0
Aspect ratio = 1
Density ratio = 0
Mach number = 2
Number of modes = 12
Spanwise modes = 12
Nonlinear = .false.
Output to file = .false.
INP
sed "s/'elastic'/'pinned'/; /Rotational/d" sq.inp > sq_pinned.inp
sed "s/'elastic'/'clamped'/; /Rotational/d" sq.inp > sq_clamped.inp
"$BND" sq.inp -q -o sq0.csv
"$BND" sq_pinned.inp -q -o sqp.csv
expect_rc "square pinned onset" 0 $?
close "square, k = 0 is the pinned onset (12 x 12)" "$(onset sq0.csv)" "$(onset sqp.csv)" 1e-12
"$BND" sq.inp -q -o sqbig.csv --set 'Rotational stiffness x = 1e6' --set 'Rotational stiffness y = 1e6'
"$BND" sq_clamped.inp -q -o sqc.csv
expect_rc "square clamped onset" 0 $?
close "square, k = 1e6 against the clamped basis (12 x 12)" "$(onset sqbig.csv)" "$(onset sqc.csv)" 1e-4
fi

if group potential_limits; then
# Potential flow, 2-D, M = 2, mu = 0.1, 12 modes: k = 0 is the pinned onset; k = 1e6 within
# 1e-4 of the clamped one (1109.888 and 1109.963).
sed "s/'piston'/'potential'/; s/Density ratio = 0/Density ratio = 0.1/" e2d.inp > pe.inp
"$BND" pe.inp --mach 2 -q -o pe0.csv --set 'Rotational stiffness x = 0' --set 'Number of modes = 6'
sed "s/'elastic'/'pinned'/; /Rotational/d" pe.inp > pep.inp
"$BND" pep.inp --mach 2 -q -o pep.csv --set 'Number of modes = 6'
close "potential flow: k = 0 is the pinned onset" "$(onset pe0.csv)" "$(onset pep.csv)" 1e-12
"$BND" pe.inp --mach 2 -q -o pe6.csv --set 'Rotational stiffness x = 1e6'
sed "s/'elastic'/'clamped'/; /Rotational/d" pe.inp > pec.inp
"$BND" pec.inp --mach 2 -q -o pec.csv
close "potential flow: k = 1e6 is the clamped onset" "$(onset pe6.csv)" "$(onset pec.csv)" 1e-4
fi

if group marching; then
# Time marching with the elastic modes (linear, piston, mu = 0.01, k = 10, 6 modes): 3 %
# below the eigenvalue onset the motion decays, 3 % above it grows.
sed "s/Density ratio = 0/Density ratio = 0.01/; s/Number of modes = 12/Number of modes = 6/" \
  e2d.inp > m.inp
"$BND" m.inp --mach 2 -q -o m.csv
lc=$(onset m.csv)
for f in 0.97 1.03; do
  lam=$(awk -v a="$lc" -v b="$f" 'BEGIN {printf "%.6f", a * b}')
  "$RUN" m.inp --set "Mach number = 2" --set "Lambda = $lam" --set "Max tau = 8" \
    --set "Output to file = .true." --set "Initial displ. (1) = 0.01" -q -o "m$f.h5"
  "$AN" "m$f.h5" --json -q --start-at 3 --skip-until 3 > "m$f.json"
done
expect_grep "3% below lambda_crit decays" '"classification": "damped"' m0.97.json
expect_grep "3% above lambda_crit grows (excited, or past the |w/h| bound)" '"classification": "excited"|"motion": "diverged"' m1.03.json
pycheck "the history records the edges and the stiffness" h5py "
import h5py
g = h5py.File('m1.03.h5', 'r')['model']
word = lambda v: v.decode() if isinstance(v, bytes) else v
assert word(g.attrs['edges']) == 'elastic', g.attrs['edges']
assert g.attrs['stiffness_x'] == 10.0 and g.attrs['stiffness_y'] == 0.0
"
# Nonlinear (von Karman, immovable edges): the LCO amplitude squared is linear in lambda near a
# supercritical onset; from 3 % and 6 % above the boundary it extrapolates to zero at
# 0.9992 lambda_crit (measured; within 1 % asked).
for f in 1.03 1.06; do
  lam=$(awk -v a="$lc" -v b="$f" 'BEGIN {printf "%.6f", a * b}')
  "$RUN" m.inp --set "Mach number = 2" --set "Lambda = $lam" --set "Max tau = 60" \
    --set "Nonlinear = .true." --set "Zero edge displacement = .true." \
    --set "Initial displ. (1) = 0.01" -q -o "n$f.h5"
  "$AN" "n$f.h5" --json -q --start-at 40 --skip-until 40 > "n$f.json"
done
pycheck "nonlinear LCO amplitude^2 vanishes at the boundary (1 %)" json "
import json
a = [json.load(open(f))['lco_amplitude'] for f in ('n1.03.json', 'n1.06.json')]
zero = 1.03 - a[0] ** 2 * 0.03 / (a[1] ** 2 - a[0] ** 2)
print('amplitudes', a, 'onset at', zero, 'lambda_crit')
assert abs(zero - 1) < 0.01, zero
"
"$SURF" m1.03.h5 -o surf.h5 --nx 11 -q
expect_rc "taifun-surface evaluates the elastic modes" 0 $?
pycheck "surface file: the stiffness, and w = 0 on the edges" h5py "
import h5py, numpy as np
s = h5py.File('surf.h5', 'r')
word = lambda v: v.decode() if isinstance(v, bytes) else v
assert word(s.attrs['edges']) == 'elastic' and s.attrs['stiffness_x'] == 10.0
w = s['w'][...]
assert np.abs(w[..., 0]).max() < 1e-9 * max(np.abs(w).max(), 1) and np.abs(w[..., -1]).max() < 1e-9 * max(np.abs(w).max(), 1)
"
fi

if group input_errors; then
sed '/Rotational stiffness x/d' e2d.inp > missing.inp
"$BND" missing.inp --mach 2 -q -o x.csv 2>err.txt
expect_rc "a missing stiffness" 1 $?
expect_grep "names the identifier and the rule" "missing.inp.*Rotational stiffness x: must be given with Boundary constraints = 'elastic'" err.txt
"$BND" e2d.inp --mach 2 -q -o x.csv --set 'Rotational stiffness x = -1' 2>err.txt
expect_rc "a negative stiffness" 1 $?
expect_grep "negative: the rule" "Rotational stiffness x.*>= 0" err.txt
printf 'Rotational stiffness x = 3\n' >> pinned.inp
"$BND" pinned.inp --mach 2 -q -o x.csv 2>err.txt
expect_rc "a stiffness for pinned edges" 1 $?
expect_grep "names file, line and rule" "pinned.inp:[0-9]+.*Rotational stiffness x: is the stiffness of elastic edges" err.txt
"$BND" e2d.inp --mach 2 -q -o x.csv --set 'Rotational stiffness y = 3' 2>err.txt
expect_rc "side edges of the 2-D panel" 1 $?
expect_grep "no side edges" "Rotational stiffness y: the two-dimensional panel" err.txt
sed 's/Aspect ratio = 0/Aspect ratio = 1/' e2d.inp > sq.inp
"$BND" sq.inp --mach 2 -q -o x.csv 2>err.txt
expect_rc "a plate needs the y stiffness too" 1 $?
expect_grep "y required" "Rotational stiffness y: must be given" err.txt
"$BND" e2d.inp --mach 2 -q -o x.csv --set 'Number of modes = 13' 2>err.txt
expect_rc "more elastic modes than the family has" 1 $?
expect_grep "the limit" "Number of modes: must be <= 12 with Boundary constraints = 'elastic'" err.txt
# taifun-admittance: --stiffness KX[,KY] with --bc elastic, required and refused as the input is.
ADM="$BUILD/taifun-admittance"
"$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc elastic --ds 0.05 -o a.h5 2>err.txt
expect_rc "taifun-admittance --bc elastic without --stiffness" 1 $?
expect_grep "names the option" "^taifun-admittance: --stiffness: required with --bc elastic" err.txt
"$ADM" --mach 2 --aspect-ratio 1 --modes 3x2 --bc elastic --stiffness 10 --ds 0.05 -o a.h5 2>err.txt
expect_rc "a plate needs KX,KY" 1 $?
expect_grep "KY required" "^taifun-admittance: --stiffness: KX,KY required" err.txt
"$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc pinned --stiffness 10 --ds 0.05 -o a.h5 2>err.txt
expect_rc "--stiffness with pinned edges" 1 $?
"$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc elastic --stiffness -1 --ds 0.05 -o a.h5 2>err.txt
expect_rc "a negative --stiffness" 1 $?
"$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc elastic --stiffness 10 --ds 0.05 -q -o a.h5
expect_rc "an elastic table" 0 $?
k10=$("$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc elastic --stiffness 10 --ds 0.05 --print-key)
kp=$("$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc pinned --ds 0.05 --print-key)
k0=$("$ADM" --mach 2 --aspect-ratio 0 --modes 3 --bc elastic --stiffness 0 --ds 0.05 --print-key)
if [[ -n "$k10" && "$k10" != "$kp" && "$k0" != "$kp" && "$k0" != "$k10" ]]; then
  pass "cache keys: elastic k = 10, k = 0 and pinned differ"
else
  fail "cache keys: $k10 $k0 $kp"
fi
pycheck "the table records the stiffness" h5py "
import h5py
f = h5py.File('a.h5', 'r')
word = lambda v: v.decode() if isinstance(v, bytes) else v
assert word(f.attrs['edges']) == 'elastic' and f.attrs['stiffness_x'] == 10.0
assert 'stiffness_y' not in f.attrs  # 0 is left out (the 2-D panel)
"
fi

finish
