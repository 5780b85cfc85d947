# Helpers for the whole-tool tests: sourced by tests/cli/*.sh (args: build dir, source dir).
set -u
BUILD="$(cd "$1" && pwd)"
SRC="$(cd "$2" && pwd)"
WORK="$(mktemp -d)"
trap '[[ -n "${KEEP_WORK:-}" ]] || rm -rf "$WORK"' EXIT
PY=/usr/bin/python3
failures=0
passes=0
have_h5py() { [[ -x $PY ]] && $PY -c "import h5py" 2>/dev/null; }
pass() { passes=$((passes + 1)); echo "ok: $1"; }
fail() { failures=$((failures + 1)); echo "FAIL: $1" >&2; }
# expect_rc NAME EXPECTED ACTUAL
expect_rc() { if [[ "$3" == "$2" ]]; then pass "$1 (exit $3)"; else fail "$1: exit $3, expected $2"; fi; }
# expect_grep NAME PATTERN FILE
expect_grep() { if grep -qE -- "$2" "$3"; then pass "$1"; else fail "$1: /$2/ not in $3:"; sed 's/^/    /' "$3" >&2; fi; }
# expect_no_grep NAME PATTERN FILE
expect_no_grep() { if ! grep -qE -- "$2" "$3"; then pass "$1"; else fail "$1: /$2/ in $3:"; grep -E -- "$2" "$3" | sed 's/^/    /' >&2; fi; }
expect_no_file() { if [[ ! -e "$2" ]]; then pass "$1"; else fail "$1: $2 exists"; fi; }
# h5check NAME PYTHON-EXPR-ON-f  (skipped without h5py)
h5check() {
  if ! have_h5py; then echo "skip: $1 (no h5py)"; return; fi
  if $PY -c "import h5py,sys; f=h5py.File(sys.argv[1]); assert ($3), 'assertion failed'" "$2" 2>"$WORK/py.err"; then
    pass "$1"
  else
    fail "$1: $(tail -1 "$WORK/py.err")"
  fi
}
schema_check() {
  if ! have_h5py; then echo "skip: schema of $2 (no h5py)"; return; fi
  if $PY "$SRC/scripts/check_schema.py" "$2" >"$WORK/schema.out" 2>&1; then pass "$1"; else fail "$1"; cat "$WORK/schema.out" >&2; fi
}
finish() {
  echo "$passes passed, $failures failed"
  [[ $failures -eq 0 ]]
}
