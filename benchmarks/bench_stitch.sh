#!/bin/sh
# Stitch benchmark (not a test): memcpy, identity gather, and stitching on
# the OpenCL runtime (PoCL here, or whatever device the library picks) and on
# the reference path, for crafted 1K²..8K² RGBA8 maps and the pipeline's own
# maps of quad cubes (1.2K..5.9K atlases); first the first-call cost (program
# build) cold and cached. About a minute.
#
#   benchmarks/bench_stitch.sh [BUILD_DIR] [-- bench_stitch arguments]
# (default arguments: the crafted sizes and --cube 32:16 --cube 64:16 --cube 128:16;
# e.g. -- --huge-pages --sizes 4096,8192 --cube 128:16 to see huge pages' effect)
# BUILD_DIR defaults to build/ (configured and built if missing).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
if [ $# -gt 0 ] && [ "$1" != "--" ]; then  # BUILD_DIR is optional: "-- ARGS" alone is fine
    build=$1
    shift
fi
[ "${1:-}" = "--" ] && shift
if [ ! -e "$build/lib/libiseam.so" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j2 --target iseam >/dev/null
fi
bench=$build/bench_stitch
cc -std=c99 -O2 -Wall -DCL_TARGET_OPENCL_VERSION=120 -I"$root/include" "$root/benchmarks/bench_stitch.c" \
   -L"$build/lib" -Wl,-rpath,"$build/lib" -liseam -lOpenCL -o "$bench"

echo "== first call (runtime create = device choice + program build, upload, first apply; 1K² map)"
cache=$(mktemp -d)
trap 'rm -rf "$cache"' EXIT
printf 'cold   (empty PoCL kernel cache): '
POCL_CACHE_DIR=$cache "$bench" --first-call
printf 'cached (PoCL kernel cache warm):  '
POCL_CACHE_DIR=$cache "$bench" --first-call
echo
echo "== throughput"
if [ $# -eq 0 ]; then
    set -- --cube 32:16 --cube 64:16 --cube 128:16
fi
"$bench" "$@"
