#!/usr/bin/env bash
# Laminated panels through the study tools: indexed identifiers as axes of taifun-boundary --grid
# and taifun-map --axis (one ply, plies that move together, negated indices for a balanced
# [+t/-t/-t/+t] stack; study/grid.hpp), each grid point equal to the case run with the same
# --set lines, the axis name/identifier/units in the CSV, the boundary file and the map file
# (schemas), an index the case does not have refused by name (exit 1, nothing written), a
# --set on an axis index refused, a map with Delta tau = 'auto' over a ply angle, taifun-surface
# of a laminate's history, and the boundary plot over a ply angle (q_crit per point).
source "$(dirname "$0")/lib.sh"
BND="$BUILD/taifun-boundary"
MAP="$BUILD/taifun-map"
PLOT="$SRC/scripts/taifun_plot.py"
cd "$WORK"

# A 0.3 m square carbon/epoxy panel, [30/-30/-30/30] of 0.5 mm plies, pinned, 4 x 2 modes,
# piston theory at 10 km, Mach 2 (D16, D26 != 0).
{
  cat <<'INP'
Dimensioned values = .true.
Edge a = 0.3
Edge b = 0.3
Boundary constraints = 'pinned'
Number of modes = 4
Spanwise modes = 2
Zero edge displacement = .true.
Plate model = 'laminate'
Material E1 (1) = 181e9
Material E2 (1) = 10.3e9
Material G12 (1) = 7.17e9
Material nu12 (1) = 0.28
Material density (1) = 1590
Flight condition = 'altitude'
Altitude = 10000
Mach number = 2
Aerodynamic model = 'piston'
Delta tau = 'auto'
Max tau = 10
Initial displ. (1) = 0.1
Output to file = .false.
INP
  k=1
  for t in 30 -30 -30 30; do
    printf 'Ply material (%d) = 1\nPly angle (%d) = %s\nPly thickness (%d) = 0.5e-3\n' $k $k $t $k
    k=$((k + 1))
  done
} > lam.inp

# --grid over the balanced angle: the CSV column, and every point equal to the case with the
# same four --set lines.
"$BND" lam.inp --grid 'Ply angle (1,-2,-3,4)=0:90:45' -q -o grid.csv 2>grid.err
expect_rc "--grid 'Ply angle (1,-2,-3,4)=0:90:45'" 0 $?
expect_grep "the CSV column is named by the identifier and its indices" '^ply_angle_1_m2_m3_4,mach,lambda_crit' grid.csv
ok=1
for t in 0 45 90; do
  "$BND" lam.inp --set "Ply angle (1) = $t" --set "Ply angle (2) = -$t" --set "Ply angle (3) = -$t" \
    --set "Ply angle (4) = $t" -q -o one.csv 2>one.err || ok=0
  want=$(grep -v "^#" one.csv | sed -n 2p)
  got=$(grep -v '^#' grid.csv | grep "^$t," | cut -d, -f2-)
  [[ -n "$want" && "$got" == "$want" ]] || { ok=0; echo "    angle $t: grid '$got', --set '$want'" >&2; }
done
[[ $ok == 1 ]] && pass "each grid point equals the case with the same --set lines (every column)" \
               || fail "a grid point differs from its --set case"
# The onset moves with the angle (the axis reaches the laminate): q_crit at 0 deg > at 90 deg.
$PY - grid.csv <<'PY' >chk.out 2>&1 && pass "q_crit falls from 0 to 90 deg (fibres along / across the flow)" || { fail "q_crit over the ply angle"; cat chk.out >&2; }
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))
q = {float(r['ply_angle_1_m2_m3_4']): float(r['q_crit_pa']) for r in rows}
assert sorted(q) == [0, 45, 90], q
assert q[0] > 1.5 * q[45] > 1.5 * q[90], q
PY

