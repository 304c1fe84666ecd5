"""Stitch maps (iseam.h "stitch maps", "stitching"): load, save, inspect, craft
and apply to numpy images."""

import ctypes
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .ffi import (Image, Rect, StitchMapInfo, StitchMapRef, WaveView, ObjectRef, address_of, as_uint,
                  borrowed_array, fsencode, init_struct, lib)
from .filters import Filter, as_filter
from .images import image_format, image_view

_U32 = ctypes.POINTER(ctypes.c_uint32)
_F32 = ctypes.POINTER(ctypes.c_float)


@dataclass(frozen=True)
class StitchMapInfoResult:
    filter: Filter
    width: int      # of level 0
    height: int
    levels: int     # seamless MIP levels, >= 1
    waves: int      # total over levels
    rows: int       # constrained texels, total over levels
    terms: int      # source terms, total over levels


class Wave(NamedTuple):
    """One wave as CSR arrays: dst[r] = sum(weights[k] * image[src[k]] for k in
    range(offsets[r], offsets[r + 1])), indices into the level's memory order
    (row * width + column, row 0 at the top)."""
    dst: np.ndarray      # rows, uint32
    offsets: np.ndarray  # rows + 1, uint32
    src: np.ndarray      # terms, uint32
    weights: np.ndarray  # terms, float32


