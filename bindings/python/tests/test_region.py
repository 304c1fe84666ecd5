"""Partial re-stitch through the bindings: StitchMap.apply(region=...,
regions=[...]) and Runtime.apply(...) on an image stitched before and changed
inside the rectangles equal a full stitch of the changed image, byte for
byte; bad rectangles raise and leave the image alone."""

import numpy as np
import pytest

import iseam
from iseam import models


@pytest.fixture(scope="module")
def atlas(library):
    V, F, UV = models.cube_sphere(3)
    return iseam.build(positions=V, facets=F, uvs=models.randomize_gpp(F, UV, seed=5), filter="bicubic", scale=8)


def runtimes():
    out = [None]
    try:
        if iseam.devices():
            out.append(iseam.Runtime())
    except iseam.NoDeviceError:
        pass
    return out


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float16, np.float32])
def test_region_equals_a_full_stitch(atlas, dtype):
    rng = np.random.default_rng(3)
    smap = atlas.stitch_map
    h, w = smap.level_size(0)
    if np.dtype(dtype).kind == "u":
        image = rng.integers(0, np.iinfo(dtype).max, size=(h, w, 3), endpoint=True).astype(dtype)
    else:
        image = rng.random((h, w, 3)).astype(dtype)
    stitched = smap.apply(image)
    rewritten = 0
    for trial in range(6):
        rects = []
        for _ in range(1 + trial % 3):
            rw, rh = int(rng.integers(1, w // 4)), int(rng.integers(1, h // 4))
            rects.append((int(rng.integers(0, w - rw)), int(rng.integers(0, h - rh)), rw, rh))
        changed = stitched.copy()
        for x, y, rw, rh in rects:
            changed[y:y + rh, x:x + rw] = image[::-1, ::-1][y:y + rh, x:x + rw]
        full = smap.apply(changed)
        rewritten += int(not np.array_equal(full, changed))
        for rt in runtimes():
            if len(rects) == 1:
                part = smap.apply(changed, region=rects[0], runtime=rt)
            else:
                part = smap.apply(changed, regions=rects, runtime=rt)
            assert part.tobytes() == full.tobytes(), f"rects {rects}, runtime {rt}"
            in_place = changed.copy()
            smap.apply(in_place, out=in_place, regions=rects, runtime=rt)
            assert in_place.tobytes() == full.tobytes()
    assert rewritten >= 3  # the rectangles met charts' borders: there was work to check


def test_bad_regions_raise_and_leave_the_image_alone(atlas):
    smap = atlas.stitch_map
    h, w = smap.level_size(0)
    image = np.zeros((h, w, 4), np.uint8)
    with pytest.raises(iseam.InvalidArgumentError, match="not inside"):
        smap.apply(image, out=image, region=(w - 1, 0, 2, 1))
    with pytest.raises(TypeError, match="not both"):
        smap.apply(image, region=(0, 0, 1, 1), regions=[(0, 0, 1, 1)])
    with pytest.raises(TypeError, match="expected"):
        smap.apply(image, region=(0, 0, 1))
    assert not image.any()
    # No rectangles: nothing to do.
    assert smap.apply(image, regions=[]).tobytes() == image.tobytes()
