"""The ctypes layer over include/iseam/iseam.h (after llvmlite/binding/ffi.py).

Everything that touches the shared library is here: finding and loading it,
the version check, the C structs, every function's argtypes/restype in one
table, status codes turned into exceptions, and the handle base class. The
modules beside it (mesh, atlas, stitch, images, metric) build the Python API
on top and never declare a C type themselves.
"""

import ctypes
import ctypes.util
import os
import sys
import threading
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char_p, c_double, c_float, c_int, c_size_t, c_uint, c_uint8, c_uint32,
                    c_uint64, c_void_p)
from pathlib import Path

from .errors import Error, LibraryError, NoDeviceError, error_for_status

# The header this module was written against (include/iseam/iseam.h).
HEADER_VERSION = (0, 1, 0)
HEADER_VERSION_NUMBER = HEADER_VERSION[0] * 10000 + HEADER_VERSION[1] * 100 + HEADER_VERSION[2]

# ------------------------------------------------------------------ C types
# C enums whose sentinel is 0x7fffffff are int-sized.
c_enum = c_int
c_status = c_int


def _opaque(name):
    """A pointer to an incomplete struct: a distinct type per handle, so ctypes
    refuses to pass an atlas where a stitch map is expected."""
    return POINTER(type(name, (Structure,), {}))


MeshRef = _opaque("iseam_mesh")
AtlasRef = _opaque("iseam_atlas")
StitchMapRef = _opaque("iseam_stitch_map")
RuntimeRef = _opaque("iseam_runtime")
DeviceMapRef = _opaque("iseam_device_map")

ProgressFn = CFUNCTYPE(c_int, c_void_p, c_char_p, c_double)
# iseam_set_allocator's functions (for embedders; Python keeps malloc/free).
AllocateFn = CFUNCTYPE(c_void_p, c_size_t)
DeallocateFn = CFUNCTYPE(None, c_void_p)


class MeshDesc(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("positions", POINTER(c_double)),
        ("vertex_count", c_size_t),
        ("facet_sizes", POINTER(c_uint32)),
        ("corners", POINTER(c_uint32)),
        ("facet_count", c_size_t),
        ("uvs", POINTER(c_double)),
    ]


class BuildOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("filter", c_enum),
        ("scale", c_uint32),
        ("max_size", c_uint32),
        ("coalesce", c_int),
        ("gpp_tolerance", c_double),
        ("progress", ProgressFn),
        ("progress_user_data", c_void_p),
        ("firewalls", c_int),
        ("region_facets", c_uint32),
        ("rotate_charts", c_int),
        ("power_of_two", c_int),
        ("square", c_int),
        ("fixed_width", c_uint32),
        ("fixed_height", c_uint32),
        ("threads", c_uint32),
        ("max_memory", c_uint64),
        ("mip_levels", c_uint32),
        ("facet_levels", POINTER(c_uint8)),
        ("facet_level_count", c_size_t),
        ("max_level", c_uint32),
        ("texel_density", c_double),
    ]


MAX_FACET_LEVEL = 8  # ISEAM_MAX_FACET_LEVEL
TEXEL_DENSITY_AUTO = -1.0  # ISEAM_TEXEL_DENSITY_AUTO
REPORT_MAX_STAGES = 24  # ISEAM_REPORT_MAX_STAGES (checked against the header by the tests)
MAX_STITCH_LEVELS = 17  # ISEAM_MAX_STITCH_LEVELS (checked against the header by the tests)


