#!/usr/bin/env bash
# A trajectory table that does not start at t = 0 (a flight segment from t = 60 s): the run
# starts at its first row (tau = 0 there), says so in one line, and records the start; it equals
# the run of the same table shifted to t = 0 by hand, bit for bit (never a hold at the first row).
source "$(dirname "$0")/lib.sh"
RUN="$BUILD/taifun-run"
cd "$WORK"
# Saturn V (examples/saturn-v.tsv, t [s], M, q [Pa]) from 70 s, written as a table from 60 s.
rows="60 1.18 29000
70 1.36 31400
80 1.60 33000
90 2.06 30100
100 2.54 22300
110 3.10 14500
120 3.74 7800"
{ echo "Saturn V segment"; echo "t M q"; echo "$rows"; } > seg60.traj
{ echo "Saturn V segment"; echo "t M q"; echo "$rows" | awk '{printf "%g %s %s\n", $1 - 60, $2, $3}'; } > seg0.traj
cat > seg.inp <<'INP'
Aerodynamic model = 'piston'
Boundary constraints = 'clamped'
Aspect ratio = 2
Number of modes = 6
Poisson ratio = 0.33
Density ratio = 0.04
Edge a = 0.5
Youngs modulus = 70e9
Thickness = 0.002
Structure density = 2700
Delta tau = 0.001
Max tau = 40
Initial velocity (1) = 0.01
Output to file = .false.
Compute trajectory = .true.
1st line of data = 3
Trajectory units = 'dimensional'
Trajectory pressure = 'dynamic'
INP
"$RUN" seg.inp --set "Trajectory file = seg60.traj" -o s60.h5 2>s60.err
expect_rc "a table from t = 60 s runs" 0 $?
expect_grep "says where the run starts, in one line" "trajectory seg60.traj: the table starts at t = 60, not 0: the run starts there \(tau = 0 is its first row; the table is shifted by -60 s\)" s60.err
"$RUN" seg.inp --set "Trajectory file = seg0.traj" -o s0.h5 -q 2>s0.err
expect_rc "the same table from t = 0" 0 $?
expect_no_grep "no notice for a table from 0" "the table starts at" s0.err
h5check "both runs see the same flow and motion, bit for bit" s60.h5 "(lambda g: all((f[k][:] == g[k][:]).all() for k in ('time', 'mach', 'lambda', 'q')))(h5py.File('s0.h5'))"
h5check "the flow at tau = 0 is the first row's (M = 1.18), not a hold" s60.h5 "abs(f['mach'][0] - 1.18) < 1e-12 and f['mach'][-1] > 1.19"
h5check "flight time in s from 60 s beside tau; the start recorded" s60.h5 "abs(f['time_s'][0] - 60) < 1e-12 and f['time_s'].attrs['units'] == b's' and f['model'].attrs['trajectory_start'] == 60 and f['model'].attrs['trajectory_start_units'] == b's' and abs(f['time_s'][-1] - 60 - f['time'][-1] * __import__('math').sqrt(2700 * 0.002 * 0.5**4 / (70e9 * 0.002**3 / (12 * (1 - 0.33**2))))) < 1e-9"
h5check "the shifted table's history has time_s from 0" s0.h5 "abs(f['time_s'][0]) < 1e-12 and 'trajectory_start' not in f['model'].attrs"
schema_check "history of the shifted table matches schemas/history.json" s60.h5
finish
