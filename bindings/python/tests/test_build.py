"""iseam.build() and the Atlas: inputs, options, progress and cancellation,
arrays, report, files, handle lifetime."""

import gc
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import iseam
from iseam import models


def test_default_options_come_from_c(library):
    d = iseam.default_build_options()
    assert d == {"filter": iseam.Filter.BILINEAR, "scale": 0, "max_size": 16384, "coalesce": True,
                 "gpp_tolerance": 1e-4, "firewalls": True, "region_facets": 0, "rotate_charts": True,
                 "power_of_two": False, "square": False, "fixed_width": 0, "fixed_height": 0, "threads": 0,
                 "max_memory": 0, "mip_levels": 1, "max_level": 8}
    import inspect

    # Every C option is a keyword of build(), and build() has no option C lacks.
    params = set(inspect.signature(iseam.build).parameters) - {"mesh", "positions", "facets", "uvs", "progress",
                                                                "facet_levels", "texel_density"}
    assert params == set(d)


def test_build_from_arrays(torus_atlas, torus_arrays):
    V, F, UV = torus_arrays
    a = torus_atlas
    assert a.filter == iseam.Filter.BILINEAR and a.scale == 4
    assert a.width > 0 and a.height > 0 and a.shape == (a.height, a.width)
    assert a.corner_count == F.size
    uvs = a.uvs
    assert uvs.shape == (F.size, 2) and uvs.dtype == np.float64 and not uvs.flags.writeable
    assert np.all((uvs > 0) & (uvs < 1))
    tc = a.texel_coords
    # bilinear: x = u * W - 1/2 (iseam.h), held exactly: dyadic texel coordinates
    assert np.allclose(tc[:, 0], uvs[:, 0] * a.width - 0.5, rtol=0, atol=1e-9)
    assert np.allclose(tc[:, 1], uvs[:, 1] * a.height - 0.5, rtol=0, atol=1e-9)
    assert np.array_equal(tc, np.round(tc * 2 ** 20) / 2 ** 20)
    assert a.facet_charts.shape == (len(F),) and a.facet_charts.dtype == np.uint32
    assert a.facet_charts.max() < a.report["charts"]


def test_atlas_mesh_is_the_input_with_final_uvs(torus_atlas, torus_arrays):
    V, F, UV = torus_arrays
    m = torus_atlas.mesh
    assert np.array_equal(m.positions, V)
    assert np.array_equal(m.facets, F)
    assert np.array_equal(m.uvs, torus_atlas.uvs)
    assert m.vertex_count == len(V) and m.facet_count == len(F)


def test_report_is_a_dict_from_the_json(torus_atlas, torus_arrays):
    r = torus_atlas.report
    for key in ("width", "height", "filter", "scale", "facets", "charts", "seam_edges", "singular_vertices",
                "classes", "constrained_texels", "fill_ratio", "seconds"):
        assert key in r
    assert (r["width"], r["height"], r["facets"]) == (torus_atlas.width, torus_atlas.height, len(torus_arrays[1]))
    assert r["filter"] == "bilinear" and r["singular_vertices"] == 0


@pytest.mark.parametrize("filter", ["nearest", "bilinear", "biquadratic", "bicubic"])
def test_options_reach_the_library(library, sphere_arrays, filter):
    V, F, UV = sphere_arrays
    a = iseam.build(positions=V, facets=F, uvs=UV, filter=filter, scale=2, coalesce=False)
    assert str(a.filter) == filter and a.scale == 2
    assert a.report["charts"] == len(F)  # no coalescing: one chart per facet
    assert a.report["singular_vertices"] == 8  # the cube's corners


def test_packing_options_reach_the_library(library, sphere_arrays):
    # What the packer does with them is tested with the packer; here: each
    # value lands in its own field, as the library's own checks show.
    V, F, UV = sphere_arrays
    with pytest.raises(iseam.InvalidArgumentError, match=r"both zero or both nonzero \(200, 0\)"):
        iseam.build(positions=V, facets=F, uvs=UV, scale=4, fixed_width=200)
    with pytest.raises(iseam.InvalidArgumentError, match=r"both zero or both nonzero \(0, 120\)"):
        iseam.build(positions=V, facets=F, uvs=UV, scale=4, fixed_height=120)
    with pytest.raises(iseam.InvalidArgumentError, match="fixed size 300x120 exceeds max_size 256"):
        iseam.build(positions=V, facets=F, uvs=UV, scale=4, fixed_width=300, fixed_height=120, max_size=256)
    a = iseam.build(positions=V, facets=F, uvs=UV, scale=4, firewalls=False, rotate_charts=False, region_facets=5,
                    power_of_two=True, square=True)
    assert a.width > 0
    with pytest.raises(TypeError):
        iseam.build(positions=V, facets=F, uvs=UV, region_facets="many")