class Report(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("version", c_char_p),
        ("filter", c_int),
        ("scale", c_uint32), ("width", c_uint32), ("height", c_uint32),
        ("quad_split", c_int),
        ("facets", c_uint64), ("vertices", c_uint64), ("corners", c_uint64), ("interior_edges", c_uint64),
        ("boundary_edges", c_uint64), ("seam_edges", c_uint64),
        ("singular_vertices", c_uint64), ("singular_plus_quarter", c_uint64), ("singular_minus_quarter", c_uint64),
        ("singular_half", c_uint64),
        ("degenerate_edges", c_uint64), ("flipped_facets", c_uint64), ("degenerate_facets", c_uint64),
        ("gpp_max_residual", c_double),
        ("required_texels", c_uint64), ("border_texels", c_uint64), ("classes", c_uint64),
        ("constrained_texels", c_uint64),
        ("constrained_inner_classes", c_uint64), ("constrained_inner_texels", c_uint64),
        ("regions", c_uint64), ("non_disk_regions", c_uint64), ("firewall_edges", c_uint64),
        ("charts", c_uint64), ("largest_chart_facets", c_uint64), ("largest_chart_texels", c_uint64),
        ("fill_ratio", c_double), ("texel_utilisation", c_double),
        ("memory_estimate_bytes", c_uint64),
        ("stitch_waves", c_uint32),
        ("stage_count", c_uint32),
        ("stage_names", c_char_p * REPORT_MAX_STAGES),
        ("stage_seconds", c_double * REPORT_MAX_STAGES),
        ("mip_levels", c_uint32),
        ("level_width", c_uint32 * MAX_STITCH_LEVELS), ("level_height", c_uint32 * MAX_STITCH_LEVELS),
        ("level_rows", c_uint64 * MAX_STITCH_LEVELS),
        ("level_waves", c_uint32 * MAX_STITCH_LEVELS),
        ("facets_per_level", c_uint64 * (MAX_FACET_LEVEL + 1)),
        ("weighted_rows", c_uint64), ("weighted_terms", c_uint64),
    ]


class StitchMapInfo(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("filter", c_enum),
        ("width", c_uint32),
        ("height", c_uint32),
        ("levels", c_uint32),
        ("waves", c_uint32),
        ("rows", c_uint64),
        ("terms", c_uint64),
    ]


class WaveView(Structure):
    _fields_ = [
        ("rows", c_uint32),
        ("terms", c_uint32),
        ("dst", POINTER(c_uint32)),
        ("offsets", POINTER(c_uint32)),
        ("src", POINTER(c_uint32)),
        ("weights", POINTER(c_float)),
    ]


class Image(Structure):
    _fields_ = [
        ("data", c_void_p),
        ("width", c_uint32),
        ("height", c_uint32),
        ("channels", c_uint32),
        ("format", c_enum),
        ("row_pitch", c_size_t),
    ]


class Rect(Structure):
    _fields_ = [("x", c_uint32), ("y", c_uint32), ("width", c_uint32), ("height", c_uint32)]


class StitchOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("srgb", c_int),
    ]


class SeamErrorOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("samples_per_edge", c_uint32),
        ("seed", c_uint64),
    ]


class SeamErrorResult(Structure):
    _fields_ = [
        ("seam_edges", c_size_t),
        ("samples", c_size_t),
        ("max_error", c_double),
        ("rms_error", c_double),
    ]


class BakeOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("frequency", c_double),
        ("max_distance", c_double),
        ("pattern_size", c_double),
    ]


class BakeSource(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("mesh", POINTER(MeshDesc)),
        ("texture", POINTER(Image)),
        ("vertex_colors", POINTER(c_float)),
    ]


class RenderOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("filter", c_enum),
        ("azimuth", c_double),
        ("elevation", c_double),
        ("fov", c_double),
        ("zoom_on_seams", c_int),
        ("diff_pattern", c_char_p),
        ("diff_gain", c_double),
        ("frequency", c_double),
        ("shading", c_int),
        ("output_uvs", c_int),
        ("pattern_size", c_double),
    ]


class DeviceInfo(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("index", c_uint32),
        ("type", c_enum),
        ("name", ctypes.c_char * 256),
        ("platform", ctypes.c_char * 256),
        ("version", ctypes.c_char * 128),
        ("compute_units", c_uint32),
        ("global_memory", c_uint64),
    ]


class RuntimeOptions(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("device_type", c_enum),
        ("device_index", ctypes.c_int32),
        ("device_name", c_char_p),
    ]


class RuntimeInfo(Structure):
    _fields_ = [
        ("struct_size", c_size_t),
        ("device", DeviceInfo),
        ("owns_context", c_int),
        ("program_reused", c_int),
        ("program_builds", c_uint64),
        ("context", c_void_p),
        ("command_queue", c_void_p),
    ]


class ClImage(Structure):
    _fields_ = [
        ("buffer", c_void_p),
        ("offset", c_size_t),
        ("width", c_uint32),
        ("height", c_uint32),
        ("channels", c_uint32),
        ("format", c_enum),
        ("row_pitch", c_size_t),
    ]


