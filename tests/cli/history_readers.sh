#!/usr/bin/env bash
# One validation of a history for every reader (io/history_check.hpp): taifun-analyze,
# taifun-surface and taifun-export refuse the same damaged or foreign files with the same
# message (exit 1): time not strictly increasing, duplicated or NaN; a mode index out of range;
# NaN in x; a file of another kind or an unknown schema version.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
RUN="$BUILD/taifun-run" AN="$BUILD/taifun-analyze" SURF="$BUILD/taifun-surface"
EXP="$BUILD/taifun-export"
cp "$DATA/pinned-2d-piston.inp" p.inp
"$RUN" p.inp --set "Max tau = 0.2" -q -o good.h5
need "crafted histories" h5py,numpy || { finish; exit; }
$PY - <<'PY'
import h5py, numpy as np, shutil
def variant(name, change):
    shutil.copy('good.h5', name + '.h5')
    with h5py.File(name + '.h5', 'r+') as f:
        change(f)
def set_time(f, fn):
    t = f['time'][...]
    fn(t)
    f['time'][...] = t
variant('backwards', lambda f: set_time(f, lambda t: t.__setitem__(50, t[10])))
variant('duplicate', lambda f: set_time(f, lambda t: t.__setitem__(51, t[50])))
variant('nan_time', lambda f: set_time(f, lambda t: t.__setitem__(7, np.nan)))
def set_ds(f, name, fn):
    v = f[name][...]
    fn(v)
    f[name][...] = v
variant('mode_big', lambda f: set_ds(f, 'mode_m', lambda v: v.__setitem__(0, 2**31 - 1)))
variant('mode_neg', lambda f: set_ds(f, 'mode_m', lambda v: v.__setitem__(1, -5)))
variant('nan_x', lambda f: set_ds(f, 'x', lambda v: v.__setitem__(2, np.nan)))
variant('kind', lambda f: f.attrs.__setitem__('taifun_file_kind', np.bytes_('admittance')))
variant('schema', lambda f: f.attrs.__setitem__('taifun_schema_version', np.int64(999)))
PY
check() {  # NAME PATTERN: every reader refuses NAME.h5 with PATTERN, exit 1
  local name=$1 pattern=$2
  "$AN" "$name.h5" --json >/dev/null 2>an.err
  local a=$?
  "$SURF" "$name.h5" -o s.h5 -q 2>surf.err
  local s=$?
  "$EXP" "$name.h5" -o e.txt 2>exp.err
  local e=$?
  [[ $a == 1 && $s == 1 && $e == 1 ]] && pass "$name: analyze, surface and export refuse it (exit 1)" ||
    fail "$name: exit analyze $a, surface $s, export $e (expected 1 each)"
  if grep -qE -- "$pattern" an.err && grep -qE -- "$pattern" surf.err && grep -qE -- "$pattern" exp.err; then
    pass "$name: the same message from all three"
  else
    fail "$name: /$pattern/ not in every message:"; cat an.err surf.err exp.err | sed 's/^/    /' >&2
  fi
}
check backwards "backwards.h5:/time: must increase strictly \(row 50:"
check duplicate "duplicate.h5:/time: must increase strictly \(row 51:"
check nan_time "nan_time.h5:/time: not finite at row 7"
check mode_big "mode_big.h5:/mode_m: mode 1 has index 2147483647 \(must be 1..64\)"
check mode_neg "mode_neg.h5:/mode_m: mode 2 has index -5 \(must be 1..64\)"
check nan_x "nan_x.h5:/x: xi of plot point 3 must be finite in \[0, 1\]"
check kind "kind.h5: not a TAIFUN history (or surface )?file \(taifun_file_kind = 'admittance'\)"
check schema "schema.h5: history schema version 999 is not supported"
"$AN" good.h5 --json >/dev/null && "$SURF" good.h5 -o s.h5 -q && "$EXP" good.h5 -o e.txt
expect_rc "the undamaged history is read by all three" 0 $?
finish
