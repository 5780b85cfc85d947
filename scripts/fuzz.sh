#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan, in build-fuzz/) and runs
# each for SECONDS (default 60), seeded from tests/fuzz/corpus/<harness>/. New inputs go to
# build-fuzz/corpus/<harness>/, crashing inputs to build-fuzz/artifacts/<harness>/; a summary
# line per harness gives executions, coverage and crashes. Exit 1 if any harness found one:
# keep the input under tests/fuzz/regressions/<harness>/ (replayed by ctest) and fix it.
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]     (harnesses: input trajectory hdf5)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift || true
harnesses=("$@")
((${#harnesses[@]})) || harnesses=(input trajectory hdf5)
build="$here/build-fuzz"

"$here/scripts/bootstrap.sh" --fuzz
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DTAIFUN_FUZZ=ON -DTAIFUN_BUILD_TESTS=OFF \
  -DTAIFUN_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${harnesses[@]/#/fuzz_}"

# Longest input per harness: input files are a few KB of text, trajectories less, the HDF5
# seeds (whole histories as taifun-run writes them) are below 256 KB.
declare -A max_len=([input]=16384 [trajectory]=4096 [hdf5]=262144)
# Full stacks at malloc: HDF5 is built without frame pointers, and the suppressions name its frames.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:fast_unwind_on_malloc=0"
export LSAN_OPTIONS="suppressions=$here/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
status=0
for h in "${harnesses[@]}"; do
  corpus="$build/corpus/$h" artifacts="$build/artifacts/$h" log="$build/fuzz-$h.log"
  mkdir -p "$corpus" "$artifacts"
  seeds=()
  for d in "$here/tests/fuzz/corpus/$h" "$here/tests/fuzz/regressions/$h"; do
    [[ -d $d ]] && seeds+=("$d")
  done
  rc=0
  "$build/fuzz_$h" -max_total_time="$seconds" -max_len="${max_len[$h]:-4096}" \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=20 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  # slow-unit-* files are kept for a look but are no findings; crash/leak/timeout/oom are.
  crashes=$(find "$artifacts" -type f ! -name "slow-unit-*" | wc -l)
  echo "fuzz $h: ${seconds}s, ${execs:-?} executions, cov ${cov:-?}, ft ${ft:-?}," \
    "corpus $(find "$corpus" -type f | wc -l), crashes $crashes (exit $rc; log $log)"
  if ((rc != 0 || crashes > 0)); then
    status=1
    find "$artifacts" -type f ! -name "slow-unit-*" -printf '  %p\n'
  fi
done
exit "$status"
