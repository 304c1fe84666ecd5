#!/bin/bash
# Installs the build into a temporary prefix, moves the prefix elsewhere (an
# install must not depend on where it was made), then builds and runs a
# consumer through find_package(iseam) and one through pkg-config.
# usage: test_install.sh BUILD_DIR SOURCE_DIR
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/iseam-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/staged" >"$work/install.log" 2>&1 || fail "install: $(cat "$work/install.log")"
mv "$work/staged" "$work/moved"
prefix=$work/moved
pc=$(find "$prefix" -name iseam.pc | head -n 1)
[ -n "$pc" ] || fail "no iseam.pc under $prefix"
grep -q "$work/staged" "$pc" && fail "iseam.pc names the install-time prefix: $(cat "$pc")"
libdir=$(dirname "$(find "$prefix" -name 'libiseam.so*' | head -n 1)")

# pkg-config: the flags point into the moved prefix.
flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs iseam) || fail "pkg-config found no iseam"
case $flags in *"$prefix"*) ;; *) fail "pkg-config flags do not point into $prefix: $flags" ;; esac
# shellcheck disable=SC2086
cc -std=c99 -o "$work/with_pkgconfig" "$src/tests/install/consumer/consumer.c" $flags || fail "pkg-config consumer did not compile"
out=$(LD_LIBRARY_PATH=$libdir "$work/with_pkgconfig") || fail "pkg-config consumer failed: $out"
echo "pkg-config consumer: $out"

# find_package(iseam)
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 ||
    fail "find_package consumer did not configure: $(cat "$work/configure.log")"
cmake --build "$work/consumer" >"$work/build.log" 2>&1 || fail "find_package consumer did not build: $(cat "$work/build.log")"
out=$(LD_LIBRARY_PATH=$libdir "$work/consumer/consumer") || fail "find_package consumer failed: $out"
echo "find_package consumer: $out"
echo "PASS: install"
