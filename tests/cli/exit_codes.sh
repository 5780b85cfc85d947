#!/usr/bin/env bash
# The one skeleton of every tool (lib/core/tool.hpp, README.md "Exit status"): --version,
# a bad option as one line with exit 1, and a numerical failure as exit 6 (no longer 4,
# "internal error": the input is valid, the numerics could not do their job).
source "$(dirname "$0")/lib.sh"
cd "$WORK"

for tool in taifun-run taifun-boundary taifun-admittance taifun-analyze taifun-surface \
  taifun-export taifun-map; do
  "$BUILD/$tool" --version >out.txt 2>err.txt
  expect_rc "$tool --version" 0 $?
  expect_grep "$tool --version names the tool and version" "^$tool [0-9]" out.txt
  "$BUILD/$tool" --no-such-option >out.txt 2>err.txt
  expect_rc "$tool: unknown option" 1 $?
  expect_grep "$tool: one line naming the tool" "^$tool: " err.txt
  [[ $(wc -l <err.txt) == 1 ]] && pass "$tool: the usage error is one line" ||
    fail "$tool: $(wc -l <err.txt) lines of usage error"
done

# The p-method started far above the boundary loses its roots: a numerical failure, exit 6,
# named as the point and the procedure.
cp "$SRC/examples/appendix-c-dip.inp" .
"$BUILD/taifun-boundary" appendix-c-dip.inp --set "Compute trajectory = .false." --mach 1.3 \
  --lambda-start 1e5 --lambda-limit 1e7 -q -o out.csv 2>err.txt
expect_rc "p-method failure is a numerical failure" 6 $?
expect_grep "names the point and the procedure" "^taifun-boundary: M = 1.3: p-method: " err.txt
expect_no_file "no output on a numerical failure" out.csv

finish