# The boundary file: coordinate, identifier and units; schema.
"$BND" lam.inp --grid 'Ply angle (1,-2,-3,4)=0,45' --grid 'Mach number=2,3' -q -o grid.h5 2>grid.err
expect_rc "a two-axis grid into a boundary file" 0 $?
h5check "boundary file: the ply-angle coordinate (identifier, deg) and the Mach one ('1')" grid.h5 "f.attrs['map_dimensions'] == b'ply_angle_1_m2_m3_4 mach_number' and list(f['ply_angle_1_m2_m3_4'][()]) == [0, 45] and f['ply_angle_1_m2_m3_4'].attrs['taifun_identifier'] == b'Ply angle (1,-2,-3,4)' and f['ply_angle_1_m2_m3_4'].attrs['units'] == b'deg' and f['mach_number'].attrs['units'] == b'1' and f['lambda_crit'].shape == (2, 2)"
schema_check "the boundary file matches schemas/boundary.json" grid.h5
h5check "boundary file: each point's D_ij/D11 (0 deg: D22/D11 = E2/E1, D16 = 0; 45 deg: D22 = D11, D16 = D26) and D11 (lambda = 2 q a^3/D11 per point)" grid.h5 "list(f['stiffness'][()]) == [11, 12, 22, 66, 16, 26] and f['bending_ratios'].shape == (2, 2, 6) and abs(f['bending_ratios'][0, 0, 2] - 10.3 / 181) < 1e-3 and f['bending_ratios'][0, 1, 4] == 0 and abs(f['bending_ratios'][1, 0, 2] - 1) < 1e-12 and abs(f['bending_ratios'][1, 0, 4] - f['bending_ratios'][1, 0, 5]) < 1e-12 and f['bending_ratios'][1, 0, 4] > 0.5 and f['reference_bending_stiffness'].attrs['units'] == b'N m' and abs(f['q_crit'][()] * 2 * 0.3**3 / f['reference_bending_stiffness'][()] / f['lambda_crit'][()] - 1).max() < 1e-9"
h5check "the file's lambda_crit at 45 deg, Mach 2 is the CSV's" grid.h5 "abs(f['lambda_crit'][1, 0] / float([l for l in open('grid.csv') if l.startswith('45,')][0].split(',')[2]) - 1) < 1e-6"

# Plies moved together keep a symmetric stack; one ply alone makes it unsymmetric (refused).
"$BND" lam.inp --grid 'Ply angle (2,3)=-30,0' -q -o pair.csv 2>pair.err
expect_rc "--grid 'Ply angle (2,3)=-30,0' (a symmetric pair)" 0 $?
"$BND" lam.inp --grid 'Ply angle (2)=-30,0' -q -o alone.csv 2>alone.err
expect_rc "--grid 'Ply angle (2)=-30,0' (one ply of a symmetric pair)" 1 $?
expect_grep "the unsymmetric point is named, with the ply and its mirror" "^taifun-boundary: --grid point 'Ply angle \(2\) = 0': Ply angle \(2\): the ply stack is not symmetric about its mid-plane \(ply 2 is 0 deg, 0.0005 m, material 1; its mirror ply 3 is -30 deg, 0.0005 m, material 1\)" alone.err
expect_no_file "nothing written" alone.csv