# ------------------------------------------------------------ declarations
_STATUS = "status"  # restype marker: c_int checked by _check_status

# Every function of the header, in the header's order: name -> (restype, argtypes).
# tests/test_header.py parses iseam.h and fails when the two drift apart.
FUNCTIONS = {
    # version
    "iseam_version_number": (c_uint, []),
    "iseam_version_string": (c_char_p, []),
    # errors
    "iseam_last_error": (c_char_p, []),
    "iseam_status_name": (c_char_p, [c_status]),
    "iseam_free": (None, [c_void_p]),
    "iseam_set_allocator": (_STATUS, [AllocateFn, DeallocateFn]),
    # filters
    "iseam_filter_name": (c_char_p, [c_enum]),
    "iseam_filter_parse": (_STATUS, [c_char_p, POINTER(c_enum)]),
    # meshes
    "iseam_mesh_desc_init": (None, [POINTER(MeshDesc)]),
    "iseam_mesh_read": (_STATUS, [c_char_p, POINTER(MeshRef)]),
    "iseam_mesh_destroy": (None, [MeshRef]),
    "iseam_mesh_get_desc": (_STATUS, [MeshRef, POINTER(MeshDesc)]),
    # build
    "iseam_build_options_init": (None, [POINTER(BuildOptions)]),
    "iseam_atlas_build": (_STATUS, [POINTER(MeshDesc), POINTER(BuildOptions), POINTER(AtlasRef)]),
    "iseam_atlas_build_from_file": (_STATUS, [c_char_p, POINTER(BuildOptions), POINTER(AtlasRef)]),
    "iseam_atlas_destroy": (None, [AtlasRef]),
    "iseam_atlas_width": (c_uint32, [AtlasRef]),
    "iseam_atlas_height": (c_uint32, [AtlasRef]),
    "iseam_atlas_filter": (c_enum, [AtlasRef]),
    "iseam_atlas_scale": (c_uint32, [AtlasRef]),
    "iseam_atlas_corner_count": (c_size_t, [AtlasRef]),
    "iseam_atlas_uvs": (c_void_p, [AtlasRef]),
    "iseam_atlas_texel_coords": (c_void_p, [AtlasRef]),
    "iseam_atlas_facet_charts": (c_void_p, [AtlasRef]),
    "iseam_atlas_facet_levels": (c_void_p, [AtlasRef]),
    "iseam_atlas_get_mesh": (_STATUS, [AtlasRef, POINTER(MeshDesc)]),
    # A void pointer, not c_char_p: the blob must go back to iseam_free().
    "iseam_atlas_get_report": (_STATUS, [AtlasRef, POINTER(Report)]),
    "iseam_atlas_report_json": (c_void_p, [AtlasRef]),
    "iseam_atlas_write_obj": (_STATUS, [AtlasRef, c_char_p]),
    "iseam_mesh_write_gltf": (_STATUS, [c_char_p, POINTER(MeshDesc), c_enum, c_char_p]),
    # stitch maps
    "iseam_atlas_stitch_map": (StitchMapRef, [AtlasRef]),
    "iseam_stitch_map_load": (_STATUS, [c_char_p, POINTER(StitchMapRef)]),
    "iseam_stitch_map_load_memory": (_STATUS, [c_void_p, c_size_t, POINTER(StitchMapRef)]),
    "iseam_stitch_map_save": (_STATUS, [StitchMapRef, c_char_p]),
    "iseam_stitch_map_save_memory": (_STATUS, [StitchMapRef, POINTER(c_void_p), POINTER(c_size_t)]),
    "iseam_stitch_map_destroy": (None, [StitchMapRef]),
    "iseam_stitch_map_get_info": (_STATUS, [StitchMapRef, POINTER(StitchMapInfo)]),
    "iseam_stitch_map_level_waves": (c_uint32, [StitchMapRef, c_uint32]),
    "iseam_stitch_map_get_wave": (_STATUS, [StitchMapRef, c_uint32, c_uint32, POINTER(WaveView)]),
    "iseam_stitch_map_create": (_STATUS, [c_enum, c_uint32, c_uint32, c_uint32, POINTER(c_uint32), POINTER(WaveView),
                                          POINTER(StitchMapRef)]),
    # images
    "iseam_format_size": (c_size_t, [c_enum]),
    "iseam_image_read": (_STATUS, [c_char_p, POINTER(Image)]),
    "iseam_image_write": (_STATUS, [c_char_p, POINTER(Image)]),
    "iseam_image_write_mip_chain": (_STATUS, [c_char_p, POINTER(Image), c_uint32]),
    "iseam_image_read_level": (_STATUS, [c_char_p, c_uint32, POINTER(Image)]),
    # stitching
    "iseam_stitch_options_init": (None, [POINTER(StitchOptions)]),
    "iseam_stitch_map_apply": (_STATUS, [StitchMapRef, c_uint32, POINTER(Image), POINTER(StitchOptions)]),
    "iseam_stitch_map_apply_region": (_STATUS, [StitchMapRef, c_uint32, POINTER(Image), POINTER(Rect), c_size_t,
                                                POINTER(StitchOptions)]),
    # MIP chains
    "iseam_mip_level_count": (c_uint32, [c_uint32, c_uint32]),
    "iseam_image_downsample": (_STATUS, [POINTER(Image), POINTER(Image), POINTER(StitchOptions)]),
    "iseam_stitch_map_apply_mip_chain": (_STATUS, [StitchMapRef, POINTER(Image), c_uint32, POINTER(StitchOptions)]),
    # sampling
    "iseam_sample": (_STATUS, [POINTER(Image), c_enum, c_double, c_double, POINTER(c_float)]),
    # seam metric
    "iseam_seam_error_options_init": (None, [POINTER(SeamErrorOptions)]),
    "iseam_seam_error": (_STATUS, [POINTER(MeshDesc), POINTER(Image), c_enum, POINTER(SeamErrorOptions),
                                   POINTER(SeamErrorResult)]),
    # baking and rendering
    "iseam_bake_options_init": (None, [POINTER(BakeOptions)]),
    "iseam_bake_procedural": (_STATUS, [POINTER(MeshDesc), c_enum, c_char_p, POINTER(BakeOptions), POINTER(Image)]),
    "iseam_atlas_bake_procedural": (_STATUS, [AtlasRef, c_char_p, POINTER(BakeOptions), POINTER(Image)]),
    "iseam_pattern_eval": (_STATUS, [c_char_p, POINTER(BakeOptions), POINTER(c_double), POINTER(c_float)]),
    "iseam_bake_source_init": (None, [POINTER(BakeSource)]),
    "iseam_bake_from_source": (_STATUS, [POINTER(MeshDesc), c_enum, POINTER(BakeSource), POINTER(BakeOptions),
                                         POINTER(Image)]),
    "iseam_transfer": (_STATUS, [POINTER(MeshDesc), POINTER(Image), POINTER(MeshDesc), c_enum, StitchMapRef,
                                 POINTER(Image), POINTER(StitchOptions)]),
    "iseam_atlas_transfer": (_STATUS, [AtlasRef, POINTER(Image), AtlasRef, POINTER(Image), POINTER(StitchOptions)]),
    "iseam_mesh_vertex_colors": (POINTER(c_float), [MeshRef]),
    "iseam_render_options_init": (None, [POINTER(RenderOptions)]),
    "iseam_render": (_STATUS, [POINTER(MeshDesc), POINTER(Image), POINTER(RenderOptions), POINTER(Image)]),
    # runtime (OpenCL)
    "iseam_device_count": (_STATUS, [POINTER(c_size_t)]),
    "iseam_device_get_info": (_STATUS, [c_size_t, POINTER(DeviceInfo)]),
    "iseam_runtime_options_init": (None, [POINTER(RuntimeOptions)]),
    "iseam_runtime_create": (_STATUS, [POINTER(RuntimeOptions), POINTER(RuntimeRef)]),
    "iseam_runtime_create_from_cl": (_STATUS, [c_void_p, c_void_p, POINTER(RuntimeRef)]),
    "iseam_runtime_destroy": (None, [RuntimeRef]),
    "iseam_runtime_get_info": (_STATUS, [RuntimeRef, POINTER(RuntimeInfo)]),
    "iseam_runtime_upload": (_STATUS, [RuntimeRef, StitchMapRef, POINTER(DeviceMapRef)]),
    "iseam_device_map_destroy": (None, [DeviceMapRef]),
    "iseam_runtime_apply": (_STATUS, [RuntimeRef, DeviceMapRef, c_uint32, POINTER(Image), POINTER(StitchOptions)]),
    "iseam_runtime_apply_region": (_STATUS, [RuntimeRef, DeviceMapRef, c_uint32, POINTER(Image), POINTER(Rect),
                                             c_size_t, POINTER(StitchOptions)]),
    "iseam_runtime_apply_cl_buffer": (_STATUS, [RuntimeRef, DeviceMapRef, c_uint32, POINTER(ClImage),
                                                POINTER(StitchOptions)]),
    "iseam_runtime_apply_cl_buffer_region": (_STATUS, [RuntimeRef, DeviceMapRef, c_uint32, POINTER(ClImage),
                                                       POINTER(Rect), c_size_t, POINTER(StitchOptions)]),
    "iseam_runtime_apply_mip_chain": (_STATUS, [RuntimeRef, DeviceMapRef, POINTER(Image), c_uint32,
                                                POINTER(StitchOptions)]),
    "iseam_runtime_apply_mip_chain_cl_buffer": (_STATUS, [RuntimeRef, DeviceMapRef, POINTER(ClImage), c_uint32,
                                                          POINTER(StitchOptions)]),
    "iseam_runtime_finish": (_STATUS, [RuntimeRef]),
}

