"""Building an atlas (iseam.h "build"): iseam.build() and the Atlas it returns."""

import ctypes
import json
import os
import sys

import numpy as np

from . import ffi
from .bake import transfer
from .errors import CancelledError, InternalError, InvalidArgumentError
from .ffi import (AtlasRef, ObjectRef, ProgressFn, as_uint, borrowed_array, fsencode, init_struct, last_error_text,
                  lib)
from .filters import Filter, as_filter
from .mesh import MeshArrays, desc_from_arrays, mesh_desc_of
from .stitch import StitchMap

def _flag(value, name):
    return 1 if value else 0


# build() keyword -> how its value goes into iseam_build_options (same names as the C fields).
_OPTIONS = {
    "filter": lambda v, name: int(as_filter(v)),
    "scale": as_uint,
    "max_size": as_uint,
    "coalesce": _flag,
    "gpp_tolerance": lambda v, name: float(v),
    "firewalls": _flag,
    "region_facets": as_uint,
    "rotate_charts": _flag,
    "power_of_two": _flag,
    "square": _flag,
    "fixed_width": as_uint,
    "fixed_height": as_uint,
    "threads": as_uint,
    "max_memory": lambda v, name: as_uint(v, name, 64),
    "mip_levels": as_uint,
    "max_level": as_uint,
}
_FLAGS = {name for name, conv in _OPTIONS.items() if conv is _flag}


def default_build_options():
    """The C defaults of iseam_build_options_init() as keyword arguments of build()."""
    o = init_struct("iseam_build_options_init")
    out = {name: getattr(o, name) for name in _OPTIONS}
    out["filter"] = Filter(out["filter"])
    for name in _FLAGS:
        out[name] = bool(out[name])
    return out


class _Progress:
    """The C progress callback around a Python one. An exception raised by the
    Python callback (KeyboardInterrupt included) cancels the build and is kept,
    to be raised again once the library has returned; a true return cancels too."""

    def __init__(self, fn):
        _install_unraisable_hook()
        self.fn = fn
        self.error = None
        self.c_callback = ProgressFn(self)

    def __call__(self, user_data, stage, fraction):
        try:
            if self.fn is not None and self.fn(stage.decode("utf-8", "replace"), fraction):
                return 1
            return 0
        except BaseException as e:  # whatever it is, it must not unwind through C
            self.error = e
            return 1


_previous_unraisable_hook = None


def _unraisable_hook(unraisable):
    # A signal handler (Ctrl-C) can raise at the very entry of
    # _Progress.__call__, before its try: ctypes then reports the exception
    # here instead of to the caller. Keep it for build() to raise.
    if isinstance(unraisable.object, _Progress) and unraisable.exc_value is not None:
        unraisable.object.error = unraisable.exc_value
        return
    _previous_unraisable_hook(unraisable)


def _install_unraisable_hook():
    global _previous_unraisable_hook
    if _previous_unraisable_hook is None:
        _previous_unraisable_hook = sys.unraisablehook
        sys.unraisablehook = _unraisable_hook


