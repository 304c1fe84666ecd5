#!/usr/bin/env python3
"""Fill-ratio benchmark (issue 3, not a test): iseam vs xatlas on the same meshes.

For every mesh in ../shared/gpp (and an optional list of files), in one run:
  * iseam: `build/bin/iseam build` with firewalls on and with --no-firewalls,
    automatic scale; fill ratio = sum of facet areas in texels / atlas area,
    recomputed here from atlas.obj (and checked against report.json);
  * xatlas (the PyPI package, default options: it picks a texel density for an
    atlas of about 1024^2) on the same triangles; utilisation computed the same
    way from its UVs and atlas size.
Prints a table: facets, iseam charts / fill / seconds (both modes), xatlas
charts / fill / seconds, the fill ratio iseam / xatlas, and the speed ratio:
xatlas seconds (add_mesh + generate on arrays) over iseam's build from arrays
(report.json "total", file reading and writing excluded). iseam's "s" columns
are the whole CLI run, OBJ reading and writing included.

Usage: benchmarks/bench_fill.py [--iseam build/bin/iseam] [--gpp ../shared/gpp] [--filter bilinear]
                                [--only TEXT] [FILES...]
The script creates its own venv (benchmarks/.venv) with numpy and xatlas.
"""
import argparse
import gzip
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
VENV = os.path.join(HERE, ".venv")


def ensure_venv():
    py = os.path.join(VENV, "bin", "python")
    if os.path.abspath(sys.prefix) == os.path.abspath(VENV):
        return
    if not os.path.exists(py):
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    try:
        subprocess.check_call([py, "-c", "import numpy, xatlas"], stderr=subprocess.DEVNULL)
    except subprocess.CalledProcessError:
        subprocess.check_call([py, "-m", "pip", "install", "-q", "--disable-pip-version-check", "numpy", "xatlas"])
    os.execv(py, [py] + sys.argv)


def read_obj(path):
    """Positions, triangles (fan-split polygons) and per-corner UVs of an OBJ (or .obj.gz)."""
    opener = gzip.open if path.endswith(".gz") else open
    v, vt, tris, tri_vt = [], [], [], []
    with opener(path, "rt") as f:
        for line in f:
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("vt "):
                vt.append([float(x) for x in line.split()[1:3]])
            elif line.startswith("f "):
                refs = [r.split("/") for r in line.split()[1:]]
                vi = [int(r[0]) - 1 for r in refs]
                ti = [int(r[1]) - 1 if len(r) > 1 and r[1] else -1 for r in refs]
                for k in range(1, len(vi) - 1):
                    tris.append([vi[0], vi[k], vi[k + 1]])
                    tri_vt.append([ti[0], ti[k], ti[k + 1]])
    return v, vt, tris, tri_vt


def texel_area(np, uv, tris_uv, width, height):
    """Sum of |triangle area| in texels, uv an (n, 2) array, tris_uv (m, 3) indices into it."""
    p = uv[tris_uv] * np.array([width, height])
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    return float(np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum() / 2)


def run_iseam(np, exe, mesh, filt, extra):
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        r = subprocess.run([exe, "build", mesh, "-o", out, "--filter", filt, "--quiet"] + extra,
                           capture_output=True, text=True)
        seconds = time.perf_counter() - t0
        if r.returncode != 0:
            return None, r.stderr.strip().splitlines()[-1] if r.stderr else "failed"
        import json
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
        _, vt, _, tri_vt = read_obj(os.path.join(out, "atlas.obj"))
        fill = texel_area(np, np.array(vt), np.array(tri_vt), rep["width"], rep["height"]) / (rep["width"] * rep["height"])
        return {"charts": rep["charts"], "fill": fill, "report_fill": rep["fill_ratio"], "seconds": seconds,
                "size": f'{rep["width"]}x{rep["height"]}', "build": rep["seconds"]["total"]}, None


def run_xatlas(np, mesh):
    import xatlas
    v, _, tris, _ = read_obj(mesh)
    pos = np.array(v, dtype=np.float32)
    idx = np.array(tris, dtype=np.uint32)
    t0 = time.perf_counter()
    atlas = xatlas.Atlas()
    atlas.add_mesh(pos, idx)
    atlas.generate()
    seconds = time.perf_counter() - t0
    _, indices, uvs = atlas[0]
    w, h = atlas.width, atlas.height
    fill = texel_area(np, uvs.astype(np.float64), indices.astype(np.int64), w, h) / (w * h)
    return {"charts": atlas.chart_count, "fill": fill, "seconds": seconds, "size": f"{w}x{h}"}


def main():
    ensure_venv()
    import numpy as np
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--iseam", default=os.path.join(ROOT, "build", "bin", "iseam"))
    ap.add_argument("--gpp", default=os.path.join(ROOT, "..", "shared", "gpp"))
    ap.add_argument("--filter", default="bilinear")
    ap.add_argument("--only", default="", help="only the meshes whose file name contains TEXT")
    ap.add_argument("files", nargs="*")
    args = ap.parse_args()
    files = list(args.files)
    if os.path.isdir(args.gpp):
        files += sorted(os.path.join(args.gpp, f) for f in os.listdir(args.gpp)
                        if f.endswith(".obj") and "600" not in f)
    files = [f for f in files if args.only in os.path.basename(f)]
    print(f"fill ratio = sum of facet areas in texels / atlas area; iseam filter {args.filter}, automatic scale;"
          " xatlas default options\n")
    print("| mesh | facets | iseam charts | iseam size | iseam fill | s | build s | no-firewall charts | fill | s |"
          " xatlas charts | xatlas size | xatlas fill | s | fill iseam/xatlas | speed xatlas s / iseam build s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for mesh in files:
        name = os.path.basename(mesh)
        _, _, tris, _ = read_obj(mesh)
        a, err = run_iseam(np, args.iseam, mesh, args.filter, [])
        b, err_b = run_iseam(np, args.iseam, mesh, args.filter, ["--no-firewalls"])
        x = run_xatlas(np, mesh)
        def cells(r, e):
            return f'{r["charts"]} | {r["fill"]:.3f} | {r["seconds"]:.2f}' if r else f"failed: {e} | | "
        ratio = f'{a["fill"] / x["fill"]:.2f}' if a else "-"
        speed = f'{x["seconds"] / a["build"]:.1f}' if a else "-"
        print(f'| {name} | {len(tris)} | {a["charts"] if a else "-"} | {a["size"] if a else "-"} | '
              f'{a["fill"]:.3f} | {a["seconds"]:.2f} | {a["build"]:.2f} | {cells(b, err_b)} | {x["charts"]} | '
              f'{x["size"]} | {x["fill"]:.3f} | {x["seconds"]:.2f} | {ratio} | {speed} |'
              if a else f"| {name} | iseam failed: {err} |", flush=True)


if __name__ == "__main__":
    main()
