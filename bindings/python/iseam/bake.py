"""Baking into an atlas and the software renderer (iseam.h "Baking and
rendering"): procedural patterns and source surfaces in, pictures out."""

import ctypes

import numpy as np

from .atlas import Atlas
from .ffi import as_uint, init_struct, lib
from .filters import Filter, as_filter
from .images import image_view
from .mesh import mesh_desc_of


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
        if not isinstance(mesh, Atlas):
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
        filter = mesh.filter if isinstance(mesh, Atlas) else Filter.BILINEAR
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
        filter = mesh.filter if isinstance(mesh, Atlas) else Filter.BILINEAR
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


def render(mesh, texture, *, width=640, height=480, filter=None, azimuth=None, elevation=None, fov=None,
           zoom_on_seams=False, diff_pattern=None, diff_gain=None, frequency=None, pattern_size=None, shading=True):
    """Renders mesh (hardware-convention UVs into texture) in software with the
    library's sampler, so the picture is what hardware filtering shows; returns
    a height x width x 3 uint8 picture, row 0 at the top. diff_pattern: colour
    |texture - that pattern at the 3D point| x diff_gain instead (no shading).
    Options left as None take the C defaults of iseam_render_options_init()."""
    o = init_struct("iseam_render_options_init")
    o.filter = as_filter(filter if filter is not None else mesh.filter if isinstance(mesh, Atlas) else "bilinear")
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
