#!/usr/bin/env bash
# Whole-tool tests of taifun-admittance: the table file (schema, h5py, xarray with both engines,
# ncdump), stdout output, input files (thesis format, eq. 4.1 natural ds), option errors and
# the admittance cache.
source "$(dirname "$0")/lib.sh"
ADM="$BUILD/taifun-admittance"
cd "$WORK"
export TAIFUN_CACHE_DIR="$WORK/cache"
# A potential-flow case file (input_files and option_errors groups).
cat > case.inp <<'INP'
Aerodynamic model = 'potential'
Boundary constraints = 'pinned'
Aspect ratio = 0
Mach number = 1.5
Lambda = 400
Density ratio = 0.04
Number of modes = 6
Delta tau = 0.0005
Max tau = 1
INP

if setup; then
# A table from options: the schema, the layout, the parameters.
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 -o t2d.h5 2>err.txt
expect_rc "2-D table" 0 $?
expect_grep "log names the table" "12x1 pinned modes, M = 1.2, a/b = 0, ds = 0.01, 600 steps" err.txt
schema_check "2-D table matches schemas/admittance.json" t2d.h5
h5check "2-D layout" t2d.h5 "f['H'].shape == (601, 12, 12) and f['S'].shape == (12, 12) and f.attrs['nsteps'] == 600 and f.attrs['edges'] == b'pinned' and abs(f.attrs['s_max'] - 6) < 1e-12 and f['s'][-1] == 600 * 0.01"
h5check "kernels vanish at s = 0 and s >= s_max" t2d.h5 "abs(f['H'][0]).max() == 0 and abs(f['I'][-1]).max() == 0 and abs(f['H'][300]).max() > 1e-4"
h5check "S_jk = (1/M) int X_k' X_j: S[1,0] = (4/3)/M, D[0,0] = (1/2)/M" t2d.h5 "abs(f['S'][1,0] - 4/3/1.2) < 1e-12 and abs(f['D'][0,0] - 0.5/1.2) < 1e-12"
"$ADM" --mach 1.5 --aspect-ratio 1 --modes 3x2 --bc clamped --ds 0.05 -o t3d.h5 2>err.txt
expect_rc "3-D table" 0 $?
schema_check "3-D table matches the schema" t3d.h5
h5check "3-D mode tables" t3d.h5 "list(f['mode_m'][:]) == [1, 2, 3, 1, 2, 3] and list(f['mode_n'][:]) == [1, 1, 1, 2, 2, 2] and f['H'].shape == (61, 6, 6)"
fi

if group stdout; then
# stdout: the same table through a pipe and a redirection.
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 -q -o - > piped.h5
expect_rc "-o - > file" 0 $?
h5check "stdout table equals the file table" piped.h5 "__import__('numpy').array_equal(f['H'][...], __import__('h5py').File('t2d.h5')['H'][...]) and f.attrs['cache_key'] == __import__('h5py').File('t2d.h5').attrs['cache_key']"
if command -v script >/dev/null; then
  script -qec "$ADM --mach 2 --aspect-ratio 0 --modes 3 -o -" /dev/null > tty.txt 2>&1
  rc=$?
  if [[ $rc -eq 2 ]] && grep -q "refusing to write binary HDF5 to a terminal" tty.txt; then pass "binary output to a terminal refused (exit 2)"; else fail "terminal: exit $rc: $(cat tty.txt)"; fi
else
  echo "skip: terminal refusal (no script)"
fi
fi

if group interop; then
# xarray (both engines) and ncdump.
if have_h5py && $PY -c "import xarray" 2>/dev/null; then
  for eng in netcdf4 h5netcdf; do
    mod=$([[ $eng == netcdf4 ]] && echo netCDF4 || echo h5netcdf)
    if ! $PY -c "import $mod" 2>/dev/null; then missing "xarray engine $eng" "python3 $mod"; continue; fi
    if $PY - t3d.h5 $eng > xr.txt 2>&1 <<'PY'