# A library built without the OpenCL runtime lacks these: they then raise
# NoDeviceError, as a machine without an OpenCL platform would.
OPTIONAL_FUNCTIONS = {name for name in FUNCTIONS if name.startswith(("iseam_device_", "iseam_runtime_"))}

# Structs with a struct_size field, by the init function that fills it: the
# binding compares the size C writes with ctypes.sizeof on every init, so a
# layout that drifted from the header fails loudly instead of corrupting memory.
SIZED_STRUCTS = {
    "iseam_mesh_desc_init": MeshDesc,
    "iseam_build_options_init": BuildOptions,
    "iseam_stitch_options_init": StitchOptions,
    "iseam_seam_error_options_init": SeamErrorOptions,
    "iseam_runtime_options_init": RuntimeOptions,
    "iseam_bake_options_init": BakeOptions,
    "iseam_bake_source_init": BakeSource,
    "iseam_render_options_init": RenderOptions,
}

# Every struct of the header by its C name (checked against iseam.h by the tests).
STRUCTS = {
    "iseam_mesh_desc": MeshDesc,
    "iseam_build_options": BuildOptions,
    "iseam_stitch_map_info": StitchMapInfo,
    "iseam_report": Report,
    "iseam_wave_view": WaveView,
    "iseam_image": Image,
    "iseam_stitch_options": StitchOptions,
    "iseam_rect": Rect,
    "iseam_seam_error_options": SeamErrorOptions,
    "iseam_seam_error_result": SeamErrorResult,
    "iseam_device_info": DeviceInfo,
    "iseam_runtime_options": RuntimeOptions,
    "iseam_runtime_info": RuntimeInfo,
    "iseam_cl_image": ClImage,
    "iseam_bake_options": BakeOptions,
    "iseam_bake_source": BakeSource,
    "iseam_render_options": RenderOptions,
}


