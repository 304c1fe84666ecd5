"""The seam oracle of DESIGN.md §8 through the bindings, on two generated
models, and the bindings against the command-line tool: same input, same
atlas.ism bytes, same stitched pixels."""

import subprocess
import zlib

import numpy as np
import pytest

import iseam
from iseam import models

from conftest import cli_path

FILTERS = ["nearest", "bilinear", "biquadratic", "bicubic"]


def generated_models():
    V, F, UV = models.cube_sphere(4)
    T, G, TUV = models.torus(10, 6)
    return {
        "cube_sphere": (V, F, UV),
        "torus": (T, G, TUV),
        # Every facet moved by its own quarter turn and shift: other seams, same surface.
        "cube_sphere_shuffled": (V, F, models.randomize_gpp(F, UV, seed=3)),
        "torus_shuffled": (T, G, models.randomize_gpp(G, TUV, seed=4)),
    }


MODELS = generated_models()


def random_image(atlas, dtype, channels, seed):
    rng = np.random.default_rng(seed)
    shape = atlas.shape + (channels,)
    if dtype == np.uint8:
        return rng.integers(0, 256, shape, dtype=np.uint8)
    return rng.random(shape, dtype=np.float32)


@pytest.mark.parametrize("model", sorted(MODELS))
@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_stitching_makes_seams_invisible(library, model, filter, dtype):
    V, F, UV = MODELS[model]
    atlas = iseam.build(positions=V, facets=F, uvs=UV, filter=filter, scale=4)
    sm = atlas.stitch_map
    image = random_image(atlas, dtype, 4, seed=zlib.crc32(f"{model} {filter}".encode()))
    before = iseam.seam_error(atlas, image, samples_per_edge=24, seed=7)
    stitched = sm.apply(image)
    after = iseam.seam_error(atlas, stitched, samples_per_edge=24, seed=7)
    assert before.seam_edges == after.seam_edges > 0
    assert before.max_error > 0.05  # random texels: the seams show
    assert after.max_error == 0.0 and after.rms_error == 0.0  # uniform resolution: copies, bit-exact
    # Texels no row writes are left alone; a second stitch changes nothing.
    written = np.zeros(atlas.width * atlas.height, bool)
    for wave in sm.waves(0):
        written[wave.dst] = True
    flat_in, flat_out = image.reshape(-1, 4), stitched.reshape(-1, 4)
    assert np.array_equal(flat_in[~written], flat_out[~written])
    assert np.array_equal(sm.apply(stitched), stitched)