class StitchMap(ObjectRef):
    """An iseam_stitch_map: StitchMap.load(path), StitchMap.from_bytes(data),
    StitchMap.create(...), or Atlas.stitch_map (borrowed from the atlas, which
    it keeps alive)."""

    _destroy = "iseam_stitch_map_destroy"

    def __init__(self, ptr, owner=None):
        if owner is not None:  # borrowed: the atlas frees it
            self._destroy = None
        super().__init__(ptr, owner)

    # ------------------------------------------------------------ creation
    @classmethod
    def load(cls, path):
        """Loads and validates a stitch map file (DESIGN.md §5)."""
        ptr = StitchMapRef()
        lib.iseam_stitch_map_load(fsencode(path), ctypes.byref(ptr))
        return cls(ptr)

    @classmethod
    def from_bytes(cls, data):
        """Parses and validates a serialised map from any bytes-like object."""
        buf = np.frombuffer(data, np.uint8)
        ptr = StitchMapRef()
        lib.iseam_stitch_map_load_memory(buf.ctypes.data if buf.size else b"", buf.size, ctypes.byref(ptr))
        return cls(ptr)

    @classmethod
    def create(cls, filter, width, height, levels):
        """A map from explicit waves, validated like a loaded one. `levels` is a
        list with one list of waves per level; a wave is a Wave or a
        (dst, offsets, src, weights) tuple of arrays (offsets may be None when
        the wave has no rows). Level l has size max(1, width >> l) x max(1, height >> l)."""
        levels = list(levels)
        waves_per_level = (ctypes.c_uint32 * max(1, len(levels)))(*[len(ws) for ws in levels])
        flat = [w for ws in levels for w in ws]
        views = (WaveView * max(1, len(flat)))()
        keep = []
        for k, wave in enumerate(flat):
            dst, offsets, src, weights = wave
            dst = np.ascontiguousarray(dst, np.uint32).reshape(-1)
            offsets = (np.zeros(1, np.uint32) if offsets is None else
                       np.ascontiguousarray(offsets, np.uint32).reshape(-1))
            src = np.ascontiguousarray(src, np.uint32).reshape(-1)
            weights = np.ascontiguousarray(weights, np.float32).reshape(-1)
            if offsets.size != dst.size + 1:
                raise ValueError(f"wave {k}: offsets has {offsets.size} entries, expected rows + 1 = {dst.size + 1}")
            if src.size != weights.size:
                raise ValueError(f"wave {k}: {src.size} src indices but {weights.size} weights")
            keep += [dst, offsets, src, weights]
            v = views[k]
            v.rows, v.terms = dst.size, src.size
            v.dst, v.offsets = dst.ctypes.data_as(_U32), offsets.ctypes.data_as(_U32)
            v.src, v.weights = src.ctypes.data_as(_U32), weights.ctypes.data_as(_F32)
        ptr = StitchMapRef()
        lib.iseam_stitch_map_create(as_filter(filter), _u32(width, "width"), _u32(height, "height"),
                                    _u32(len(levels), "levels"), waves_per_level, views, ctypes.byref(ptr))
        return cls(ptr)

    # -------------------------------------------------------------- saving
    def save(self, path):
        """Writes the map (temporary file + rename)."""
        lib.iseam_stitch_map_save(self._ptr, fsencode(path))

    def to_bytes(self):
        """The serialised map, as written by save()."""
        data, size = ctypes.c_void_p(), ctypes.c_size_t()
        lib.iseam_stitch_map_save_memory(self._ptr, ctypes.byref(data), ctypes.byref(size))
        try:
            return ctypes.string_at(data.value, size.value)
        finally:
            lib.iseam_free(data)

    # ----------------------------------------------------------- inspection
    @property
    def info(self):
        s = StitchMapInfo()
        s.struct_size = ctypes.sizeof(StitchMapInfo)
        lib.iseam_stitch_map_get_info(self._ptr, ctypes.byref(s))
        return StitchMapInfoResult(Filter(s.filter), s.width, s.height, s.levels, s.waves, s.rows, s.terms)

    @property
    def width(self):
        return self.info.width

    @property
    def height(self):
        return self.info.height

    @property
    def levels(self):
        return self.info.levels

    def level_size(self, level):
        """(height, width) of an image for `level`: the shape apply() expects."""
        info = self.info
        return max(1, info.height >> level), max(1, info.width >> level)

    def level_waves(self, level):
        """Number of waves of a level (0 for a level the map does not have)."""
        return lib.iseam_stitch_map_level_waves(self._ptr, _u32(level, "level"))

    def wave(self, level, index):
        """A Wave of read-only arrays borrowed from the map (no copy)."""
        v = WaveView()
        lib.iseam_stitch_map_get_wave(self._ptr, _u32(level, "level"), _u32(index, "wave"), ctypes.byref(v))
        keep = self._keep()
        return Wave(borrowed_array(address_of(v.dst), np.uint32, (v.rows,), keep),
                    borrowed_array(address_of(v.offsets), np.uint32, (v.rows + 1,), keep),
                    borrowed_array(address_of(v.src), np.uint32, (v.terms,), keep),
                    borrowed_array(address_of(v.weights), np.float32, (v.terms,), keep))

    def waves(self, level=0):
        return [self.wave(level, i) for i in range(self.level_waves(level))]

    # ------------------------------------------------------------- applying
    def apply(self, image, level=0, out=None, srgb=False, runtime=None, region=None, regions=None):
        """Stitches `image` (H x W x C or H x W; uint8, uint16, float16 or
        float32) and returns the result.

        Without `out`, returns a stitched copy and leaves `image` alone. With
        out=image the image is stitched in place; with another array of the
        same shape and dtype, image is copied into it first. `out` is handed to
        the library as it is (strided rows included): no copy, but its pixels
        must be packed within a row. srgb: decode sRGB before, encode after
        weighted rows (matters for uint8). An image of another size than the
        level raises SizeMismatchError and is left untouched.

        runtime: an iseam.Runtime to stitch with OpenCL (same result, bit for
        bit); the map is uploaded to it once and reused. Default: the C++
        reference path on this thread.

        region=(x, y, width, height) or regions=[...]: partial re-stitch. The
        image was stitched with this map before and changed only inside these
        rectangles (x a column, y a row counted from the top, like the array's
        indices); only the rows the change makes stale are applied, and the
        result equals a full stitch, byte for byte."""
        if runtime is not None:
            return runtime.apply(self, image, level=level, out=out, srgb=srgb, region=region, regions=regions)
        ptr = self._ptr
        rects = as_rects(region, regions)
        if rects is None:
            return stitch_into(image, out, level, srgb, self.level_size,
                               lambda lvl, view, opts: lib.iseam_stitch_map_apply(ptr, lvl, view, opts))
        return stitch_into(image, out, level, srgb, self.level_size,
                           lambda lvl, view, opts: lib.iseam_stitch_map_apply_region(ptr, lvl, view, rects[0],
                                                                                     rects[1], opts))

    def apply_mip_chain(self, image, count=None, srgb=False, runtime=None):
        """The stitched MIP chain of a painted texture (DESIGN.md §4.9), as a
        list of new arrays, level 0 first: a stitched copy of `image`, then
        each level downsampled from the one before (iseam.downsample()) and,
        while the map has seamless levels, stitched with the map's level.
        Levels past the map's are ordinary MIP levels. count: levels to make,
        1 to iseam.mip_level_count(W, H); None = the full chain down to 1 x 1.
        `image` is left alone. runtime: an iseam.Runtime to run the chain on
        the device (same bits); default the C++ reference path."""
        if runtime is not None:
            return runtime.apply_mip_chain(self, image, count=count, srgb=srgb)
        ptr = self._ptr
        return mip_chain_into(image, count, srgb,
                              lambda views, n, opts: lib.iseam_stitch_map_apply_mip_chain(ptr, views, n, opts))

    def __repr__(self):
        if self.closed:
            return "<iseam.StitchMap closed>"
        i = self.info
        return (f"<iseam.StitchMap {i.width}x{i.height} {i.filter}, {i.levels} level(s), {i.waves} wave(s), "
                f"{i.rows} rows>")


