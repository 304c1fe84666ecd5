#!/bin/bash
# tests/subproject embeds iseam through add_subdirectory(), once with the file
# formats (ISEAM_WITH_IO=ON) and once without (OFF: the core library). Each
# build runs tests/subproject/embedder.c; the core library must need no
# shared library beyond the C and C++ runtimes (readelf: NEEDED entries).
# usage: test_subproject.sh SOURCE_DIR
set -eu
src=$(cd "$1" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/iseam-subproject.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
jobs=$(nproc)
for mode in core io; do
  with_io=ON
  [ "$mode" = core ] && with_io=OFF
  cmake -S "$src/tests/subproject" -B "$work/$mode" -DISEAM_SOURCE_DIR="$src" -DISEAM_WITH_IO=$with_io \
    -DCMAKE_BUILD_TYPE=Release >"$work/$mode.log" 2>&1 || fail "$mode: configure: $(tail -n 20 "$work/$mode.log")"
  cmake --build "$work/$mode" -j"$jobs" >>"$work/$mode.log" 2>&1 || fail "$mode: build: $(tail -n 30 "$work/$mode.log")"
  (cd "$work" && "$work/$mode/embedder" $mode) || fail "$mode: the embedder failed"
done
lib=$(find "$work/core" -name 'libiseam.so*' -type f | head -n 1)
needed=$(readelf -d "$lib" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
for so in $needed; do
  case $so in
    libc.so.*|libm.so.*|libstdc++.so.*|libgcc_s.so.*|ld-linux*|libdl.so.*|libpthread.so.*) ;;
    *) fail "the core library needs $so (all: $needed)" ;;
  esac
done
echo "core libiseam needs only: $needed"
