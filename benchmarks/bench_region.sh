#!/bin/sh
# Partial re-stitch benchmark (not a test; issue 15): a 256² dirty rectangle
# at random places vs a full stitch, on the host and on an OpenCL buffer, for
# pipeline maps at about 4K² and 8K² (a cube of quads built here, and
# ../shared/gpp/camelhead at 4x and 8x its automatic scale when ../shared is
# there) and the crafted 4K² / 8K² maps of bench_stitch. A few minutes.
#
#   benchmarks/bench_region.sh [BUILD_DIR] [-- bench_stitch --region arguments]
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
if [ $# -gt 0 ] && [ "$1" != "--" ]; then  # BUILD_DIR is optional: "-- ARGS" alone is fine
    build=$1
    shift
fi
[ "${1:-}" = "--" ] && shift
if [ ! -e "$build/lib/libiseam.so" ] || [ ! -e "$build/bin/iseam" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j2 --target iseam iseam_cli >/dev/null
fi
bench=$build/bench_stitch
cc -std=c99 -O2 -Wall -DCL_TARGET_OPENCL_VERSION=120 -I"$root/include" "$root/benchmarks/bench_stitch.c" \
   -L"$build/lib" -Wl,-rpath,"$build/lib" -liseam -lOpenCL -o "$bench"
if [ $# -eq 0 ]; then
    set -- --region 256 --sizes 4096,8192 --cube 88:16 --cube 176:16
    camel=$root/../shared/gpp/camelhead_23k_gpp.obj
    if [ -e "$camel" ]; then
        work=$(mktemp -d)
        trap 'rm -rf "$work"' EXIT
        for k in 56 112; do  # automatic scale 14: 4x and 8x
            "$build/bin/iseam" build "$camel" -o "$work/camel$k" --scale "$k" --quiet
            cp "$work/camel$k/atlas.ism" "$work/camelhead-k$k.ism"
            set -- "$@" --map "$work/camelhead-k$k.ism"
        done
    fi
fi
"$bench" "$@"
