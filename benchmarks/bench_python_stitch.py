#!/usr/bin/env python3
"""Bindings overhead: stitching a ~2K x 2K RGBA8 numpy image through Python
(StitchMap.apply) against the same call from C (iseam_stitch_map_apply in a
tiny C program compiled here against include/iseam/iseam.h and the same
libiseam). Not a test.

Two stitch maps:
  * "bunny": a real atlas (../shared/gpp/bunny_7k_gpp.obj, or a generated
    cube-sphere when that file is absent) at the scale whose atlas is closest
    to 2048 x 2048 texels;
  * "crafted": exactly 2048 x 2048, 50 000 copies between random texels
    (StitchMap.create), the cache-unfriendly case.

Each is timed in rounds that alternate the C program and Python, R repeats
per round. The figure is the median over rounds of median(Python apply, in
place) / median(C) in that round (adjacent rounds share the machine's load),
target <= 1.10; the ratio of the fastest runs and, within the Python process,
apply() against the bare ctypes call on the same buffer are shown too. `apply(image)` (a stitched copy) is shown too: it
adds a 16 MB copy that C does not make, so it is not the overhead figure.

    ISEAM_LIBRARY=build/lib/libiseam.so PYTHONPATH=bindings/python \\
        .venv/bin/python benchmarks/bench_python_stitch.py [--repeats 200] [--rounds 3]
"""

import argparse
import ctypes
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "bindings" / "python"))

import numpy as np  # noqa: E402

import iseam  # noqa: E402
from iseam import ffi, models  # noqa: E402

C_PROGRAM = r"""
#include "iseam/iseam.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* bench MAP RAW WIDTH HEIGHT CHANNELS REPEATS: prints one time (ns) per repeat. */
int main(int argc, char** argv) {
    if (argc != 7) return 2;
    iseam_stitch_map* map;
    if (iseam_stitch_map_load(argv[1], &map) != ISEAM_STATUS_OK) {
        fprintf(stderr, "%s\n", iseam_last_error());
        return 1;
    }
    unsigned w = (unsigned)atoi(argv[3]), h = (unsigned)atoi(argv[4]), c = (unsigned)atoi(argv[5]);
    int repeats = atoi(argv[6]);
    size_t size = (size_t)w * h * c;
    unsigned char* pixels = malloc(size);
    FILE* f = fopen(argv[2], "rb");
    if (!pixels || !f || fread(pixels, 1, size, f) != size) return 1;
    fclose(f);
    iseam_image image = {pixels, w, h, c, ISEAM_FORMAT_UINT8, 0};
    for (int i = 0; i < 3; ++i) iseam_stitch_map_apply(map, 0, &image, NULL); /* warm up */
    long long* t = malloc(sizeof *t * (size_t)repeats);
    for (int i = 0; i < repeats; ++i) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        if (iseam_stitch_map_apply(map, 0, &image, NULL) != ISEAM_STATUS_OK) return 1;
        clock_gettime(CLOCK_MONOTONIC, &b);
        t[i] = (b.tv_sec - a.tv_sec) * 1000000000LL + (b.tv_nsec - a.tv_nsec);
    }
    for (int i = 0; i < repeats; ++i) printf("%lld\n", t[i]);
    iseam_stitch_map_destroy(map);
    free(t);
    free(pixels);
    return 0;
}
"""


def compile_c(workdir, library):
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not cc:
        raise SystemExit("no C compiler (set CC)")
    src, exe = workdir / "bench.c", workdir / "bench"
    src.write_text(C_PROGRAM)
    libdir = str(Path(library).resolve().parent)
    libfile = Path(library).resolve().name
    subprocess.run([cc, "-O2", "-std=c99", "-D_POSIX_C_SOURCE=199309L", f"-I{REPO / 'include'}", str(src), "-o",
                    str(exe), f"-L{libdir}", f"-l:{libfile}", f"-Wl,-rpath,{libdir}"], check=True)
    return exe


def time_python(fns, repeats):
    """Times each function of fns `repeats` times, interleaved and in an order
    that alternates (a b, b a, a b ...), so that they share cache state and
    machine noise and neither always runs first."""
    for _ in range(3):
        for fn in fns:
            fn()
    out = [[] for _ in fns]
    clock = time.perf_counter_ns
    pairs = list(zip(fns, out))
    for i in range(repeats):
        for fn, ts in (pairs if i % 2 == 0 else pairs[::-1]):
            t0 = clock()
            fn()
            ts.append(clock() - t0)
    return out


def numpy_like_malloc():
    """numpy advises huge pages for large arrays, malloc in the C program does
    not: with random texel access that alone moves the time by 10 %. Turn it
    off so that both sides stitch the same kind of memory."""
    for mod in ("numpy._core.multiarray", "numpy.core.multiarray"):
        try:
            m = __import__(mod, fromlist=["_set_madvise_hugepage"])
            m._set_madvise_hugepage(False)
            return True
        except (ImportError, AttributeError):
            continue
    return False