def _check_status(status, func, args):
    # errcheck runs on the calling thread right after the call, so the
    # library's thread-local last error is still the one of this call.
    if status:
        raise error_for_status(status, last_error_text())
    return status


def last_error_text():
    raw = lib.iseam_last_error()
    return raw.decode("utf-8", "replace") if raw else ""


# ----------------------------------------------------------------- loading
def _library_names():
    if sys.platform == "win32":
        return ["iseam.dll"]
    if sys.platform == "darwin":
        return ["libiseam.dylib", "libiseam.0.dylib"]
    return ["libiseam.so", "libiseam.so.0"]


def _source_roots():
    """The repository root this package runs from, if it runs from a checkout
    (<repo>/bindings/python/iseam): pip installs bundle the library instead."""
    here = Path(__file__).resolve().parent
    roots = [here.parents[2]] if len(here.parents) >= 3 else []
    return [r for r in roots if (r / "include" / "iseam" / "iseam.h").is_file()]


def library_candidates():
    """Where load_library() looks, in order (the first that loads wins).

    1. $ISEAM_LIBRARY, alone when set: an explicit choice never falls back.
    2. The package's own folder (a wheel that bundles the library).
    3. The build tree of the source checkout: <repo>/build/lib.
    4. The system's search path (ldconfig, LD_LIBRARY_PATH, DYLD_*, PATH).
    """
    env = os.environ.get("ISEAM_LIBRARY")
    if env:
        return [env]
    names = _library_names()
    here = Path(__file__).resolve().parent
    out = [str(here / n) for n in names]
    for root in _source_roots():
        out += [str(root / "build" / "lib" / n) for n in names]
    found = ctypes.util.find_library("iseam")
    if found:
        out.append(found)
    out += names  # bare names: the dynamic loader's own search
    seen = set()
    return [c for c in out if not (c in seen or seen.add(c))]