import sys, numpy as np, xarray as xr, h5py
path, eng = sys.argv[1], sys.argv[2]
with xr.open_dataset(path, engine=eng) as ds:
    assert ds["H"].dims == ("s", "mode", "mode_col"), ds["H"].dims
    assert ds["S"].dims == ("mode", "mode_col"), ds["S"].dims
    assert ds["mode_m"].dims == ("mode",)
    assert ds.sizes["s"] == 61 and ds.sizes["mode"] == 6
    assert "s" in ds.coords and "mode" in ds.coords and "mode_col" in ds.coords
    assert ds["H"].attrs["units"] == "1" and "H_jk" in ds["H"].attrs["long_name"]
    assert ds["s"].attrs["long_name"] == "aerodynamic time s = U t / a"
    assert ds.attrs["taifun_file_kind"] == "admittance" and ds.attrs["Conventions"] == "CF-1.8"
    assert float(ds.attrs["mach"]) == 1.5 and int(ds.attrs["ny"]) == 2
    with h5py.File(path) as f:
        assert np.array_equal(ds["I"].values, f["I"][...])
    h = ds["H"].sel(mode=2, mode_col=1)  # a kernel history by mode numbers
    assert h.dims == ("s",) and np.isclose(float(h.isel(s=10)), ds["H"].values[10, 1, 0])
print("OK")
PY
    then pass "xarray ($eng) opens the table"; else fail "xarray ($eng): $(tail -3 xr.txt)"; fi
  done
else
  missing "xarray opens the table" "python3 xarray/h5py"
fi
if need_cmd "ncdump -h" ncdump; then
  ncdump -h t3d.h5 > nc.txt 2>&1
  expect_rc "ncdump -h" 0 $?
  expect_grep "ncdump sees H(s, mode, mode_col)" "double H\(s, mode, mode_col\)" nc.txt
  expect_grep "ncdump sees the key" ':cache_key = "[0-9a-f]{16}"' nc.txt
  if grep -q phony_dim nc.txt; then fail "ncdump: a dimension without scale"; else pass "every dimension has a scale"; fi
fi
fi

if group input_files; then
# Input files: natural ds = Delta tau sqrt(Lambda / Density ratio) (eq. 4.1), Set flags, overrides.
"$ADM" case.inp -o case.h5 2>err.txt
expect_rc "table from an input file" 0 $?
h5check "natural ds = 0.0005 sqrt(400/0.04) = 0.05, up to s_max = 3" case.h5 "abs(f.attrs['ds'] - 0.05) < 1e-15 and f.attrs['nsteps'] == 60 and f.attrs['nx'] == 6 and f.attrs['input_file'] == b'case.inp'"
schema_check "table from an input file matches the schema" case.h5
"$ADM" case.inp --mach 2 --modes 4 --bc clamped -o over.h5 2>err.txt
expect_rc "options override the file" 0 $?
h5check "overridden values" over.h5 "f.attrs['mach'] == 2 and f.attrs['nx'] == 4 and f.attrs['edges'] == b'clamped' and abs(f.attrs['ds'] - 0.05) < 1e-15"
cp case.inp set.inp
printf 'Set delta s = .true.\nDelta s = 0.02\nSet nr. of time steps = .true.\nNumber of time steps = 400\n' >> set.inp
"$ADM" set.inp -o set.h5 2>err.txt
expect_rc "Set delta s / Set nr. of time steps" 0 $?
h5check "Delta s and Number of time steps taken" set.h5 "abs(f.attrs['ds'] - 0.02) < 1e-15 and f.attrs['nsteps'] == 400 and f['H'].shape[0] == 401"
"$ADM" set.inp --steps 0 -o set0.h5 2>err.txt
h5check "--steps 0: up to s_max" set0.h5 "f.attrs['nsteps'] == 150"
sed 's/Number of time steps = 400/Number of time steps = 10/' set.inp > short.inp
"$ADM" short.inp -o x.h5 2>err.txt
expect_rc "too few steps in the file" 1 $?
expect_grep "error names the file, line and identifier" "^taifun-admittance: short.inp:13: Number of time steps: 10 steps of ds = 0.02 reach s = 0.2, short of s_max" err.txt
expect_no_file "nothing written on an input error" x.h5
fi

