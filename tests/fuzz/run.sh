#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) into build-fuzz/ and runs
# each one: first over its regression inputs (tests/fuzz/regressions/NAME/:
# every crash ever found, replayed), then for RUNS executions starting from
# its seed corpus (tests/fuzz/corpus/NAME/, copied: the seeds stay as they
# are). Prints one table row per harness: executions, crashes, new corpus
# units, coverage (edges), seconds. Exit status 1 if any harness crashed.
#   tests/fuzz/run.sh RUNS [HARNESS...]     (default: all four)
# A crash leaves its input as build-fuzz/crashes/NAME-crash-*; copy it into
# tests/fuzz/regressions/NAME/ once fixed.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
runs=${1:?usage: run.sh RUNS [HARNESS...]}
shift
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(mesh_read stitch_map_load build apply)
cd "$root" || exit 1
command -v clang >/dev/null 2>&1 || { echo "fuzz: clang is not installed (scripts/setup installs it)"; exit 1; }
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISEAM_FUZZ=ON \
    -DISEAM_BUILD_TESTS=OFF -DISEAM_BUILD_EXAMPLES=OFF >/dev/null || exit 1
fi
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]}" -- --no-print-directory >/dev/null || exit 1
mkdir -p build-fuzz/crashes
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:suppressions=$root/tests/asan.supp"
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
printf '%-16s %12s %8s %10s %10s %8s\n' harness executions crashes new_units coverage seconds
for h in "${harnesses[@]}"; do
  bin=build-fuzz/bin/fuzz_$h
  crashes=0
  regressions=(tests/fuzz/regressions/"$h"/*)
  if [ -e "${regressions[0]}" ]; then
    "$bin" "${regressions[@]}" >"$work/$h-regressions.log" 2>&1 || { crashes=$((crashes + 1)); cat "$work/$h-regressions.log"; }
  fi
  mkdir -p "$work/$h"
  cp tests/fuzz/corpus/"$h"/* "$work/$h/"
  seeds=$(ls "$work/$h" | wc -l)
  start=$(date +%s.%N)
  "$bin" -runs="$runs" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/crashes/$h-" "$work/$h" >"$work/$h.log" 2>&1 || {
    crashes=$((crashes + 1))
    grep -E 'ERROR|SUMMARY|abort|Test unit written' "$work/$h.log" | head -n 20
  }
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$h.log" | tail -n 1)
  coverage=$(grep -oE 'cov: [0-9]+' "$work/$h.log" | tail -n 1 | awk '{print $2}')
  units=$(($(ls "$work/$h" | wc -l) - seeds))
  printf '%-16s %12s %8s %10s %10s %8.1f\n' "$h" "${executed:-?}" "$crashes" "$units" "${coverage:-?}" "$seconds"
  [ "$crashes" -eq 0 ] || status=1
done
exit $status