def build(mesh=None, *, positions=None, facets=None, uvs=None, progress=None, filter=None, scale=None,
          max_size=None, coalesce=None, gpp_tolerance=None, firewalls=None, region_facets=None, rotate_charts=None,
          power_of_two=None, square=None, fixed_width=None, fixed_height=None, threads=None,
          max_memory=None, mip_levels=None, facet_levels=None, max_level=None, texel_density=None):
    """Builds a seamless atlas and its stitch map.

    mesh: a path (OBJ, PLY, OFF, OM), an iseam.Mesh, or (positions, facets, uvs);
    or leave it out and give positions=, facets=, uvs= (see iseam.mesh for shapes;
    uvs=None: each quad one grid cell, after splitting every n-gon into quads
    unless all facets are quads). The arrays are copied.

    Options left as None take the C defaults (default_build_options()):
      filter         "nearest", "bilinear", "biquadratic" or "bicubic" (or iseam.Filter)
      scale          texels per grid unit; 0 = automatic
      max_size       largest atlas side in texels
      coalesce       merge one-facet charts
      gpp_tolerance  largest accepted transition residual, grid units
      firewalls      segment the surface into compact regions coalescing may not cross
      region_facets  target facets per firewall region; 0 = automatic
      rotate_charts  let the packer turn charts by quarter turns
      power_of_two   round both atlas sides up to powers of two
      square         make the atlas square
      fixed_width, fixed_height   both nonzero: exactly this atlas size
                     (LimitExceededError if the charts do not fit)
      threads        build threads, at most 1024; 0 = all cores (the result is
                     the same bytes for any count)
      max_memory     memory budget in bytes for the build's up-front estimate
                     (LimitExceededError above it, before any per-texel work);
                     0 = half the machine's memory, 2**64 - 1 = no limit
      mip_levels     seamless MIP levels L (default 1): charts are packed at the
                     coarsest level and the stitch map has one level per MIP level;
                     scale and atlas sides become multiples of 2**(L-1) (an explicit
                     scale or fixed size that is not: InvalidArgumentError)
      facet_levels   adaptive resolution: a level r per input facet (array of
                     #F integers 0..8): facet f gets scale * 2**r texels per grid unit
      max_level      highest accepted level (default 8)
      texel_density  levels from a target density instead, texels per world unit,
                     or "auto" (the median facet keeps level 0, the atlas aims at
                     the automatic side)
      progress       callable(stage: str, fraction: float); raising inside it
                     cancels the build and the exception propagates from build();
                     returning True cancels with iseam.CancelledError.
    """
    given = {name: value for name, value in locals().items() if name in _OPTIONS}
    options = init_struct("iseam_build_options_init")
    for name, value in given.items():
        if value is not None:
            setattr(options, name, _OPTIONS[name](value, name))
    levels_array = None
    if facet_levels is not None:
        raw = np.asarray(facet_levels)
        if raw.ndim != 1 or not np.issubdtype(raw.dtype, np.integer):
            raise TypeError(f"facet_levels must be a 1-D integer array, not {raw.dtype} of shape {raw.shape}")
        if raw.size and (raw.min() < 0 or raw.max() > 255):
            raise InvalidArgumentError(f"facet_levels: level {int(raw.max() if raw.max() > 255 else raw.min())} "
                                       f"out of range [0, {ffi.MAX_FACET_LEVEL}]")
        levels_array = np.ascontiguousarray(raw, dtype=np.uint8)
        options.facet_levels = levels_array.ctypes.data_as(ctypes.POINTER(ctypes.c_uint8))
        options.facet_level_count = levels_array.size
    if texel_density is not None:
        options.texel_density = ffi.TEXEL_DENSITY_AUTO if texel_density == "auto" else float(texel_density)
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable(stage, fraction), not {type(progress).__name__}")
    # Installed even without a Python callback, so Ctrl-C reaches the build
    # at its next progress report instead of waiting for it to finish.
    reporter = _Progress(progress)
    options.progress = reporter.c_callback

    arrays_given = positions is not None or facets is not None or uvs is not None
    if mesh is not None and arrays_given:
        raise TypeError("give either a mesh or positions=/facets=/uvs=, not both")
    out = AtlasRef()
    try:
        if mesh is None:
            if positions is None or facets is None:
                raise TypeError("build() needs a mesh (path, iseam.Mesh) or positions= and facets=")
            desc, keep = desc_from_arrays(positions, facets, uvs)
            lib.iseam_atlas_build(ctypes.byref(desc), ctypes.byref(options), ctypes.byref(out))
        elif isinstance(mesh, (str, bytes, os.PathLike)):
            lib.iseam_atlas_build_from_file(fsencode(mesh), ctypes.byref(options), ctypes.byref(out))
        else:
            desc, keep = mesh_desc_of(mesh)
            lib.iseam_atlas_build(ctypes.byref(desc), ctypes.byref(options), ctypes.byref(out))
    except CancelledError:
        if reporter.error is not None:
            raise reporter.error from None
        raise
    atlas = Atlas(out)
    if reporter.error is not None:  # the library finished although asked to stop
        atlas.close()
        raise reporter.error
    return atlas