def test_thread_count_changes_no_byte(library, sphere_arrays):
    V, F, UV = sphere_arrays
    one = iseam.build(positions=V, facets=F, uvs=UV, filter="bicubic", threads=1)
    for n in (2, 8):
        other = iseam.build(positions=V, facets=F, uvs=UV, filter="bicubic", threads=n)
        assert other.stitch_map.to_bytes() == one.stitch_map.to_bytes()
        assert np.array_equal(other.uvs, one.uvs)
    with pytest.raises(iseam.InvalidArgumentError, match="threads 2000 is too many"):
        iseam.build(positions=V, facets=F, uvs=UV, threads=2000)


def test_max_size_is_enforced(library, sphere_arrays):
    V, F, UV = sphere_arrays
    with pytest.raises(iseam.LimitExceededError, match="16"):
        iseam.build(positions=V, facets=F, uvs=UV, scale=8, max_size=16)


def test_memory_budget_is_enforced_before_the_build(library, sphere_arrays):
    V, F, UV = sphere_arrays
    with pytest.raises(iseam.LimitExceededError, match="more than the memory budget of 1.00 MiB"):
        iseam.build(positions=V, facets=F, uvs=UV, scale=512, max_size=65536, max_memory=1 << 20)
    with pytest.raises(ValueError):
        iseam.build(positions=V, facets=F, uvs=UV, max_memory=-1)
    small = iseam.build(positions=V, facets=F, uvs=UV, max_memory=1 << 20)  # automatic scale: lowered to fit
    assert small.scale < iseam.build(positions=V, facets=F, uvs=UV, max_memory=2**64 - 1).scale


def test_option_type_and_range_errors(library, sphere_arrays):
    V, F, UV = sphere_arrays
    with pytest.raises(TypeError):
        iseam.build(positions=V, facets=F, uvs=UV, scale=2.5)
    with pytest.raises(ValueError):
        iseam.build(positions=V, facets=F, uvs=UV, scale=-1)
    with pytest.raises(iseam.InvalidArgumentError, match="gpp_tolerance"):
        iseam.build(positions=V, facets=F, uvs=UV, gpp_tolerance=2.0)
    with pytest.raises(TypeError):
        iseam.build(positions=V, facets=F, uvs=UV, colour="red")
    with pytest.raises(TypeError, match="either a mesh"):
        iseam.build("x.obj", positions=V, facets=F)
    with pytest.raises(TypeError, match="needs a mesh"):
        iseam.build(positions=V)


def test_polygon_lists_quads_and_pure_quad_meshes(library):
    V, Q, UV = models.cube_sphere(2)
    quads = iseam.build(positions=V, facets=Q, uvs=UV, scale=2)
    as_lists = iseam.build(positions=V, facets=[list(q) for q in Q], uvs=UV, scale=2)
    no_uvs = iseam.build(positions=V, facets=Q, scale=2)  # each quad one grid cell
    assert quads.stitch_map.to_bytes() == as_lists.stitch_map.to_bytes()
    assert no_uvs.report["singular_vertices"] == 8
    # A mixed list: one quad split into two triangles.
    mixed = [list(q) for q in Q[1:]] + [[Q[0][0], Q[0][1], Q[0][2]], [Q[0][0], Q[0][2], Q[0][3]]]
    uv = np.concatenate([UV[4:], UV[[0, 1, 2, 0, 2, 3]]])
    m = iseam.build(positions=V, facets=mixed, uvs=uv, scale=2)
    assert list(m.mesh.facet_sizes[-3:]) == [4, 3, 3]