if group option_errors; then
# Option errors: one line naming the option, exit 1, nothing written.
"$ADM" --mach 0.9 --aspect-ratio 0 --modes 12 -o x.h5 2>err.txt
expect_rc "M <= 1" 1 $?
expect_grep "--mach named" "^taifun-admittance: --mach: must be > 1 for the potential-flow kernels \(got 0.9\)$" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x2 -o x.h5 2>err.txt
expect_rc "2-D with spanwise modes" 1 $?
expect_grep "--modes named" "^taifun-admittance: --modes: the 2-D panel" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes twelve -o x.h5 2>err.txt
expect_rc "bad --modes" 1 $?
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12 --ds -1 -o x.h5 2>err.txt
expect_grep "--ds named" "^taifun-admittance: --ds: must be > 0" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12 --steps 100 -o x.h5 2>err.txt
expect_grep "--steps named" "^taifun-admittance: --steps: 100 steps of ds = 0.01 reach s = 1, short of s_max = M/\(M-1\) = 6" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12 --bc free -o x.h5 2>err.txt
expect_grep "--bc named" "^taifun-admittance: --bc: must be 'clamped', 'elastic' or 'pinned'" err.txt
"$ADM" --mach 1.2 --modes 12 -o x.h5 2>err.txt
expect_grep "--aspect-ratio required without a file" "^taifun-admittance: --aspect-ratio: required without an input file" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12 2>err.txt
expect_rc "no output" 1 $?
expect_grep "no output named" "^taifun-admittance: -o: no output" err.txt
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12 --print-key -o - > /dev/null 2>err.txt
expect_rc "--print-key with -o -" 1 $?
sed 's/Mach number = 1.5/Mach number = 0.8/' case.inp > sub.inp
"$ADM" sub.inp -o x.h5 2>err.txt
expect_rc "subsonic input file" 1 $?
expect_grep "file error names the line" "^taifun-admittance: sub.inp:4: Mach number: " err.txt
expect_no_file "nothing written on errors" x.h5
fi

if group cache; then
# The cache: --print-key, miss, hit, damaged entry.
key=$("$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 --print-key)
expect_rc "--print-key" 0 $?
h5check "--print-key equals the file's cache_key" t2d.h5 "f.attrs['cache_key'] == b'$key'"
if [[ $key == eb8ec1f75d48aaad ]]; then pass "key of the reference spec is stable"; else fail "key $key, expected eb8ec1f75d48aaad"; fi
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 --cache 2>err.txt
expect_rc "--cache miss" 0 $?
expect_grep "miss computed and cached" "computed in .* s, cached as $WORK/cache/admittance-$key.h5" err.txt
schema_check "cache entry matches the schema" "$WORK/cache/admittance-$key.h5"
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 --cache -o fromcache.h5 2>err.txt
expect_rc "--cache hit" 0 $?
expect_grep "hit served from the cache" "from the cache $WORK/cache/admittance-$key.h5" err.txt
h5check "served table equals the computed one" fromcache.h5 "__import__('numpy').array_equal(f['H'][...], __import__('h5py').File('t2d.h5')['H'][...])"
# Truncated, as private as the entry it replaces (a 0644 entry is refused for its mode first).
head -c 5000 "$WORK/cache/admittance-$key.h5" > trunc.h5 && chmod 600 trunc.h5 && mv trunc.h5 "$WORK/cache/admittance-$key.h5"
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 --cache 2>err.txt
expect_rc "damaged cache entry" 0 $?
expect_grep "damaged entry warned about" "warning: admittance cache: unusable entry: $WORK/cache/admittance-$key.h5" err.txt
expect_grep "damaged entry recomputed" "computed in .* cached as" err.txt
h5check "damaged entry replaced" "$WORK/cache/admittance-$key.h5" "f['H'].shape == (601, 12, 12)"
if [[ $(ls -A "$WORK/cache" | wc -l) -eq 1 ]]; then pass "no temporaries left in the cache"; else fail "cache holds $(ls -A "$WORK/cache")"; fi
"$ADM" --mach 1.2 --aspect-ratio 0 --modes 12x1 --bc pinned --ds 0.01 --cache-dir "$WORK/other" 2>err.txt
expect_rc "--cache-dir" 0 $?
if [[ -f "$WORK/other/admittance-$key.h5" ]]; then pass "--cache-dir used"; else fail "--cache-dir: $(ls "$WORK/other" 2>&1)"; fi
# Concurrent processes filling the same entry: both succeed, one complete entry, no temporaries.
for i in 1 2 3; do
  "$ADM" --mach 1.3 --aspect-ratio 1 --modes 4x2 --ds 0.02 --cache-dir "$WORK/race" -q &
done
wait
h5check "concurrent fills leave one complete entry" "$(ls "$WORK"/race/admittance-*.h5 | head -1)" "f['H'].shape == (218, 8, 8)"
if [[ $(ls -A "$WORK/race" | wc -l) -eq 1 ]]; then pass "no temporaries after concurrent fills"; else fail "race dir holds $(ls -A "$WORK/race")"; fi
fi
finish