class _LibraryWrapper:
    """The loaded library; loads itself on first use (import iseam never fails
    for a missing library, the first call says where it looked)."""

    def __init__(self):
        self._lock = threading.Lock()
        self._cdll = None
        self.path = None

    def load(self, path=None):
        with self._lock:
            if self._cdll is not None and path is None:
                return self
            candidates = [str(path)] if path is not None else library_candidates()
            tried = []
            for candidate in candidates:
                looks_like_path = os.sep in candidate or (os.altsep and os.altsep in candidate)
                if looks_like_path and not os.path.exists(candidate):
                    tried.append(f"{candidate} (no such file)")
                    continue
                try:
                    cdll = ctypes.CDLL(candidate)
                except OSError as e:
                    tried.append(f"{candidate} ({e})")
                    continue
                self._bind(cdll, candidate)
                return self
            raise LibraryError("cannot load the iseam library; tried:\n  " + "\n  ".join(tried) +
                               "\nbuild it (cmake --build build) or set ISEAM_LIBRARY to libiseam's path")

    def _bind(self, cdll, path):
        if not hasattr(cdll, "iseam_version_number"):
            raise LibraryError(f"{path} lacks iseam_version_number: it is not an iseam library")
        version = cdll.iseam_version_number
        version.restype, version.argtypes = c_uint, []
        loaded = version()
        if not _compatible(loaded):
            raise LibraryError(f"{path} is iseam {_version_text(loaded)}, but these bindings were written for "
                               f"{'.'.join(map(str, HEADER_VERSION))}: rebuild one or the other")
        missing = [name for name in FUNCTIONS if name not in OPTIONAL_FUNCTIONS and not hasattr(cdll, name)]
        if missing:
            raise LibraryError(f"{path} (iseam {_version_text(loaded)}) lacks {', '.join(missing)}: it does not "
                               f"match the header these bindings were written for")
        for name, (restype, argtypes) in FUNCTIONS.items():
            if not hasattr(cdll, name):
                self.__dict__[name] = _without_runtime(name, path)
                continue
            fn = getattr(cdll, name)
            fn.argtypes = argtypes
            if restype is _STATUS:
                fn.restype = c_status
                fn.errcheck = _check_status
            else:
                fn.restype = restype
            # Plain attributes from here on: no __getattr__ on the hot path.
            self.__dict__[name] = fn
        self._cdll = cdll
        self.path = path

    def __getattr__(self, name):
        if not name.startswith("iseam_"):
            raise AttributeError(name)
        self.load()
        try:
            return self.__dict__[name]
        except KeyError:
            raise AttributeError(f"the iseam bindings do not declare {name}") from None


def _without_runtime(name, path):
    def missing(*args):
        raise NoDeviceError(f"{path} was built without the OpenCL runtime ({name} is missing)")

    missing.__name__ = name
    return missing


def _compatible(loaded):
    major, minor = loaded // 10000, loaded // 100 % 100
    if major != HEADER_VERSION[0]:
        return False
    if major == 0:  # before 1.0 a minor release may change the ABI
        return minor == HEADER_VERSION[1]
    return loaded >= HEADER_VERSION_NUMBER


def _version_text(number):
    return f"{number // 10000}.{number // 100 % 100}.{number % 100}"


lib = _LibraryWrapper()


def load_library(path=None):
    """Loads the library now (from `path`, or the places library_candidates()
    lists) and returns its path. Later calls without a path keep the first."""
    return lib.load(path).path