def test_mesh_array_errors(library, torus_arrays):
    V, F, UV = torus_arrays
    with pytest.raises(ValueError, match="uvs has"):
        iseam.build(positions=V, facets=F, uvs=UV[:-1])
    with pytest.raises(ValueError, match="N x 3"):
        iseam.build(positions=V[:, :2], facets=F, uvs=UV)
    with pytest.raises(TypeError, match="integer"):
        iseam.build(positions=V, facets=F.astype(float), uvs=UV)
    with pytest.raises(ValueError, match="negative"):
        iseam.build(positions=V, facets=-F, uvs=UV)
    bad = F.copy()
    bad[3, 1] = len(V) + 10
    with pytest.raises(iseam.InvalidMeshError, match="facet 3"):
        iseam.build(positions=V, facets=bad, uvs=UV)
    nan = V.copy()
    nan[2, 0] = np.nan
    with pytest.raises(iseam.InvalidMeshError):
        iseam.build(positions=nan, facets=F, uvs=UV)


def test_not_grid_preserving_uvs_raise(library, torus_arrays):
    V, F, UV = torus_arrays
    uv = UV.copy()
    uv[:3] += 0.3  # facet 0 moved by a non-integer shift
    with pytest.raises(iseam.NotGridPreservingError):
        iseam.build(positions=V, facets=F, uvs=uv)


def test_build_from_file_and_from_mesh_give_the_arrays_result(library, tmp_path, sphere_arrays):
    V, F, UV = sphere_arrays
    path = tmp_path / "sphere.obj"
    models.write_obj(path, V, F, UV)
    from_arrays = iseam.build(positions=V, facets=F, uvs=UV, scale=4)
    from_file = iseam.build(path, scale=4)
    from_str = iseam.build(str(path), scale=4)
    mesh = iseam.read_mesh(path)
    from_mesh = iseam.build(mesh, scale=4)
    from_tuple = iseam.build((V, F, UV), scale=4)
    ref = from_arrays.stitch_map.to_bytes()
    for a in (from_file, from_str, from_mesh, from_tuple):
        assert a.stitch_map.to_bytes() == ref
        assert np.array_equal(a.uvs, from_arrays.uvs)


def test_read_mesh_arrays(library, tmp_path, torus_arrays):
    V, F, UV = torus_arrays
    models.write_obj(tmp_path / "t.obj", V, F, UV)
    with iseam.read_mesh(tmp_path / "t.obj") as m:
        assert np.array_equal(m.positions, V)
        assert np.array_equal(m.facets, F)
        assert np.array_equal(m.uvs, UV)
        assert list(np.unique(m.facet_sizes)) == [3]
    models.write_obj(tmp_path / "q.obj", V, models.cube_sphere(1)[1][:1])
    assert iseam.read_mesh(tmp_path / "q.obj").uvs is None


