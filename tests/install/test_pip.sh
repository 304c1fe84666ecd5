#!/bin/bash
# `pip install ./bindings/python` in a fresh virtual environment, with no
# prior CMake build to lean on and no ISEAM_LIBRARY: the package must build the
# C library itself (scikit-build-core), bundle it, and build and stitch from
# Python; `pip wheel ./bindings/python` must give a wheel that holds it.
# Needs the package index (scikit-build-core, numpy): skipped when offline.
# usage: test_pip.sh SOURCE_DIR
set -eu
src=$(cd "$1" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/iseam-pip.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset ISEAM_LIBRARY PYTHONPATH

python3 -m venv "$work/venv"
pip=("$work/venv/bin/python" -m pip --disable-pip-version-check --no-cache-dir)
if ! "${pip[@]}" download -q --no-deps -d "$work/probe" scikit-build-core >/dev/null 2>&1; then
    echo "SKIP: no package index reachable (pip cannot fetch scikit-build-core)"
    exit 77
fi
# A copy of the tree without build folders, so nothing prebuilt is at hand.
mkdir "$work/src"
(cd "$src" && git ls-files -z | xargs -0 cp --parents -t "$work/src") 2>/dev/null ||
    cp -r "$src/." "$work/src"
rm -rf "$work/src/build" "$work/src/build-asan" "$work/src/build-tsan"

"${pip[@]}" install -q "$work/src/bindings/python" >"$work/install.log" 2>&1 || fail "pip install: $(tail -n 30 "$work/install.log")"
cd "$work"
"$work/venv/bin/python" - <<'PY' || fail "the installed package does not build and stitch"
import os, sys
import numpy as np
import iseam
from iseam import ffi
# A 3x3 grid of quads without UVs (each quad one grid cell), one chart per facet.
V = np.array([[x, y, 0.0] for y in range(4) for x in range(4)])
F = [[4 * y + x, 4 * y + x + 1, 4 * (y + 1) + x + 1, 4 * (y + 1) + x] for y in range(3) for x in range(3)]
atlas = iseam.build(positions=V, facets=F, scale=4, coalesce=False)
image = np.random.default_rng(1).integers(0, 256, (atlas.height, atlas.width, 4), dtype=np.uint8)
error = iseam.seam_error(atlas, atlas.stitch_map.apply(image)).max_error
path = ffi.lib.load().path
print(f"pip install: {path}, atlas {atlas.width}x{atlas.height}, seam error after stitching {error}")
assert os.path.realpath(path).startswith(os.path.realpath(sys.prefix)), "the library is not the bundled one"
assert error == 0.0
PY

"${pip[@]}" wheel -q --no-deps -w "$work/dist" "$work/src/bindings/python" >"$work/wheel.log" 2>&1 ||
    fail "pip wheel: $(tail -n 30 "$work/wheel.log")"
wheel=$(ls "$work"/dist/iseam-*.whl)
"$work/venv/bin/python" -c "import sys, zipfile; n = zipfile.ZipFile(sys.argv[1]).namelist(); print('wheel:', sorted(x for x in n if 'libiseam' in x)); assert any(x.startswith('iseam/libiseam') for x in n)" "$wheel" ||
    fail "$wheel holds no iseam/libiseam"
echo "PASS: pip"
