#!/usr/bin/env bash
# Two `taifun-map run` of the same map at once share the work (lib/jobs/point_claims.hpp): every
# point is computed once, by one of them, and both write the complete map; a run whose
# partner is killed computes what the partner left.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
MAP="$BUILD/taifun-map"
cp "$DATA/pinned-2d-piston.inp" p.inp
AXES=(--axis "Pre-stress Rx=-20,-10,0" --axis "Lambda=0,300,600")
LONG=(--set "Max tau = 60")
"$MAP" run p.inp "${AXES[@]}" "${LONG[@]}" -o a.h5 --points pts -j 1 2>a.err &
pa=$!
"$MAP" run p.inp "${AXES[@]}" "${LONG[@]}" -o b.h5 --points pts -j 1 2>b.err &
pb=$!
wait $pa; ra=$?
wait $pb; rb=$?
[[ $ra == 0 && $rb == 0 ]] && pass "both runs complete" || fail "exit $ra and $rb"
na=$(sed -n 's/.*computed \([0-9]*\) points.*/\1/p' a.err)
nb=$(sed -n 's/.*computed \([0-9]*\) points.*/\1/p' b.err)
[[ $((na + nb)) == 9 ]] && pass "the 9 points computed once in all ($na + $nb)" ||
  { fail "points computed: $na + $nb, expected 9 in all"; cat a.err b.err >&2; }
pycheck "both maps are complete and equal" h5py,numpy '
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for v in ("motion", "amplitude", "omega"):
    assert a[v].shape == (3, 3), (v, a[v].shape)
    assert np.array_equal(a[v][()], b[v][()], equal_nan=True), v
' a.h5 b.h5
# A partner killed (SIGKILL) while it holds claims: its locks die with it, the other run
# computes the rest.
rm -rf pts2
"$MAP" run p.inp "${AXES[@]}" --set "Max tau = 200" -o c.h5 --points pts2 -j 1 2>c.err &
pc=$!
for _ in $(seq 200); do [[ -n $(ls pts2/*.h5 2>/dev/null) ]] && break; sleep 0.05; done
"$MAP" run p.inp "${AXES[@]}" --set "Max tau = 200" -o d.h5 --points pts2 -j 1 2>d.err &
pd=$!
sleep 0.3
kill -KILL $pc
wait $pc 2>/dev/null
wait $pd
expect_rc "the run whose partner was killed completes" 0 $?
h5check "its map is complete" d.h5 "f['motion'].shape == (3, 3) and (f['status'][()] != 2).all()"
finish