def real_map():
    bunny = REPO.parent / "shared" / "gpp" / "bunny_7k_gpp.obj"
    if not bunny.is_file():
        bunny = Path("/work/shared/gpp/bunny_7k_gpp.obj")
    target = 2048 * 2048
    if bunny.is_file():
        mesh, name = iseam.read_mesh(bunny), "bunny_7k"
        # Texels grow with scale squared: aim from a small probe.
        probe = iseam.build(mesh, scale=8)
        scale = max(2, int(round(8 * (target / (probe.width * probe.height)) ** 0.5 / 2)) * 2)
    else:
        V, F, UV = models.cube_sphere(8)
        mesh, name, scale = (V, F, UV), "cube_sphere_8", 64
    atlas = iseam.build(mesh, scale=scale)
    return f"{name} scale {scale}", atlas.stitch_map


def crafted_map(rows=50000, side=2048, seed=0):
    rng = np.random.default_rng(seed)
    texels = rng.choice(side * side, 2 * rows, replace=False).astype(np.uint32)
    dst, src = texels[:rows], texels[rows:]
    wave = (dst, np.arange(rows + 1, dtype=np.uint32), src, np.ones(rows, np.float32))
    return f"crafted {rows} random copies", iseam.StitchMap.create("bilinear", side, side, [[wave]])


def bench(label, sm, exe, workdir, repeats, rounds):
    info = sm.info
    h, w, c = info.height, info.width, 4
    image = np.random.default_rng(1).integers(0, 256, (h, w, c), dtype=np.uint8)
    map_path, raw_path = workdir / "map.ism", workdir / "image.raw"
    sm.save(map_path)
    image.tofile(raw_path)

    # The raw ctypes call, struct made once: what ctypes alone costs.
    view = iseam.images.image_view(image, writable=True)
    view_ref, opts = ctypes.byref(view), iseam.stitch.stitch_options(False)
    raw_fn, ptr = ffi.lib.iseam_stitch_map_apply, sm._ptr

    times = {"C API (own process)": [], "ctypes raw call": [], "apply(out=image)": [], "apply(image) copy": []}
    round_ratios, pair_ratios = [], []
    for _ in range(rounds):
        r = subprocess.run([str(exe), str(map_path), str(raw_path), str(w), str(h), str(c), str(repeats)],
                           capture_output=True, text=True, check=True)
        c_times = [int(x) for x in r.stdout.split()]
        raw, applied = time_python([lambda: raw_fn(ptr, 0, view_ref, opts), lambda: sm.apply(image, out=image)],
                                   repeats)
        times["C API (own process)"] += c_times
        times["ctypes raw call"] += raw
        times["apply(out=image)"] += applied
        # Rounds run back to back: their ratio cancels the slow drift of a shared machine.
        round_ratios.append(statistics.median(applied) / statistics.median(c_times))
        pair_ratios += [a / b for a, b in zip(applied, raw)]
    times["apply(image) copy"] += time_python([lambda: sm.apply(image)], max(10, repeats // 5))[0]

    c_median = statistics.median(times["C API (own process)"])
    print(f"\n{label}: {w} x {h} RGBA8, {info.rows} rows, {info.waves} wave(s); {rounds} rounds x {repeats}")
    print(f"  {'path':<20} {'median us':>10} {'min us':>10} {'vs C':>7}")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(f"  {name:<20} {med / 1e3:>10.1f} {min(ts) / 1e3:>10.1f} {med / c_median:>7.3f}")
    c_min = min(times["C API (own process)"])
    return {"vs_c": statistics.median(round_ratios), "vs_c_min": min(times["apply(out=image)"]) / c_min,
            "vs_raw": statistics.median(pair_ratios)}


def fixed_overhead(repeats=20000):
    """Per-call cost of the Python layer alone: a one-row map on a 2K RGBA8 image."""
    sm = iseam.StitchMap.create("bilinear", 2048, 2048, [[([0], [0, 1], [1], [1.0])]])
    image = np.zeros((2048, 2048, 4), np.uint8)
    view = iseam.images.image_view(image, writable=True)
    view_ref, opts, raw_fn, ptr = ctypes.byref(view), iseam.stitch.stitch_options(False), \
        ffi.lib.iseam_stitch_map_apply, sm._ptr
    raw, applied = time_python([lambda: raw_fn(ptr, 0, view_ref, opts), lambda: sm.apply(image, out=image)],
                               repeats)
    return statistics.median(raw) / 1e3, statistics.median(applied) / 1e3


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeats", type=int, default=60)
    p.add_argument("--rounds", type=int, default=15)
    args = p.parse_args()
    library = iseam.load_library()
    hugepages_off = numpy_like_malloc()
    print(f"library {library} (iseam {iseam.version()}), python {sys.version.split()[0]}, numpy {np.__version__}"
          f"{', numpy huge pages off' if hugepages_off else ''}")
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        exe = compile_c(workdir, library)
        results = [bench(*make(), exe, workdir, args.repeats, args.rounds) for make in (real_map, crafted_map)]
    raw_us, apply_us = fixed_overhead()
    print(f"\nfixed cost per call (1-row map): ctypes raw call {raw_us:.2f} us, apply(out=image) {apply_us:.2f} us "
          f"-> the Python layer adds {apply_us - raw_us:.2f} us")
    for r, name in zip(results, ("real", "crafted")):
        verdict = "within" if r["vs_c"] <= 1.10 else "OVER"
        print(f"{name}: Python / C = {r['vs_c']:.3f} (median of per-round ratios; {verdict} the 10 % target), "
              f"{r['vs_c_min']:.3f} on the fastest runs; Python / raw ctypes call, same process = {r['vs_raw']:.3f}")


if __name__ == "__main__":
    main()
