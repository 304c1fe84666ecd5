"""examples/python runs and does what it says."""

import os
import subprocess
import sys

import numpy as np

import iseam

from conftest import REPO


def test_stitch_random_example(library, tmp_path):
    env = dict(os.environ, ISEAM_LIBRARY=library, PYTHONPATH=str(REPO / "bindings" / "python"))
    r = subprocess.run([sys.executable, str(REPO / "examples" / "python" / "stitch_random.py"), "-o",
                        str(tmp_path), "--scale", "4"], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "seam error after:  max   0.00/255" in r.stdout
    before, after = iseam.read_image(tmp_path / "before.png"), iseam.read_image(tmp_path / "after.png")
    assert before.shape == after.shape and not np.array_equal(before, after)
    sm = iseam.StitchMap.load(tmp_path / "atlas.ism")
    assert np.array_equal(sm.apply(before), after)
    mesh = iseam.read_mesh(tmp_path / "atlas.obj")
    # vt hold float32 UVs: sample points move by ~1e-7 texel, far below one uint8 step (1/255)
    assert iseam.seam_error(mesh, after, "bilinear").max_error < 1e-4