def _u32(value, name):
    return as_uint(value, name)


def as_rects(region, regions):
    """apply()'s region / regions as a ctypes array of iseam_rect, or None for
    a full stitch."""
    if region is not None and regions is not None:
        raise TypeError("give region or regions, not both")
    if region is not None:
        regions = [region]
    if regions is None:
        return None
    rects = (Rect * max(1, len(regions)))()
    for i, r in enumerate(regions):
        try:
            x, y, w, h = r
        except (TypeError, ValueError):
            raise TypeError(f"region {r!r}: expected (x, y, width, height)") from None
        rects[i] = Rect(_u32(x, "x"), _u32(y, "y"), _u32(w, "width"), _u32(h, "height"))
    return (rects, len(regions))


_STITCH_OPTIONS = {}


def stitch_options(srgb):
    """A pointer to iseam_stitch_options with `srgb`, made once and kept: the
    hot path passes a ready pointer."""
    entry = _STITCH_OPTIONS.get(srgb)
    if entry is None:
        opts = init_struct("iseam_stitch_options_init")
        opts.srgb = 1 if srgb else 0
        entry = _STITCH_OPTIONS[srgb] = (opts, ctypes.byref(opts))
    return entry[1]


def stitch_into(image, out, level, srgb, level_size, call):
    """The out= rules of StitchMap.apply for any stitcher: `call(level, image
    view pointer, options pointer)` stitches in place; level_size(level) gives
    the (height, width) it expects."""
    level = _u32(level, "level")
    opts = stitch_options(bool(srgb))
    if out is None:
        image_format(image, "image")
        out = np.array(image, order="C", copy=True)
        view = image_view(out, "image", writable=True)
    elif out is image:
        view = image_view(out, "image", writable=True)
    else:
        image_format(image, "image")
        view = image_view(out, "out", writable=True)
        if out.shape != image.shape:
            raise ValueError(f"out has shape {out.shape} but image has shape {image.shape}")
        if out.dtype != image.dtype:
            raise TypeError(f"out has dtype {out.dtype} but image has dtype {image.dtype}")
        if out.shape[:2] != level_size(level):
            # Let the library refuse the size (its message) before out is overwritten.
            call(level, ctypes.byref(view), opts)
        np.copyto(out, image)
    call(level, ctypes.byref(view), opts)
    return out


def mip_chain_into(image, count, srgb, call):
    """apply_mip_chain() for any chain stitcher: new arrays for the levels
    (level 0 a copy of image), then `call(levels pointer, count, options
    pointer)` fills them in place."""
    h, w, _, _ = image_format(image, "image")
    full = lib.iseam_mip_level_count(w, h)
    count = full if count is None else _u32(count, "count")
    levels = [np.array(image, order="C", copy=True)]
    # A count past the full chain is refused by the library, which reads no
    # level but levels[0] before it checks.
    levels += [np.empty(mip_level_shape(image, l), image.dtype) for l in range(1, min(count, full))]
    views = (Image * len(levels))(*[image_view(a, f"levels[{l}]", writable=True) for l, a in enumerate(levels)])
    call(views, count, stitch_options(bool(srgb)))
    return levels


def mip_level_count(width, height):
    """Levels of a full MIP chain of a width x height image:
    floor(log2(max(width, height))) + 1 (iseam_mip_level_count); 0 when a side is 0."""
    return lib.iseam_mip_level_count(as_uint(width, "width"), as_uint(height, "height"))


def mip_level_shape(image, level):
    """The shape of MIP level `level` of an H x W (x C) array: max(1, H >> level)
    x max(1, W >> level), channels kept."""
    h, w = image.shape[:2]
    return (max(1, h >> level), max(1, w >> level)) + tuple(image.shape[2:])


def downsample(image, srgb=False):
    """The next MIP level of `image` (iseam_image_downsample), as a new array
    of the same dtype and channels, max(1, H // 2) x max(1, W // 2): each
    texel the average of a 2x2 box of image (a side of 1 is repeated, an odd
    side drops its last row or column); uint8 / uint16 rounded in integers,
    float16 / float32 averaged in float32. srgb: uint8 colour channels are
    averaged in linear light, as the stitch's weighted rows do. The same
    bits as the OpenCL runtime's levels."""
    image_format(image, "image")
    try:
        src = image_view(image, "image")
    except ValueError:  # pixels not packed within a row: a packed copy
        image = np.ascontiguousarray(image)
        src = image_view(image, "image")
    out = np.empty(mip_level_shape(image, 1), image.dtype)
    dst = image_view(out, "out", writable=True)
    lib.iseam_image_downsample(ctypes.byref(src), ctypes.byref(dst), stitch_options(bool(srgb)))
    return out