# Refused before any work, by name: an index the case does not have, no index, a --set on an
# axis index (a --set of another index is fine).
"$BND" lam.inp --grid 'Ply angle (2,5)=0:90:45' -q -o bad.csv 2>bad.err
expect_rc "ply 5 of a 4-ply case" 1 $?
expect_grep "the missing ply is named with the plies the case has" "Ply angle \(5\): the case has no ply 5 \(its plies: 1, 2, 3, 4\)" bad.err
expect_no_file "nothing written" bad.csv
"$BND" lam.inp --grid 'Material E1 (2)=150e9,181e9' -q -o bad.csv 2>bad.err
expect_rc "material 2 of a one-material case" 1 $?
expect_grep "the missing material is named" "Material E1 \(2\): the case has no material 2 \(its materials: 1\)" bad.err
"$BND" lam.inp --grid 'Initial displ. (9)=0.1' -q -o bad.csv 2>bad.err
expect_rc "mode 9 of 8 modes" 1 $?
expect_grep "the missing mode is named" "Initial displ. \(9\): the case has no mode 9" bad.err
"$BND" lam.inp --grid 'Ply angle=0:90:45' -q -o bad.csv 2>bad.err
expect_rc "an indexed identifier without its index" 1 $?
expect_grep "the message says how to give the index" "give its index, e.g. 'Ply angle \(2\)=...', or several that move together, 'Ply angle \(2,15\)=...'" bad.err
"$BND" lam.inp --grid 'Ply angle (2,3)=-30,0' --set 'Ply angle (3) = -30' -q -o bad.csv 2>bad.err
expect_rc "--set of an axis index" 1 $?
expect_grep "the --set and the axis are named" "Ply angle \(3\) is also the axis --grid 'Ply angle \(2,3\)=-30,0'" bad.err
"$BND" lam.inp --grid 'Ply angle (2,3)=-30,0' --set 'Ply thickness (1) = 0.6e-3' --set 'Ply thickness (4) = 0.6e-3' -q -o set.csv 2>set.err
expect_rc "--set of other indexed identifiers beside the axis" 0 $?
"$MAP" plan lam.inp --axis 'Ply thickness (7)=1e-3' >plan.txt 2>plan.err
expect_rc "taifun-map: ply 7 of 4" 1 $?
expect_grep "taifun-map names it too" "--axis 'Ply thickness \(7\)=1e-3': Ply thickness \(7\): the case has no ply 7" plan.err

# taifun-map over the balanced angle with Delta tau = 'auto' (each point's own step), above the
# flutter pressure of both points: the map file, its axis and the motions.
"$MAP" run lam.inp --axis 'Ply angle (1,-2,-3,4)=0,45' --set 'Dynamic pressure = 2.5e6' \
  --set 'Skip until tau = 15' --set 'Max tau = 25' -j1 -q -o map.h5 2>map.err
expect_rc "taifun-map run over 'Ply angle (1,-2,-3,4)' with Delta tau = 'auto'" 0 $?
h5check "map file: the ply-angle dimension (identifier, deg), the point labels" map.h5 "f.attrs['axis_dimensions'] == b'ply_angle_1_m2_m3_4' and list(f['ply_angle_1_m2_m3_4'][()]) == [0, 45] and f['ply_angle_1_m2_m3_4'].attrs['taifun_identifier'] == b'Ply angle (1,-2,-3,4)' and f['ply_angle_1_m2_m3_4'].attrs['units'] == b'deg' and f.attrs['axes'] == b'Ply angle (1,-2,-3,4)=0,45\\n'"
h5check "both points flutter (2.5 MPa is above q_crit at 0 and 45 deg): a limit cycle at 0 deg" map.h5 "f['motion'][0] == 2 and f['amplitude'][0] > 0.05 and (f['max_deflection'][()] > 0.05).all()"
schema_check "the map file matches schemas/map.json" map.h5
"$MAP" plan lam.inp --axis 'Ply angle (1,-2,-3,4)=0,45' --set 'Dynamic pressure = 2.5e6' >plan.txt 2>/dev/null
"$MAP" plan lam.inp --axis 'Ply angle (1,-2,-3,4)=0,45' --set 'Dynamic pressure = 2.5e6' --set 'Ply angle (1) = 30' >plan2.txt 2>plan2.err
expect_rc "taifun-map: --set of an axis index" 1 $?