def test_read_mesh_errors_name_file_and_line(library, tmp_path):
    with pytest.raises(iseam.IoError, match="missing.obj"):
        iseam.read_mesh(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 7/1\n")
    with pytest.raises(iseam.InvalidMeshError, match=r"bad.obj:5"):
        iseam.read_mesh(bad)


def test_write_obj_round_trips_final_uvs(torus_atlas, tmp_path):
    torus_atlas.write_obj(tmp_path / "atlas.obj")
    back = iseam.read_mesh(tmp_path / "atlas.obj")
    assert np.array_equal(back.facets, torus_atlas.mesh.facets)
    # vt holds the shortest decimal of each double: exact
    assert np.array_equal(back.uvs, torus_atlas.uvs)
    with pytest.raises(iseam.IoError):
        torus_atlas.write_obj(tmp_path / "no" / "dir" / "atlas.obj")


def test_write_gltf_embeds_the_texture_and_reads_back(torus_atlas, tmp_path):
    image = np.zeros((torus_atlas.height, torus_atlas.width, 3), dtype=np.uint8)
    iseam.write_image(tmp_path / "texture.png", image)
    torus_atlas.write_gltf(tmp_path / "atlas.glb", texture=tmp_path / "texture.png")
    data = (tmp_path / "atlas.glb").read_bytes()
    assert data[:4] == b"glTF" and (tmp_path / "texture.png").read_bytes() in data
    back = iseam.read_mesh(tmp_path / "atlas.glb")  # the torus is triangles: same corners, float32 UVs
    assert len(back.facets) == len(torus_atlas.mesh.facets)
    assert np.allclose(back.uvs, torus_atlas.uvs, rtol=0, atol=2e-7)  # float32 of u and of 1 - v
    with pytest.raises(iseam.Error):
        torus_atlas.write_gltf(tmp_path / "atlas.glb", texture=tmp_path / "atlas.glb")


def test_progress_reports_stages_in_order(library, torus_arrays):
    V, F, UV = torus_arrays
    seen = []
    iseam.build(positions=V, facets=F, uvs=UV, scale=2, progress=lambda s, f: seen.append((s, f)))
    stages = [s for s, _ in seen]
    assert stages[0] == "input" and "stitch map" in stages
    assert all(isinstance(s, str) and 0.0 <= f <= 1.0 for s, f in seen)


class Stop(Exception):
    pass


def test_exception_in_progress_cancels_and_propagates(library, torus_arrays):
    V, F, UV = torus_arrays
    calls = []

    def progress(stage, fraction):
        calls.append(stage)
        if stage == "classes":
            raise Stop("enough")

    with pytest.raises(Stop, match="enough") as info:
        iseam.build(positions=V, facets=F, uvs=UV, scale=2, progress=progress)
    assert calls[-1] == "classes"  # cancelled at once: no later stage ran
    assert "progress" in [f.name for f in info.traceback]  # the callback's own traceback is kept
    assert "ISEAM_STATUS_CANCELLED" == iseam.status_name(iseam.Status.CANCELLED)
    assert "cancel" in iseam.last_error().lower()


def test_true_from_progress_cancels(library, torus_arrays):
    V, F, UV = torus_arrays
    with pytest.raises(iseam.CancelledError) as info:
        iseam.build(positions=V, facets=F, uvs=UV, progress=lambda s, f: s == "texels")
    assert info.value.status == iseam.Status.CANCELLED


def test_keyboard_interrupt_in_progress_cancels(library, torus_arrays):
    V, F, UV = torus_arrays

    def progress(stage, fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        iseam.build(positions=V, facets=F, uvs=UV, progress=progress)


def test_exception_at_callback_entry_is_kept_not_printed(library):
    # A signal handler may raise before _Progress.__call__ reaches its try:
    # ctypes then hands the exception to sys.unraisablehook, which keeps it.
    from types import SimpleNamespace

    from iseam.atlas import _Progress

    reporter = _Progress(None)
    error = KeyboardInterrupt()
    sys.unraisablehook(SimpleNamespace(object=reporter, exc_value=error, exc_type=KeyboardInterrupt,
                                       exc_traceback=None, err_msg=None))
    assert reporter.error is error


def test_ctrl_c_during_a_build_raises_keyboard_interrupt(library):
    code = (
        "import os, signal, threading, iseam\n"
        "from iseam import models\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "V, F, UV = models.torus(60, 30)\n"
        "fired = []\n"
        "def progress(stage, fraction):\n"
        "    if not fired:\n"
        "        fired.append(1)\n"
        "        threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        "    iseam.build(positions=V, facets=F, uvs=UV, scale=16, progress=progress)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    env = dict(os.environ, PYTHONPATH=str(Path(iseam.__file__).resolve().parents[1]), ISEAM_LIBRARY=library)
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert r.stdout == "interrupted\n", r.stdout + r.stderr
    assert "Exception ignored" not in r.stderr


def test_non_callable_progress_is_refused(library, torus_arrays):
    with pytest.raises(TypeError, match="progress"):
        iseam.build(positions=torus_arrays[0], facets=torus_arrays[1], uvs=torus_arrays[2], progress=3)


def test_views_and_stitch_map_outlive_close(library, torus_arrays):
    V, F, UV = torus_arrays
    atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=2)
    uvs_copy = atlas.uvs.copy()
    uvs, sm = atlas.uvs, atlas.stitch_map
    data = sm.to_bytes()
    atlas.close()
    assert atlas.closed
    with pytest.raises(ValueError, match="Atlas is closed"):
        atlas.width
    gc.collect()
    # The borrowed map and the views keep the atlas's memory alive.
    assert np.array_equal(uvs, uvs_copy)
    assert sm.to_bytes() == data


def test_stitch_map_is_borrowed_and_cached(torus_atlas):
    assert torus_atlas.stitch_map is torus_atlas.stitch_map
    assert torus_atlas.stitch_map.info.width == torus_atlas.width


def test_context_manager_closes(library, torus_arrays):
    V, F, UV = torus_arrays
    with iseam.build(positions=V, facets=F, uvs=UV, scale=2) as atlas:
        w = atlas.width
    assert w > 0 and atlas.closed
    with pytest.raises(ValueError):
        with atlas:
            pass


def test_handles_are_freed_when_dropped(library, torus_arrays):
    import weakref

    V, F, UV = torus_arrays
    atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=2)
    res = weakref.ref(atlas._resource)
    del atlas
    assert res() is None  # freed at once by reference counting, no cycle holds it


def test_interpreter_exit_with_live_handles_is_quiet(library, tmp_path):
    # Handles in globals, in a cycle, borrowed maps and views, none closed:
    # the interpreter must exit cleanly and print nothing.
    code = (
        "import iseam, numpy as np\n"
        "from iseam import models\n"
        "V, F, UV = models.torus(6, 4)\n"
        "atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=2)\n"
        "sm = atlas.stitch_map\n"
        "uvs = atlas.uvs\n"
        "class Node: pass\n"
        "n = Node(); n.self = n; n.atlas = iseam.build(positions=V, facets=F, uvs=UV, scale=2)\n"
        "n.map = iseam.StitchMap.from_bytes(sm.to_bytes())\n"
        "img = sm.apply(np.zeros(atlas.shape + (3,), np.uint8))\n"
        "print('ok')\n"
    )
    env = dict(os.environ, PYTHONPATH=str(Path(iseam.__file__).resolve().parents[1]), ISEAM_LIBRARY=library)
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout == "ok\n" and r.stderr == "", r.stderr


def test_mip_levels_build_one_stitch_level_per_mip_level(library):
    atlas = iseam.build(models.cube_sphere(2), mip_levels=3, filter="bicubic")
    r = atlas.report
    assert r["mip_levels"] == 3 and atlas.stitch_map.info.levels == 3
    assert atlas.scale % 4 == 0 and atlas.width % 4 == 0 and atlas.height % 4 == 0
    for level, entry in enumerate(r["levels"]):
        assert (entry["width"], entry["height"]) == (atlas.width >> level, atlas.height >> level)
        assert entry["rows"] > 0 and entry["waves"] == 1
    with pytest.raises(iseam.InvalidArgumentError, match="scale 6 is not a multiple of 4"):
        iseam.build(models.cube_sphere(2), mip_levels=3, scale=6)
    with pytest.raises(iseam.InvalidArgumentError, match="mip_levels 0"):
        iseam.build(models.cube_sphere(2), mip_levels=0)


def test_facet_levels_build_an_adaptive_atlas(library):
    V, F, UV = models.cube_sphere(3)
    levels = (V[F].mean(axis=1)[:, 0] > 0).astype(np.int64)  # two levels split by a plane
    atlas = iseam.build((V, F, UV), facet_levels=levels, filter="bicubic")
    np.testing.assert_array_equal(atlas.facet_levels, levels)
    r = atlas.report
    assert r["facets_per_level"][:2] == [int((levels == 0).sum()), int((levels == 1).sum())]
    assert r["weighted_rows"] > 0 and r["weighted_terms"] > r["weighted_rows"]
    image = np.random.default_rng(1).random((atlas.height, atlas.width, 4), dtype=np.float32)
    image = atlas.stitch_map.apply(image)
    assert iseam.seam_error(atlas, image).max_error < 1e-6
    with pytest.raises(iseam.InvalidArgumentError, match="facet_levels has 3 entries"):
        iseam.build((V, F, UV), facet_levels=[0, 1, 0])
    with pytest.raises(iseam.InvalidArgumentError, match="above max_level 1"):
        iseam.build((V, F, UV), facet_levels=levels * 2, max_level=1)
    with pytest.raises(iseam.InvalidArgumentError, match="mip_levels 2"):
        iseam.build((V, F, UV), facet_levels=levels, mip_levels=2)
    auto = iseam.build((V, F, UV), texel_density="auto")
    assert auto.report["facets_per_level"][0] > 0