def jittered_patch(n=14, seed=2):
    """A flat n x n patch of triangles from a jittered grid, its UVs the
    positions at a non-integer scale, every facet moved by its own quarter
    turn and shift: every interior edge a seam, at no special angle."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="xy")
    xy = np.stack([i, j], -1).reshape(-1, 2).astype(np.float64)
    inner = (xy > 0).all(1) & (xy < n).all(1)
    xy[inner] += rng.uniform(-0.3, 0.3, (int(inner.sum()), 2))
    V = np.column_stack([xy, np.zeros(len(xy))])
    F = []
    for y in range(n):
        for x in range(n):
            a, b, c, d = y * (n + 1) + x, y * (n + 1) + x + 1, (y + 1) * (n + 1) + x + 1, (y + 1) * (n + 1) + x
            F += [[a, b, c], [a, c, d]]
    F = np.array(F, np.uint32)
    UV = models.randomize_gpp(F, (xy * 1.37)[F.reshape(-1)], seed=seed)
    return V, F, UV


def test_seam_error_follows_level_changes_with_nearest(library):
    # Across a level change a side's texels are up to 8x smaller: NEAREST's
    # offset off the edge must stay below a texel of the finer side there too,
    # or a point lands in a fine texel just past a corner that the edge misses
    # (not constrained, rightly) and the metric reports a seam that is not there.
    V, F, UV = jittered_patch()
    levels = np.random.default_rng(7).integers(0, 4, len(F))
    atlas = iseam.build(positions=V, facets=F, uvs=UV, filter="nearest", scale=3, facet_levels=levels)
    image = random_image(atlas, np.float32, 1, seed=11)
    before = iseam.seam_error(atlas, image, samples_per_edge=64, seed=5)
    after = iseam.seam_error(atlas, atlas.stitch_map.apply(image), samples_per_edge=64, seed=5)
    assert before.seam_edges == after.seam_edges > 300
    assert before.max_error > 0.5
    assert after.max_error == 0.0, after  # NEAREST: refinement and copies are exact


def test_seam_error_takes_arrays_and_meshes(library, tmp_path):
    V, F, UV = MODELS["torus"]
    atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=4, filter="bicubic")
    image = random_image(atlas, np.float32, 3, seed=5)
    by_atlas = iseam.seam_error(atlas, image)  # filter defaults to the atlas's
    by_arrays = iseam.seam_error((V, F, atlas.uvs), image, "bicubic")
    by_dict = iseam.seam_error({"positions": V, "facets": F, "uvs": atlas.uvs}, image, filter="bicubic")
    atlas.write_obj(tmp_path / "a.obj")
    by_mesh = iseam.seam_error(iseam.read_mesh(tmp_path / "a.obj"), image, "bicubic")
    assert by_atlas == by_arrays == by_dict
    assert by_mesh.seam_edges == by_atlas.seam_edges  # float32 vt in the file: nearly the same samples
    assert by_mesh.max_error == pytest.approx(by_atlas.max_error, rel=1e-3, abs=1e-4)
    other = iseam.seam_error(atlas, image, samples_per_edge=4, seed=99)
    assert other.samples < by_atlas.samples  # the options reach the library
    with pytest.raises(iseam.InvalidMeshError, match="no UVs"):
        iseam.seam_error((V, F, None), image)
    with pytest.raises(TypeError):
        iseam.seam_error("mesh.obj", image)
    with pytest.raises(ValueError):
        iseam.seam_error(atlas, image, samples_per_edge=-1)


def run_cli(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, f"{cli} {' '.join(map(str, args))} failed:\n{r.stdout}{r.stderr}"
    return r


@pytest.mark.parametrize("model", ["cube_sphere", "torus_shuffled"])
@pytest.mark.parametrize("filter", FILTERS)
def test_bindings_and_cli_give_the_same_bytes(library, tmp_path, model, filter):
    cli = cli_path()
    if cli is None:
        pytest.skip("no command-line tool (set ISEAM_CLI or build build/bin/iseam)")
    V, F, UV = MODELS[model]
    mesh = tmp_path / f"{model}.obj"
    models.write_obj(mesh, V, F, UV)

    run_cli(cli, "build", mesh, "-o", tmp_path / "cli", "--filter", filter, "--scale", 4)
    atlas = iseam.build(mesh, filter=filter, scale=4)
    cli_map = (tmp_path / "cli" / "atlas.ism").read_bytes()
    assert atlas.stitch_map.to_bytes() == cli_map
    assert iseam.build(positions=V, facets=F, uvs=UV, filter=filter, scale=4).stitch_map.to_bytes() == cli_map
    atlas.write_obj(tmp_path / "py.obj")
    assert (tmp_path / "py.obj").read_bytes() == (tmp_path / "cli" / "atlas.obj").read_bytes()

    image = random_image(atlas, np.uint8, 4, seed=11)
    iseam.write_image(tmp_path / "in.png", image)
    run_cli(cli, "stitch", tmp_path / "cli" / "atlas.ism", tmp_path / "in.png", "-o", tmp_path / "cli.png")
    by_cli = iseam.read_image(tmp_path / "cli.png")
    by_py = iseam.StitchMap.load(tmp_path / "cli" / "atlas.ism").apply(iseam.read_image(tmp_path / "in.png"))
    assert by_cli.dtype == by_py.dtype and np.array_equal(by_cli, by_py)
    assert not np.array_equal(by_py, image)  # the stitch did change texels
