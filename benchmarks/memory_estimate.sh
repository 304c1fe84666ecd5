#!/usr/bin/env bash
# The build's up-front memory estimate (report.json memory_estimate_bytes,
# lib/build/budget.cpp) against the peak it measures: each mesh of ../shared/gpp at
# k = 4, 16 and 64 with nearest, bilinear and bicubic, `iseam build` run in its
# own process; peak = maximum resident set (GNU time) minus that of
# `iseam --version` (the shared libraries). Prints a table and the range and
# median of estimate / peak over the builds that peak above 20 MB.
#   benchmarks/memory_estimate.sh [MESH_SUBSTRING]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
iseam=$root/build/bin/iseam
shared=$root/../shared/gpp
[ -x "$iseam" ] || { echo "build first (scripts/setup)"; exit 1; }
[ -d "$shared" ] || { echo "no $shared: nothing to measure"; exit 0; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/time -f %M -o "$work/base" "$iseam" --version >/dev/null
base=$(cat "$work/base")
printf '%-24s %4s %-9s %12s %10s %10s %7s\n' mesh k filter border_texels peak_MB est_MB est/peak
for mesh in "$shared"/*_gpp.obj; do
  name=$(basename "$mesh" .obj)
  [ -n "${1:-}" ] && [[ $name != *$1* ]] && continue
  for k in 4 16 64; do
    for f in nearest bilinear bicubic; do
      rm -rf "$work/out"
      /usr/bin/time -f %M -o "$work/peak" "$iseam" build "$mesh" -o "$work/out" --scale $k --filter $f \
        --max-size 65536 --quiet || continue
      peak=$(( $(cat "$work/peak") - base ))
      est=$(sed -n 's/.*"memory_estimate_bytes": \([0-9]*\).*/\1/p' "$work/out/report.json")
      border=$(sed -n 's/.*"border_texels": \([0-9]*\).*/\1/p' "$work/out/report.json")
      awk -v n="$name" -v k=$k -v f=$f -v b="$border" -v p="$peak" -v e="$est" 'BEGIN {
        printf "%-24s %4d %-9s %12d %10.1f %10.1f %7.2f\n", n, k, f, b, p / 1024, e / 1048576, (p > 0 ? e / 1024 / p : 0) }'
    done
  done
done | tee "$work/table"
awk '$5 > 20 { print $7 }' "$work/table" | sort -n | awk '{ r[++n] = $1 } END {
  if (n) printf "estimate / peak over %d builds above 20 MB: min %.2f, median %.2f, max %.2f\n", n, r[1], r[int((n + 1) / 2)], r[n] }'
