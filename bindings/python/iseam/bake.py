"""Baking into an atlas and the software renderer (iseam.h "Baking and
rendering"): procedural patterns and source surfaces in, pictures out."""

import ctypes

import numpy as np

from .ffi import as_uint, init_struct, lib
from .filters import Filter, as_filter
from .images import image_view
from .mesh import mesh_desc_of


def _is_atlas(x):
    # An iseam.Atlas, known by what it has: atlas.py imports this module
    # (Atlas.transfer), so this one does not import atlas.py.
    return callable(getattr(x, "_iseam_mesh", None)) and hasattr(x, "stitch_map")


def _bake_options(frequency, pattern_size, max_distance=None):
    o = init_struct("iseam_bake_options_init")
    if frequency is not None:
        o.frequency = float(frequency)
    if pattern_size is not None:
        o.pattern_size = float(pattern_size)
    if max_distance is not None:
        o.max_distance = float(max_distance)
    return o


def _target(mesh, out, shape, channels, dtype):
    """The output array: `out` as given, or a new one of the atlas's size (or `shape`)."""
    if out is not None:
        return out
    if shape is None:
        if not _is_atlas(mesh):
            raise TypeError("give shape=(height, width) or out= when baking into a mesh that is not an iseam.Atlas")
        shape = (mesh.height, mesh.width)
    return np.zeros((int(shape[0]), int(shape[1]), as_uint(channels, "channels")), dtype=dtype)


def bake_procedural(mesh, pattern="noise", *, filter=None, out=None, shape=None, channels=4, dtype=np.uint8,
                    frequency=None, pattern_size=None):
    """Bakes the built-in 3D pattern "checker", "noise" or "stripes" into a new
    (or the given `out`) H x W x C image and returns it. mesh: an iseam.Atlas
    (its size, filter and final UVs), or a mesh with hardware-convention UVs
    plus shape=(H, W). frequency: cells across pattern_size (default: the
    longest side of the mesh's bounding box). Every texel a facet needs under
    the filter is filled, the ring just outside each facet included; stitch
    the result to make it seamless."""
    if filter is None:
        filter = mesh.filter if _is_atlas(mesh) else Filter.BILINEAR
    image = _target(mesh, out, shape, channels, dtype)
    desc, keep = mesh_desc_of(mesh)
    view = image_view(image, "out", writable=True)
    lib.iseam_bake_procedural(ctypes.byref(desc), as_filter(filter), pattern.encode(),
                              ctypes.byref(_bake_options(frequency, pattern_size)), ctypes.byref(view))
    del keep
    return image


def bake_from_source(mesh, source_mesh, *, texture=None, vertex_colors=None, filter=None, out=None, shape=None,
                     channels=4, dtype=np.uint8, max_distance=None):
    """Bakes a source surface (the same surface with other UVs, or a remeshed
    copy) into the atlas: each texel's surface point is matched to the closest
    point of source_mesh, whose texture (H x W x C array, read bilinearly with
    the source's hardware-convention UVs) or vertex_colors (#V x 3 floats in
    [0, 1]) give the value. A texel farther than max_distance (default 2% of
    the diagonal) raises InvalidMeshError naming the facet."""
    if filter is None:
        filter = mesh.filter if _is_atlas(mesh) else Filter.BILINEAR
    if (texture is None) == (vertex_colors is None):
        raise TypeError("give exactly one of texture= and vertex_colors=")
    image = _target(mesh, out, shape, channels, dtype)
    desc, keep = mesh_desc_of(mesh)
    source_desc, source_keep = mesh_desc_of(source_mesh)
    src = init_struct("iseam_bake_source_init")
    src.mesh = ctypes.pointer(source_desc)
    if texture is not None:
        texture_view = image_view(texture, "texture")
        src.texture = ctypes.pointer(texture_view)
    else:
        colors = np.ascontiguousarray(vertex_colors, dtype=np.float32)
        if colors.ndim != 2 or colors.shape[1] != 3:
            raise ValueError(f"vertex_colors must be #V x 3, not {colors.shape}")
        src.vertex_colors = colors.ctypes.data_as(ctypes.POINTER(ctypes.c_float))
    view = image_view(image, "out", writable=True)
    lib.iseam_bake_from_source(ctypes.byref(desc), as_filter(filter), ctypes.byref(src),
                               ctypes.byref(_bake_options(None, None, max_distance)), ctypes.byref(view))
    del keep, source_keep
    return image


