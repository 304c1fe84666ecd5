"""Transfer of a painted atlas into another atlas of the same mesh
(iseam.transfer, Atlas.transfer; iseam_transfer / iseam_atlas_transfer)."""

import numpy as np
import pytest

import iseam
from iseam import models


def _atlases(filter, scales, rotate=(True, True)):
    V, F, UV = models.cube_sphere(3)
    return [iseam.build(positions=V, facets=F, uvs=UV, scale=s, filter=filter, rotate_charts=r)
            for s, r in zip(scales, rotate)]


@pytest.mark.parametrize("filter", ["nearest", "bilinear", "biquadratic", "bicubic"])
@pytest.mark.parametrize("scales", [(4, 8), (8, 4)])
def test_transfer_is_seamless_and_keeps_the_pattern(library, filter, scales):
    old, new = _atlases(filter, scales)
    painted = old.stitch_map.apply(iseam.bake_procedural(old, "noise", frequency=2))
    moved = new.transfer(old, painted)
    assert moved.shape == (new.height, new.width, 4) and moved.dtype == np.uint8
    assert iseam.seam_error(new, moved).max_error < 0.5 / 255
    # Close to a bake straight into the coarser atlas (refinement keeps the old
    # texture, averaging gives the new resolution): compare texel by texel
    # where the new atlas needs texels.
    direct = new.stitch_map.apply(iseam.bake_procedural(new, "noise", frequency=2))
    needed = iseam.bake_procedural(new, "noise", dtype=np.float32)[:, :, 3] == 1
    difference = np.abs(moved[needed][:, :3].astype(int) - direct[needed][:, :3].astype(int))
    assert difference.mean() < 8 and np.percentile(difference, 99) < 48


def test_same_atlas_copies_required_texels_and_leaves_the_rest(library, rng):
    old, new = _atlases("bilinear", (8, 8))
    painted = old.stitch_map.apply(rng.random((old.height, old.width, 4), dtype=np.float32))
    out = np.full((new.height, new.width, 4), -5.0, dtype=np.float32)
    assert iseam.transfer(old, painted, new, out=out) is out
    needed = iseam.bake_procedural(new, "noise", dtype=np.float32)[:, :, 3] == 1
    assert np.array_equal(out[needed].view(np.uint32), painted[needed].view(np.uint32))
    assert np.all(out[~needed] == -5.0)


def test_meshes_and_no_stitch(library, rng):
    old, new = _atlases("bicubic", (8, 8), rotate=(True, False))
    painted = old.stitch_map.apply(rng.random((old.height, old.width, 4), dtype=np.float32))
    raw = iseam.transfer(old.mesh, painted, new.mesh, filter="bicubic", shape=new.shape)
    stitched = iseam.transfer(old.mesh, painted, new.mesh, filter="bicubic", shape=new.shape,
                              new_map=new.stitch_map)
    # d = 0 with turns: the old image was stitched, so the new one already is.
    assert np.array_equal(raw, stitched)
    assert iseam.seam_error(new, stitched).max_error < 1e-6
    assert np.array_equal(iseam.transfer(old, painted, new, stitch=False), raw)


def test_bad_input_raises_and_writes_nothing(library):
    old, new = _atlases("bilinear", (8, 4))
    cubic, = _atlases("bicubic", (4,))
    painted = iseam.bake_procedural(old, "noise")
    out = np.full((new.height, new.width, 4), 7, dtype=np.uint8)
    with pytest.raises(iseam.SizeMismatchError, match="old image"):
        iseam.transfer(old, painted[:-1], new, out=out)
    with pytest.raises(iseam.InvalidArgumentError, match="format"):
        iseam.transfer(old, painted, new, out=out.astype(np.float32))
    with pytest.raises(iseam.InvalidArgumentError, match="filter"):
        iseam.transfer(old, painted, cubic, out=out)
    mesh = new.mesh
    uvs = np.array(mesh.uvs)
    uvs[mesh.facet_sizes[:3].sum() + 1, 0] += 0.3 / new.width  # a corner of facet 3 off the grid
    facets = [list(f) for f in mesh.facets]
    with pytest.raises(iseam.InvalidArgumentError, match="facet 3:"):
        iseam.transfer(old, painted, (mesh.positions, facets, uvs), filter="bilinear", out=out)
    with pytest.raises(iseam.InvalidArgumentError, match="facets"):
        iseam.transfer(old, painted, (mesh.positions, facets[:-1], uvs[:len(uvs) - int(mesh.facet_sizes[-1])]),
                       filter="bilinear", out=out)
    with pytest.raises(TypeError, match="filter"):
        iseam.transfer(old.mesh, painted, new.mesh, shape=new.shape)
    assert np.all(out == 7)