# ------------------------------------------------------------- struct init
def init_struct(init_name):
    """A struct filled with the C defaults by `init_name` (e.g.
    "iseam_build_options_init"), its size checked against the header's."""
    struct_type = SIZED_STRUCTS[init_name]
    s = struct_type()
    getattr(lib, init_name)(ctypes.byref(s))
    if s.struct_size != ctypes.sizeof(struct_type):
        raise LibraryError(f"{init_name} reports struct_size {s.struct_size} but the binding's "
                           f"{struct_type.__name__} has {ctypes.sizeof(struct_type)} bytes: "
                           f"the header and ffi.py disagree")
    return s


# ------------------------------------------------------------------ handles
def _is_shutting_down(_finalizing=sys.is_finalizing):
    return _finalizing()


class Resource:
    """Owns one C pointer and frees it with `destroy` when the last Python
    reference goes: the handle's, or that of a numpy view or borrowed object
    made from it. Keeps `owner` (another Resource) alive for borrowed memory."""

    __slots__ = ("ptr", "destroy", "owner", "__weakref__")

    def __init__(self, ptr, destroy=None, owner=None):
        self.ptr = ptr
        self.destroy = destroy
        self.owner = owner

    def free(self):
        ptr, self.ptr = self.ptr, None
        if ptr and self.destroy is not None:
            self.destroy(ptr)

    def __del__(self, _is_shutting_down=_is_shutting_down):
        # Quiet and safe at interpreter exit: the OS takes the memory back then,
        # and half-torn-down modules must not be called into.
        try:
            if not _is_shutting_down():
                self.free()
        except Exception:
            pass


class ObjectRef:
    """Base of every handle (llvmlite's ObjectRef): passes as its C pointer
    through `_as_parameter_`, closes with close() or a `with` block.

    close() gives the handle up at once. Memory that numpy arrays or borrowed
    objects taken from it still reference stays valid and is freed with the
    last of them, so closing never leaves a dangling view."""

    _destroy = None  # name of the C function that frees the handle; None when borrowed

    def __init__(self, ptr, owner=None):
        destroy = getattr(lib, self._destroy) if self._destroy else None
        self._resource = Resource(ptr, destroy, owner)

    @property
    def _ptr(self):
        """The C pointer; ValueError once closed (as for a closed file). The
        modules pass this rather than self: ctypes would wrap the ValueError
        raised by _as_parameter_ in an ArgumentError."""
        res = self._resource
        if res is None:
            raise ValueError(f"{type(self).__name__} is closed")
        return res.ptr

    _as_parameter_ = _ptr

    @property
    def closed(self):
        return self._resource is None

    def close(self):
        """Releases the handle (idempotent); later use raises ValueError."""
        self._resource = None

    def __enter__(self):
        if self._resource is None:
            raise ValueError(f"{type(self).__name__} is closed")
        return self

    def __exit__(self, exc_type, exc, tb):
        self.close()

    def _keep(self):
        """The Resource a view of this handle's memory must keep alive."""
        res = self._resource
        if res is None:
            raise ValueError(f"{type(self).__name__} is closed")
        return res


def borrowed_array(address, dtype, shape, keep, writable=False):
    """A numpy array over `prod(shape)` items of C memory at `address` that
    keeps `keep` (a Resource) alive as long as it lives. No copy."""
    import numpy as np

    dtype = np.dtype(dtype)
    count = 1
    for n in shape:
        count *= int(n)
    if count == 0 or not address:
        a = np.empty(shape, dtype)
    else:
        buf = (ctypes.c_char * (count * dtype.itemsize)).from_address(address)
        buf._iseam_keep = keep
        a = np.frombuffer(buf, dtype).reshape(shape)
    a.flags.writeable = writable and count != 0
    return a


def address_of(pointer):
    """Integer address held by a ctypes pointer (0 for NULL)."""
    return ctypes.cast(pointer, c_void_p).value or 0


def as_uint(value, name, bits=32):
    """value as an int for a uintN_t parameter: TypeError for non-integers,
    ValueError out of range (ctypes would wrap -1 to 2**N - 1 silently)."""
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise TypeError(f"{name} must be an int, not {type(value).__name__}")
    value = value.__index__()
    if not 0 <= value < 1 << bits:
        raise ValueError(f"{name} {value} is out of range [0, 2**{bits})")
    return value


def fsencode(path):
    """A path-like as the bytes a C `const char* path` expects."""
    return os.fsencode(os.fspath(path))


__all__ = ["lib", "load_library", "library_candidates", "Error", "LibraryError", "HEADER_VERSION"]
