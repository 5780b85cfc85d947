#!/usr/bin/env bash
# Whole-tool test of `Flow angle` (yawed flow, docs/piston.md): taifun-boundary --grid over the
# flow angle on a square pinned plate with piston theory gives onsets symmetric about 45
# degrees (0 = 90, 15 = 75, 30 = 60: the square with nx = ny) and equal at -30 and 30; the
# run's history records the angle; out-of-range angles and a yawed 2-D panel with potential flow
# are refused naming the identifier, with nothing written; potential flow's onsets have the
# same symmetries and a yawed potential-flow run marches.
source "$(dirname "$0")/lib.sh"
BND="$BUILD/taifun-boundary"
RUN="$BUILD/taifun-run"
MAP="$BUILD/taifun-map"
cd "$WORK"
export TAIFUN_CACHE_DIR="$WORK/cache"
cat > sq.inp <<'INP'
Aerodynamic model = 'piston'
Boundary constraints = 'pinned'
Aspect ratio = 1
Number of modes = 3
Spanwise modes = 3
Density ratio = 0.01
Mach number = 2
Nonlinear = .false.
Output to file = .false.
INP

"$BND" sq.inp --grid "Flow angle=-30:90:15" -q -o yaw.csv
expect_rc "a grid over the flow angle" 0 $?
expect_grep "the axis column" "^flow_angle,mach,lambda_crit," yaw.csv
SYM='
import csv, sys
lines = [l for l in open(sys.argv[1]) if not l.startswith("#")]
rows = {float(r["flow_angle"]): float(r["lambda_crit"]) for r in csv.DictReader(lines)}
assert len(rows) == 9, rows
for a, b in ((0, 90), (15, 75), (30, 60), (-30, 30)):
    assert abs(rows[a] - rows[b]) < 1e-6 * rows[a], (a, b, rows[a], rows[b])
assert abs(rows[45] - rows[0]) > 1e-3 * rows[0], rows
print("ok")
'
if /usr/bin/python3 -c "$SYM" yaw.csv > sym.txt 2>&1; then pass "onsets symmetric in the flow angle"; else fail "symmetry: $(cat sym.txt)"; fi

"$RUN" sq.inp --set "Flow angle = 30" --set "Lambda = 400" --set "Max tau = 0.5" --set "Output to file = .true." -q -o yaw.h5
expect_rc "a yawed run" 0 $?
if /usr/bin/python3 -c 'import h5py,sys; v=h5py.File(sys.argv[1])["input"].attrs["Flow angle"]; assert float(v)==30, v' yaw.h5 2>/dev/null; then
  pass "the history records the flow angle"; else fail "no Flow angle in /input of the history"; fi

"$MAP" plan sq.inp --axis "Flow angle=0,45" --axis "Lambda=300,400" --set "Max tau = 10" > plan.txt 2>plan.err
expect_rc "taifun-map plans a flow-angle axis" 0 $?

"$BND" sq.inp --set "Flow angle = 95" -q -o bad.csv 2>err.txt
expect_rc "an angle beyond 90 degrees" 1 $?
expect_grep "names the identifier and the rule" "Flow angle: must be >= -90 and <= 90 .got 95." err.txt
expect_no_file "nothing written for a bad angle" bad.csv
"$BND" sq.inp --set "Aerodynamic model = 'potential'" --set "Aspect ratio = 0" --set "Spanwise modes = 1" --set "Flow angle = 10" -q -o bad.csv 2>err.txt
expect_rc "potential flow with a yaw on the 2-D panel" 1 $?
expect_grep "names the identifier and why" "Flow angle: must be 0 for the 2-D panel .Aspect ratio = 0. with Aerodynamic model = 'potential'" err.txt
expect_no_file "nothing written for the yawed 2-D panel" bad.csv

# Potential flow, 2 x 2 modes: the p-method's onsets at -30, 30 agree, and 0 equals 90 on the
# square; a yawed run marches with its own (cached) table.
cat > pot.inp <<'INP'
Aerodynamic model = 'potential'
Boundary constraints = 'pinned'
Aspect ratio = 1
Number of modes = 2
Spanwise modes = 2
Density ratio = 0.1
Mach number = 2
Nonlinear = .false.
Output to file = .false.
INP
"$BND" pot.inp --grid "Flow angle=-30,0,30,90" -q -o pot.csv
expect_rc "a potential-flow grid over the flow angle" 0 $?
SYM2='
import csv, sys
lines = [l for l in open(sys.argv[1]) if not l.startswith("#")]
rows = {float(r["flow_angle"]): float(r["lambda_crit"]) for r in csv.DictReader(lines)}
for a, b in ((-30, 30), (0, 90)):
    assert abs(rows[a] - rows[b]) < 1e-5 * rows[a], (a, b, rows[a], rows[b])
assert abs(rows[30] - rows[0]) > 1e-3 * rows[0], rows
print("ok")
'
if /usr/bin/python3 -c "$SYM2" pot.csv > sym2.txt 2>&1; then pass "potential-flow onsets symmetric in the flow angle"; else fail "potential symmetry: $(cat sym2.txt)"; fi
"$RUN" pot.inp --set "Flow angle = 30" --set "Lambda = 300" --set "Max tau = 0.3" -q -o potyaw.h5
expect_rc "a yawed potential-flow run" 0 $?
finish