class Atlas(ObjectRef):
    """A built atlas (iseam_atlas). Arrays are read-only views of the atlas's
    memory (no copy) that stay valid after close()."""

    _destroy = "iseam_atlas_destroy"

    def __init__(self, ptr):
        super().__init__(ptr)
        self._stitch_map = None
        self._report = None

    @property
    def width(self):
        return lib.iseam_atlas_width(self._ptr)

    @property
    def height(self):
        return lib.iseam_atlas_height(self._ptr)

    @property
    def shape(self):
        """(height, width): the shape of an image for this atlas, channels aside."""
        return self.height, self.width

    @property
    def filter(self):
        return Filter(lib.iseam_atlas_filter(self._ptr))

    @property
    def scale(self):
        return lib.iseam_atlas_scale(self._ptr)

    @property
    def corner_count(self):
        return lib.iseam_atlas_corner_count(self._ptr)

    @property
    def uvs(self):
        """#corners x 2 float64 final UVs, hardware convention, input corner order."""
        return borrowed_array(lib.iseam_atlas_uvs(self._ptr), np.float64, (self.corner_count, 2), self._keep())

    @property
    def texel_coords(self):
        """#corners x 2 float64, exact atlas texel space (see iseam.h)."""
        return borrowed_array(lib.iseam_atlas_texel_coords(self._ptr), np.float64, (self.corner_count, 2), self._keep())

    def _iseam_mesh(self):
        """The mesh functions taking any mesh use (mesh.mesh_desc_of)."""
        return self.mesh

    @property
    def mesh(self):
        """The input positions and facets with the final UVs (MeshArrays)."""
        desc = init_struct("iseam_mesh_desc_init")
        lib.iseam_atlas_get_mesh(self._ptr, ctypes.byref(desc))
        return MeshArrays(desc, self._keep())

    @property
    def facet_count(self):
        return self.mesh.facet_count

    @property
    def facet_levels(self):
        """Level r of each facet (#F uint8): scale * 2**r texels per grid unit."""
        return borrowed_array(lib.iseam_atlas_facet_levels(self._ptr), np.uint8, (self.facet_count,), self._keep())

    @property
    def facet_charts(self):
        """Chart index of each facet (#F uint32)."""
        return borrowed_array(lib.iseam_atlas_facet_charts(self._ptr), np.uint32, (self.facet_count,), self._keep())

    @property
    def report(self):
        """The build report (iseam_atlas_report_json) as a dict."""
        if self._report is None:
            raw = lib.iseam_atlas_report_json(self._ptr)
            if not raw:
                raise InternalError(last_error_text() or "iseam_atlas_report_json returned NULL")
            try:
                self._report = json.loads(ctypes.string_at(raw).decode("utf-8"))
            finally:
                lib.iseam_free(raw)
        return self._report

    @property
    def stitch_map(self):
        """The atlas's StitchMap, borrowed: it keeps the atlas's memory alive."""
        if self._stitch_map is None:
            keep = self._keep()
            self._stitch_map = StitchMap(lib.iseam_atlas_stitch_map(self._ptr), owner=keep)
        return self._stitch_map

    def transfer(self, old_atlas, old_image, **options):
        """old_image, painted for old_atlas (another atlas of the same mesh),
        moved into this atlas and stitched: a new image (iseam.transfer())."""
        return transfer(old_atlas, old_image, self, **options)

    def write_obj(self, path):
        """Writes the mesh with its final UVs as OBJ (temporary file + rename)."""
        lib.iseam_atlas_write_obj(self._ptr, fsencode(path))

    def write_gltf(self, path, texture=None):
        """Writes the mesh with its final UVs as glTF 2.0 (.glb or .gltf), with
        texture (a PNG or JPEG path: the stitched atlas) embedded, its sampler
        set for the atlas's filter (iseam_mesh_write_gltf)."""
        desc = init_struct("iseam_mesh_desc_init")
        lib.iseam_atlas_get_mesh(self._ptr, ctypes.byref(desc))
        lib.iseam_mesh_write_gltf(fsencode(path), ctypes.byref(desc), int(self.filter),
                                  fsencode(texture) if texture is not None else None)

    def __repr__(self):
        if self.closed:
            return "<iseam.Atlas closed>"
        return f"<iseam.Atlas {self.width}x{self.height} {self.filter} scale {self.scale}>"
