#!/usr/bin/env bash
# The long fuzzing run of issue 14: every libFuzzer harness of tests/fuzz
# (OBJ and PLY readers, .ism loader and validator, build from random arrays,
# apply with mismatched images) for RUNS executions each (default 10^6), with
# ASan + UBSan, from its seed corpus. Prints executions, crashes, new corpus
# units and coverage per harness (tests/fuzz/run.sh). Needs clang.
#   benchmarks/fuzz.sh [RUNS] [HARNESS...]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
runs=${1:-1000000}
[ $# -gt 0 ] && shift
exec "$root/tests/fuzz/run.sh" "$runs" "$@"
