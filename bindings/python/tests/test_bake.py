"""Baking and rendering through the bindings (iseam.bake)."""

import numpy as np
import pytest

import iseam
from iseam import models


@pytest.fixture(scope="module")
def sphere_atlas(library):
    V, F, UV = models.cube_sphere(4)
    return iseam.build(positions=V, facets=F, uvs=UV, scale=4, coalesce=False)


@pytest.mark.parametrize("filter", ["nearest", "bilinear", "biquadratic", "bicubic"])
def test_baked_pattern_is_seamless_after_stitching(library, filter):
    V, F, UV = models.cube_sphere(3)
    atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=4, coalesce=False, filter=filter)
    image = iseam.bake_procedural(atlas, "noise", dtype=np.float32)
    assert image.shape == (atlas.height, atlas.width, 4) and image.dtype == np.float32
    assert np.all(image[:, :, 3][image[:, :, 3] > 0] == 1)  # alpha 1 where baked
    # Before stitching a smooth pattern can be nearly seamless already (for
    # bilinear here the border texels on both sides sit at the same surface
    # points); after, it is exactly so, up to the float rounding of the metric.
    after = iseam.seam_error(atlas, atlas.stitch_map.apply(image)).max_error
    assert after < 1e-6


def test_bake_into_given_array_and_shape_rules(sphere_atlas):
    out = np.zeros((sphere_atlas.height, sphere_atlas.width, 3), dtype=np.uint16)
    assert iseam.bake_procedural(sphere_atlas, "checker", out=out) is out
    assert out.max() > 0
    with pytest.raises(iseam.InvalidArgumentError, match="pattern"):
        iseam.bake_procedural(sphere_atlas, "plaid")
    with pytest.raises(TypeError, match="shape"):
        iseam.bake_procedural(sphere_atlas.mesh, "noise")
    small = iseam.bake_procedural(sphere_atlas.mesh, "noise", shape=(sphere_atlas.height, sphere_atlas.width))
    assert small.shape[:2] == (sphere_atlas.height, sphere_atlas.width)


def test_bake_from_vertex_colors_of_the_same_surface(sphere_atlas):
    mesh = sphere_atlas.mesh
    colors = (np.asarray(mesh.positions) * 0.5 + 0.5).astype(np.float32)
    image = iseam.bake_from_source(sphere_atlas, mesh, vertex_colors=colors, dtype=np.float32)
    assert image[:, :, :3].max() > 0.5
    with pytest.raises(TypeError, match="exactly one"):
        iseam.bake_from_source(sphere_atlas, mesh)


def test_render_draws_the_textured_mesh(sphere_atlas):
    texture = iseam.bake_procedural(sphere_atlas, "checker")
    picture = iseam.render(sphere_atlas, texture, width=96, height=64)
    assert picture.shape == (64, 96, 3) and picture.dtype == np.uint8
    background = picture[0, 0].copy()
    assert (picture != background).any(axis=2).mean() > 0.1  # the sphere covers part of the picture
    diff = iseam.render(sphere_atlas, texture, width=96, height=64, diff_pattern="checker")
    assert diff.shape == (64, 96, 3)
