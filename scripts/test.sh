#!/usr/bin/env bash
# Builds TAIFUN and runs every test (GoogleTest suite and whole-tool tests) with CTest.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/bootstrap.sh" "$here/build"
cd "$here/build"
ctest --output-on-failure -j"$(nproc)"
