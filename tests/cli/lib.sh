# Helpers for the whole-tool tests: sourced by tests/cli/*.sh (args: build dir, source dir).
set -u
BUILD="$(cd "$1" && pwd)"
SRC="$(cd "$2" && pwd)"
WORK="$(mktemp -d)"
trap '[[ -n "${KEEP_WORK:-}" ]] || rm -rf "$WORK"' EXIT
PY=/usr/bin/python3
failures=0
passes=0
# Small shared cases (tests/data/): copied into WORK by the scripts that use them.
DATA="$SRC/tests/data"
pass() { passes=$((passes + 1)); echo "ok: $1"; }
fail() { failures=$((failures + 1)); echo "FAIL: $1" >&2; }
# missing NAME TOOL: an interop or schema check whose tool (python3 module, ncdump, ...) is not
# installed. A skip on a workstation, a failure in CI (CI=true): scripts/bootstrap.sh installs
# every tool there, so an interop claim is never left unchecked silently.
missing() {
  if [[ "${CI:-}" == "true" ]]; then fail "$1: $2 missing (CI=true; scripts/bootstrap.sh installs it)"
  else echo "skip: $1 (no $2)"; fi
}
have_py() { [[ -x $PY ]] && $PY -c "import $1" 2>/dev/null; }
have_h5py() { have_py h5py; }
# need NAME MODULES (comma separated): true when the python3 modules import; else `missing`.
need() {
  have_py "$2" && return 0
  missing "$1" "python3 $2"
  return 1
}
# need_cmd NAME COMMAND: true when COMMAND is installed; else `missing`.
need_cmd() {
  command -v "$2" >/dev/null && return 0
  missing "$1" "$2"
  return 1
}
# pycheck NAME MODULES SCRIPT ARGS...: runs a Python check script (python3 -c) with ARGS.
pycheck() {
  local name="$1" mods="$2" script="$3"
  shift 3
  need "$name" "$mods" || return
  if $PY -c "$script" "$@" >"$WORK/py.out" 2>&1; then pass "$name"; else fail "$name"; sed 's/^/    /' "$WORK/py.out" >&2; fi
}
# expect_rc NAME EXPECTED ACTUAL
expect_rc() { if [[ "$3" == "$2" ]]; then pass "$1 (exit $3)"; else fail "$1: exit $3, expected $2"; fi; }
# expect_grep NAME PATTERN FILE
expect_grep() { if grep -qE -- "$2" "$3"; then pass "$1"; else fail "$1: /$2/ not in $3:"; sed 's/^/    /' "$3" >&2; fi; }
# expect_no_grep NAME PATTERN FILE
expect_no_grep() { if ! grep -qE -- "$2" "$3"; then pass "$1"; else fail "$1: /$2/ in $3:"; grep -E -- "$2" "$3" | sed 's/^/    /' >&2; fi; }
expect_no_file() { if [[ ! -e "$2" ]]; then pass "$1"; else fail "$1: $2 exists"; fi; }
# h5check NAME FILE PYTHON-EXPR-ON-f  (skipped without h5py). A failure prints the expression
# and the value of each side of its comparisons (tests/cli/h5check.py).
h5check() {
  need "$1" h5py || return
  if $PY "$SRC/tests/cli/h5check.py" "$2" "$3" >"$WORK/py.err" 2>&1; then
    pass "$1"
  else
    fail "$1"
    sed 's/^/    /' "$WORK/py.err" >&2
  fi
}
schema_check() {
  need "schema of $2" h5py || return
  if $PY "$SRC/scripts/check_schema.py" "$2" >"$WORK/schema.out" 2>&1; then pass "$1"; else fail "$1"; cat "$WORK/schema.out" >&2; fi
}
finish() {
  echo "$passes passed, $failures failed"
  [[ $failures -eq 0 ]]
}
