#!/usr/bin/env python3
"""Builds a seamless atlas for a mesh, fills it with random texels, stitches
it, and measures the seam error before and after (DESIGN.md §8).

    python examples/python/stitch_random.py [MESH] [-o DIR] [--filter F] [--scale K]

MESH is an OBJ/PLY/OFF/OM with a grid-preserving parameterization (or a pure
quad mesh); without one a cube-sphere is generated. Writes DIR/atlas.obj,
DIR/atlas.ism, DIR/before.png and DIR/after.png. Needs the iseam package
(`pip install ./bindings/python`) and the built library.
"""

import argparse
import os
import sys

import numpy as np

try:
    import iseam
except ImportError:  # run from a checkout without installing the package
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bindings", "python"))
    import iseam
from iseam import models


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("mesh", nargs="?", help="mesh file (default: a generated cube-sphere)")
    p.add_argument("-o", "--out", default="iseam-example", help="output folder (default: %(default)s)")
    p.add_argument("--filter", default="bilinear", choices=["nearest", "bilinear", "biquadratic", "bicubic"])
    p.add_argument("--scale", type=int, default=0, help="texels per grid unit (default: automatic)")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()

    if args.mesh:
        mesh = args.mesh
    else:
        positions, facets, uvs = models.cube_sphere(8)
        mesh = (positions, facets, uvs)

    def progress(stage, fraction):
        print(f"\r  {stage:<12} {fraction:4.0%}", end="", file=sys.stderr, flush=True)

    tty = sys.stderr.isatty()
    atlas = iseam.build(mesh, filter=args.filter, scale=args.scale, progress=progress if tty else None)
    if tty:
        print("\r" + " " * 20 + "\r", end="", file=sys.stderr)
    r = atlas.report
    print(f"atlas {atlas.width} x {atlas.height}, {args.filter}, scale {atlas.scale}: {r['charts']} charts, "
          f"{r['seam_edges']} seam edges, {r['constrained_texels']} constrained texels, "
          f"fill ratio {r['fill_ratio']:.2f}, built in {r['seconds']['total']:.3f} s")

    rng = np.random.default_rng(args.seed)
    image = rng.integers(0, 256, (atlas.height, atlas.width, 3), dtype=np.uint8)
    before = iseam.seam_error(atlas, image)
    stitched = atlas.stitch_map.apply(image)  # a stitched copy; out=image would stitch in place
    after = iseam.seam_error(atlas, stitched)
    print(f"seam error before: max {before.max_error * 255:6.2f}/255, rms {before.rms_error * 255:6.2f}/255 "
          f"({before.samples} samples)")
    print(f"seam error after:  max {after.max_error * 255:6.2f}/255, rms {after.rms_error * 255:6.2f}/255")

    os.makedirs(args.out, exist_ok=True)
    atlas.write_obj(os.path.join(args.out, "atlas.obj"))
    atlas.stitch_map.save(os.path.join(args.out, "atlas.ism"))
    iseam.write_image(os.path.join(args.out, "before.png"), image)
    iseam.write_image(os.path.join(args.out, "after.png"), stitched)
    print(f"wrote {args.out}/atlas.obj, atlas.ism, before.png, after.png")
    return 0 if after.max_error == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
