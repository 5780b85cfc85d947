#!/usr/bin/env bash
# Cache entries are private to their owner (0600, as written): an entry of another mode or
# owner is warned about, not used, and replaced by a private one; a relative TAIFUN_CACHE_DIR
# (another directory in every working directory) is refused.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
RUN="$BUILD/taifun-run"
export TAIFUN_CACHE_DIR="$WORK/cache"
cat >pot.inp <<'EOF2'
Aerodynamic model = 'potential'
Boundary constraints = 'pinned'
Aspect ratio = 0
Mach number = 2
Lambda = 100
Density ratio = 0.01
Number of modes = 2
Zero edge displacement = .true.
Initial velocity (1) = 0.01
Max tau = 0.01
EOF2
"$RUN" pot.inp -o r1.h5 -q
entry=$(ls cache/admittance-*.h5)
[[ $(stat -c %a "$entry") == 600 ]] && pass "an entry is written 0600" || fail "entry mode $(stat -c %a "$entry")"
chmod 644 "$entry"
"$RUN" pot.inp -o r2.h5 2>err.txt
expect_rc "run with a 0644 entry" 0 $?
expect_grep "the mode is warned about" "admittance cache: .* is readable or writable by others \(mode 0644\).*not used" err.txt
[[ $(stat -c %a "$entry") == 600 ]] && pass "the entry is replaced by a private one" || fail "entry mode still $(stat -c %a "$entry")"
"$RUN" pot.inp -o r3.h5 2>err.txt
expect_no_grep "the replaced entry is used without a warning" "admittance cache" err.txt
if [[ $(id -u) == 0 ]] && id nobody >/dev/null 2>&1; then
  chown nobody "$entry"
  "$RUN" pot.inp -o r4.h5 2>err.txt
  expect_rc "run with an entry owned by nobody" 0 $?
  expect_grep "the owner is warned about" "admittance cache: .* is owned by uid [0-9]+, not by you \(uid 0\).*not used" err.txt
  [[ $(stat -c %u "$entry") == 0 ]] && pass "the entry is replaced by one of ours" || fail "entry still owned by $(stat -c %U "$entry")"
else
  echo "skip: chown (not root)"
fi
TAIFUN_CACHE_DIR=relative/cache "$RUN" pot.inp -o r5.h5 2>err.txt
expect_rc "a relative TAIFUN_CACHE_DIR" 1 $?
expect_grep "refused, naming the variable" "TAIFUN_CACHE_DIR: must be an absolute path \(got 'relative/cache'\)" err.txt
expect_no_file "no directory made relative to the cwd" relative
finish