# The Snakemake workflow with the same indexed axis gives the same map; a misspelt config key
# (sets= for set=) is refused, not dropped.
if need_cmd "Snakemake workflow" snakemake; then
  SMK="$SRC/workflows/map.smk"
  snakemake -s "$SMK" --cores 1 -q --config case=lam.inp bin="$BUILD" "axes=Ply angle (1,-2,-3,4)=0,45" \
    "set=Dynamic pressure = 2.5e6;Skip until tau = 15;Max tau = 25" out=wf >wf.log 2>&1
  expect_rc "workflows/map.smk over 'Ply angle (1,-2,-3,4)'" 0 $?
  h5check "its map equals taifun-map's (motion, amplitude)" wf/map.h5 "(f['motion'][()] == h5py.File('map.h5')['motion'][()]).all() and __import__('numpy').array_equal(f['amplitude'][()], h5py.File('map.h5')['amplitude'][()], equal_nan=True) and f.attrs['axis_dimensions'] == b'ply_angle_1_m2_m3_4'"
  snakemake -s "$SMK" --cores 1 -q --config case=lam.inp bin="$BUILD" "axes=Ply angle (1)=0" "sets=Max tau = 5" out=wf2 >wfbad.log 2>&1
  expect_rc "workflows/map.smk with config key 'sets'" 1 $?
  expect_grep "the unknown key is named with the nearest one" "map.smk: config key 'sets': unknown \(did you mean 'set'\?\)" wfbad.log
  expect_no_file "nothing written" wf2
fi

# taifun-run and taifun-surface of the laminate: the SI surface uses the stack's thickness.
"$BUILD/taifun-run" lam.inp --set 'Dynamic pressure = 2.5e6' -q -o run.h5 2>run.err
expect_rc "taifun-run of the laminate" 0 $?
h5check "history: A, B, D recorded, B = 0, w_m = w h with h = 2 mm" run.h5 "len(f['model'].attrs['laminate_D']) == 9 and len(f['model'].attrs['laminate_A']) == 9 and max(abs(f['model'].attrs['laminate_B'])) < 1e-9 * max(abs(f['model'].attrs['laminate_A'])) * 2e-3 and abs(f['derived'].attrs['si_thickness'] - 2e-3) < 1e-15 and abs(f['w_m'][()] - 2e-3 * f['w'][()]).max() < 1e-15"
"$BUILD/taifun-surface" run.h5 --all --nx 9 --ny 9 -q -o surf.h5 2>surf.err
expect_rc "taifun-surface of the laminate's history" 0 $?
h5check "surface: w_m = 2 mm x w, x_m up to 0.3 m" surf.h5 "abs(f['w_m'][()] - 2e-3 * f['w'][()]).max() < 1e-15 and abs(f['x_m'][-1] - 0.3) < 1e-15 and abs(f['w'][()]).max() > 0.05"
schema_check "the surface file matches schemas/surface.json" surf.h5

# The boundary plot over a ply angle: lambda's reference D11 changes with the angle, so q_crit
# is drawn per point (not as one scale of lambda).
if need "boundary plot" matplotlib; then
  "$BND" lam.inp --grid 'Ply angle (1,-2,-3,4)=0:90:15' -q -o curve.h5 2>/dev/null
  $PY "$PLOT" boundary curve.h5 -o curve.png 2>plot.err
  expect_rc "taifun_plot.py boundary over a ply angle" 0 $?
  $PY - "$PLOT" curve.h5 <<'PY' >chk.out 2>&1 && pass "the plot's q_crit curve is the file's q_crit (kPa), its x label has [deg]" || { fail "q_crit curve of the boundary plot"; cat chk.out >&2; }
import sys, importlib.util, types
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
spec = importlib.util.spec_from_file_location("tp", sys.argv[1]); tp = importlib.util.module_from_spec(spec); spec.loader.exec_module(tp)
d = tp.read_boundary(sys.argv[2])
saved = []
tp.save = lambda fig, path: saved.append(fig)
tp.cmd_boundary_file(d, types.SimpleNamespace(at=None, output="x.png"))
axes = saved[0].axes
assert axes[0].get_xlabel() == "Ply angle (1,-2,-3,4) [deg]", axes[0].get_xlabel()
q = [l for a in axes for l in a.get_lines() if l.get_label().startswith("q_crit")]
assert len(q) == 1, [l.get_label() for a in axes for l in a.get_lines()]
import numpy as np
assert np.allclose(q[0].get_ydata(), d["q_crit"] / 1e3, rtol=1e-12), (q[0].get_ydata(), d["q_crit"])
PY
fi
finish