def transfer(old, old_image, new, *, filter=None, new_map=None, shape=None, out=None, stitch=True, srgb=False):
    """Moves old_image, painted for the atlas `old`, into the atlas `new` of the
    same mesh (other scale or facet levels, other packing) and returns the new
    image (a new array with old_image's dtype and channels, or `out`, which is
    written in place). old and new: iseam.Atlas objects, or meshes with each
    atlas's final UVs (then give filter=, shape=(H, W) or out=, and new_map=
    to stitch). Each facet's texels move through the map between its two UV
    layouts, which must be a quarter turn, a scale 2**d (|d| <= 8) and a
    whole-texel shift: copied bits for d = 0, the filter's refinement for d > 0,
    its average for d < 0; texels no facet of `new` needs are left as they
    are (0 in a new array). Then the new atlas's stitch map is applied (unless
    stitch=False), so the result is seamless. srgb: refine and average uint8
    colour channels in linear light. Another mesh, image sizes or formats, or a
    facet whose UVs do not map that way raise (InvalidArgumentError naming the
    facet, SizeMismatchError) before anything is written."""
    both_atlases = _is_atlas(old) and _is_atlas(new)
    if filter is None:
        if _is_atlas(new) or _is_atlas(old):
            filter = (new if _is_atlas(new) else old).filter
        else:
            raise TypeError("give filter= when neither old nor new is an iseam.Atlas")
    if out is None:
        if shape is None:
            if not _is_atlas(new):
                raise TypeError("give shape=(height, width) or out= when new is not an iseam.Atlas")
            shape = new.shape
        channels = old_image.shape[2:] if isinstance(old_image, np.ndarray) else ()
        out = np.zeros((int(shape[0]), int(shape[1])) + tuple(channels), dtype=getattr(old_image, "dtype", None))
    options = init_struct("iseam_stitch_options_init")
    options.srgb = int(bool(srgb))
    old_view = image_view(old_image, "old_image")
    new_view = image_view(out, "out", writable=True)
    if both_atlases and stitch and new_map is None:
        lib.iseam_atlas_transfer(old._ptr, ctypes.byref(old_view), new._ptr, ctypes.byref(new_view),
                                 ctypes.byref(options))
        return out
    if new_map is None and stitch and _is_atlas(new):
        new_map = new.stitch_map
    old_desc, old_keep = mesh_desc_of(old)
    new_desc, new_keep = mesh_desc_of(new)
    map_ptr = new_map._ptr if (stitch and new_map is not None) else None
    lib.iseam_transfer(ctypes.byref(old_desc), ctypes.byref(old_view), ctypes.byref(new_desc), as_filter(filter),
                       map_ptr, ctypes.byref(new_view), ctypes.byref(options))
    del old_keep, new_keep
    return out


def render(mesh, texture, *, width=640, height=480, filter=None, azimuth=None, elevation=None, fov=None,
           zoom_on_seams=False, diff_pattern=None, diff_gain=None, frequency=None, pattern_size=None, shading=True):
    """Renders mesh (hardware-convention UVs into texture) in software with the
    library's sampler, so the picture is what hardware filtering shows; returns
    a height x width x 3 uint8 picture, row 0 at the top. diff_pattern: colour
    |texture - that pattern at the 3D point| x diff_gain instead (no shading).
    Options left as None take the C defaults of iseam_render_options_init()."""
    o = init_struct("iseam_render_options_init")
    o.filter = as_filter(filter if filter is not None else mesh.filter if _is_atlas(mesh) else "bilinear")
    for name, value in (("azimuth", azimuth), ("elevation", elevation), ("fov", fov), ("diff_gain", diff_gain),
                        ("frequency", frequency), ("pattern_size", pattern_size)):
        if value is not None:
            setattr(o, name, float(value))
    o.zoom_on_seams = int(bool(zoom_on_seams))
    o.shading = int(bool(shading))
    pattern = diff_pattern.encode() if diff_pattern is not None else None
    o.diff_pattern = pattern
    picture = np.zeros((as_uint(height, "height"), as_uint(width, "width"), 3), dtype=np.uint8)
    desc, keep = mesh_desc_of(mesh)
    texture_view = image_view(texture, "texture")
    view = image_view(picture, "picture", writable=True)
    lib.iseam_render(ctypes.byref(desc), ctypes.byref(texture_view), ctypes.byref(o), ctypes.byref(view))
    del keep
    return picture
