#!/usr/bin/env bash
# Acceptance: the nonlinear limit cycle of a laminated panel in potential flow (time marching,
# taifun-run) and its flutter boundary (frequency domain, taifun-boundary) agree on the onset.
# A square pinned [30/-30]s-like carbon/epoxy laminate (non-dimensional input, D16 = 0.37,
# D26 = 0.14 of D11, in-plane A from the same stack), 4 x 2 modes, immovable edges, M = 2,
# mu = 0.1. taifun-boundary gives lambda_crit; the LCO amplitude A (half the peak-to-peak w/h at
# xi = 0.5 over tau 70..100, settled to 1e-6 against tau 40..70) at lambda = (1.01 .. 1.04)
# lambda_crit grows as a supercritical Hopf bifurcation, lambda = lambda_0 + c1 A^2 + c2 A^4;
# its intercept lambda_0 (a quadratic fit in A^2, and a straight line through the two lowest
# points as the cruder estimate) must equal lambda_crit within 1 %. Below the onset
# (0.99 lambda_crit) the same start decays. Without D16, D26 the boundary moves by > 40 %, so
# the check sees the anisotropic bending in both routes. Label validation (about 6 s).
source "$(dirname "$0")/lib.sh"
cd "$WORK"
need "LCO onset" numpy || { finish; exit; }
need "LCO onset" h5py || { finish; exit; }

cat > lam.inp <<'INP'
Plate model = 'laminate'
Laminate D12 = 0.30
Laminate D22 = 0.22
Laminate D66 = 0.34
Laminate D16 = 0.37
Laminate D26 = 0.14
Laminate A11 = 12
Laminate A12 = 3.56
Laminate A22 = 2.59
Laminate A66 = 4.03
Laminate A16 = 0
Laminate A26 = 0
Aspect ratio = 1
Boundary constraints = 'pinned'
Number of modes = 4
Spanwise modes = 2
Nonlinear = .true.
Zero edge displacement = .true.
Aerodynamic model = 'potential'
Mach number = 2
Density ratio = 0.1
Lambda = 400
Delta tau = 'auto'
Max tau = 100
Initial displ. (1) = 0.1
Output to file = .false.
INP

"$BUILD/taifun-boundary" lam.inp -q -o bnd.csv 2>bnd.err
expect_rc "taifun-boundary of the laminate" 0 $?
LC=$(grep -v '^#' bnd.csv | sed -n 2p | cut -d, -f2)
echo "    lambda_crit (taifun-boundary) = $LC"
"$BUILD/taifun-boundary" lam.inp --set 'Laminate D16 = 0' --set 'Laminate D26 = 0' -q -o iso.csv 2>/dev/null
L0=$(grep -v '^#' iso.csv | sed -n 2p | cut -d, -f2)
$PY -c "import sys; sys.exit(0 if abs($L0 / $LC - 1) > 0.4 else 1)" \
  && pass "D16, D26 move the boundary by > 40 % ($LC vs $L0 without them)" \
  || fail "D16, D26 barely move the boundary ($LC vs $L0)"

ok=1
for f in 0.99 1.01 1.02 1.03 1.04; do
  L=$($PY -c "print(repr($LC * $f))")
  "$BUILD/taifun-run" lam.inp --set "Lambda = $L" -q -o "lco_$f.h5" 2>run.err || { ok=0; cat run.err >&2; }
done
[[ $ok == 1 ]] && pass "five nonlinear potential-flow runs (0.99 .. 1.04 lambda_crit)" || fail "a run failed"

$PY - "$LC" <<'PY' >onset.out 2>&1 && pass "LCO onset from time marching = lambda_crit within 1 %" || fail "LCO onset"
import sys
import h5py
import numpy as np
lc = float(sys.argv[1])
def amplitude(path, a, b):
    with h5py.File(path, "r") as h:
        t, w = h["time"][()], h["w"][:, 1]  # plot point 2 of 3: xi = 0.5
        lam = float(h["derived"].attrs["lambda"])
    s = (t >= a) & (t <= b)
    return lam, 0.5 * (w[s].max() - w[s].min())
lam, a_first = amplitude("lco_0.99.h5", 0, 10)
_, a_last = amplitude("lco_0.99.h5", 70, 100)
print(f"0.99 lambda_crit: A {a_first:.4g} (tau 0..10) -> {a_last:.4g} (tau 70..100)")
assert a_last < 0.5 * a_first, "below the onset the motion must decay"
lams, amps = [], []
for f in ("1.01", "1.02", "1.03", "1.04"):
    lam, a = amplitude(f"lco_{f}.h5", 70, 100)
    _, a_before = amplitude(f"lco_{f}.h5", 40, 70)
    print(f"{f} lambda_crit: lambda = {lam:.7g}, A = {a:.7g} (tau 40..70: {a_before:.7g})")
    assert a > 0.03 and abs(a / a_before - 1) < 1e-6, "a settled limit cycle"
    lams.append(lam); amps.append(a)
lams, a2 = np.array(lams), np.array(amps) ** 2
assert np.all(np.diff(a2) > 0), "A grows with lambda (a supercritical bifurcation)"
quad = np.polyfit(a2, lams, 2)[-1]
line = np.polyfit(a2[:2], lams[:2], 1)[-1]
print(f"onset from the LCO amplitudes: {quad:.7g} (quadratic in A^2), {line:.7g} (line through "
      f"the lowest two); lambda_crit {lc:.7g}: {quad / lc - 1:+.2e}, {line / lc - 1:+.2e}")
assert abs(quad / lc - 1) < 0.01 and abs(line / lc - 1) < 0.01
PY
sed 's/^/    /' onset.out
finish
