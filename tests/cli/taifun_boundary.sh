#!/usr/bin/env bash
# Whole-tool tests of taifun-boundary: the linear flutter boundary lambda_crit(M), checked
# against the eigenvalue onset (piston theory) and against time marching just below and just
# above it (potential flow), along a trajectory, and its errors.
source "$(dirname "$0")/lib.sh"
BND="$BUILD/taifun-boundary"
RUN="$BUILD/taifun-run"
AN="$BUILD/taifun-analyze"
cd "$WORK"
export TAIFUN_CACHE_DIR="$WORK/cache"
cp "$SRC/examples/appendix-c-dip.inp" "$SRC/examples/saturn-v-dip-ab0.traj" .

# Piston theory, 2-D pinned, 6 modes, M = 2, mu = 0.01: the eigenvalue onset 687.26
# (issue 4's critical-value search: 687.32 with range precision 0.5).
cp "$DATA/pinned-2d-piston-linear.inp" pist.inp
"$BND" pist.inp --mach 2 -o pist.csv 2>err.txt
expect_rc "piston boundary" 0 $?
expect_grep "CSV records the program and command line" "^# taifun-boundary .*pist.inp --mach 2" pist.csv
expect_grep "piston lambda_crit at M = 2" "^2,687\.2[0-9]*," pist.csv

# Potential flow, appendix C panel at M = 1.3: lambda_crit from the p-method, then time
# marching (linear, 4 modes) at 0.97 and 1.03 times it must decay and grow.
"$BND" appendix-c-dip.inp --mach 1.3 -q -o dip.csv
expect_rc "potential boundary" 0 $?
lc=$(awk -F, '/^1.3,/ {print $2}' dip.csv)
expect_grep "dip value at M = 1.3 (issue 3: 22.20)" "^1.3,22\.[12][0-9]*," dip.csv
for f in 0.97 1.03; do
  lam=$(awk -v a="$lc" -v b="$f" 'BEGIN {printf "%.6f", a * b}')
  "$RUN" appendix-c-dip.inp --set "Compute trajectory = .false." --set "Mach number = 1.3" \
    --set "Lambda = $lam" --set "Nonlinear = .false." --set "Max tau = 60" -q -o "m$f.h5"
  "$AN" "m$f.h5" --json -q --start-at 20 --skip-until 20 > "m$f.json"
done
expect_grep "3% below lambda_crit decays" '"classification": "damped"' m0.97.json
expect_grep "3% above lambda_crit grows" '"classification": "excited"' m1.03.json

# Single-mode flutter of mode 5 (2-D pinned, 6 modes, mu = 0.1, M = 1.6): the first crossing
# is on branch 5 near lambda 194, long before the coupled flutter of modes 1 and 2 (~425);
# the tool names the branch and, with --mode, gives the flutter mode (largest component 1).
cat > p6.inp <<'INP'
Aerodynamic model = 'potential'
Boundary constraints = 'pinned'
Aspect ratio = 0
Density ratio = 0.1
Number of modes = 6
Nonlinear = .false.
Output to file = .false.
INP
"$BND" p6.inp --mach 1.6 --mode -q -o p6.csv
expect_rc "single-mode flutter of mode 5" 0 $?
expect_grep "onset 194.3 on branch 5" "^1.6,194\.3[0-9]*,245\.[0-9]*,0,5," p6.csv
expect_grep "mode columns" "branch,mode_real_1,mode_imag_1,.*mode_imag_6$" p6.csv
expect_grep "mode 5 is the largest component" "^1.6,[^,]*,[^,]*,0,5,([^,]*,){8}1,0," p6.csv

# Root locus: every branch on the lambda grid; branch 5 damped at 150, growing at 200.
"$BND" p6.inp --mach 1.6 --locus 50:450:9 --locus-output locus.csv -q -o p6b.csv
expect_rc "root locus" 0 $?
rows=$(grep -c '^1\.6,' locus.csv)
if [[ "$rows" == 54 ]]; then pass "9 lambdas x 6 branches"; else fail "locus rows: $rows"; fi
g150=$(awk -F, '$2 == 150 && $3 == 5 {print ($4 < 0) ? "damped" : "growing"}' locus.csv)
g200=$(awk -F, '$2 == 200 && $3 == 5 {print ($4 > 0) ? "growing" : "damped"}' locus.csv)
if [[ "$g150 $g200" == "damped growing" ]]; then pass "branch 5 crosses between 150 and 200"
else fail "branch 5 at 150/200: $g150 $g200"; fi
"$BND" p6.inp --mach 1.6 --locus 50:450 --locus-output x.csv -q -o x2.csv 2>err.txt
expect_rc "bad --locus" 1 $?
expect_grep "says the form" "--locus: need FROM:TO:N" err.txt

# Along the trajectory (Mach range up to Max tau), for the --critical curve of the plot.
"$BND" appendix-c-dip.inp --along-trajectory --points 3 --set "Max tau = 14" -q -o along.csv
expect_rc "boundary along the trajectory" 0 $?
rows=$(grep -c '^1\.' along.csv)
if [[ "$rows" == 3 ]]; then pass "three Mach numbers from 1.07 to M(14)"; else fail "rows: $rows"; fi

# Errors.
"$BND" pist.inp --set "Aerodynamic model = 'none'" -o x.csv 2>err.txt
expect_rc "no aerodynamics" 1 $?
expect_grep "says why" "Aerodynamic model: 'none' has no flutter boundary" err.txt
expect_no_file "no output on error" x.csv
"$BND" pist.inp --along-trajectory -o x.csv 2>err.txt
expect_rc "--along-trajectory without a trajectory" 1 $?
expect_grep "names the option" "--along-trajectory: the case has Compute trajectory = .false." err.txt
finish
