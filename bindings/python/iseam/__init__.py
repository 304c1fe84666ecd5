"""iseam — invisible texture seams (Ray, Nivoliers, Lefebvre, Lévy, EGSR 2010).

A thin ctypes binding over the C library (include/iseam/iseam.h), numpy in
and out:

    import iseam
    atlas = iseam.build("mesh.obj", filter="bicubic", scale=8)
    image = paint(atlas.height, atlas.width)          # H x W x C numpy array
    atlas.stitch_map.apply(image, out=image)           # seamless, in place
    print(iseam.seam_error(atlas, image).max_error)    # 0.0
    atlas.stitch_map.save("atlas.ism"); atlas.write_obj("atlas.obj")
    image = iseam.bake_procedural(atlas, "noise")      # or bake_from_source(); render() to look

The library is found through $ISEAM_LIBRARY, then this package's folder, then
the source tree's build/lib, then the system (see iseam.ffi.library_candidates).
"""

from .atlas import Atlas, build, default_build_options
from .bake import bake_from_source, bake_procedural, render, transfer
from .errors import (CancelledError, DeviceError, Error, InternalError, InvalidArgumentError, InvalidMeshError,
                     InvalidStitchMapError, IoError, LibraryError, LimitExceededError, NoDeviceError,
                     NotGridPreservingError, OutOfMemoryError, SizeMismatchError, Status, UnsupportedError)
from .ffi import HEADER_VERSION, library_candidates, load_library
from .filters import Filter, filter_name
from .images import Format, format_size, read_image, sample, write_image, write_mip_chain
from .mesh import Mesh, MeshArrays, read_mesh
from .metric import SeamError, seam_error
from .runtime import Device, DeviceMap, DeviceType, Runtime, RuntimeInformation, devices
from .stitch import StitchMap, StitchMapInfoResult as StitchMapInfo, Wave, downsample, mip_level_count

__version__ = ".".join(map(str, HEADER_VERSION))


def version():
    """Version string of the loaded library ("0.1.0")."""
    from .ffi import lib

    return lib.iseam_version_string().decode()


def version_number():
    """iseam_version_number() of the loaded library (MAJOR*10000 + MINOR*100 + PATCH)."""
    from .ffi import lib

    return lib.iseam_version_number()


def last_error():
    """iseam_last_error(): message of the last failed call on this thread."""
    from .ffi import last_error_text

    return last_error_text()


def status_name(status):
    """iseam_status_name(): "ISEAM_STATUS_INVALID_MESH" for Status.INVALID_MESH."""
    from .ffi import lib

    return lib.iseam_status_name(int(status)).decode()


__all__ = [
    "Atlas", "build", "default_build_options", "transfer",
    "Error", "LibraryError", "Status", "InvalidArgumentError", "IoError", "InvalidMeshError", "NotGridPreservingError",
    "LimitExceededError", "InvalidStitchMapError", "SizeMismatchError", "CancelledError", "OutOfMemoryError",
    "NoDeviceError", "DeviceError", "InternalError",
    "HEADER_VERSION", "library_candidates", "load_library", "version", "version_number", "last_error",
    "status_name",
    "Filter", "filter_name", "Format", "format_size", "read_image", "write_image", "write_mip_chain", "sample",
    "downsample",
    "mip_level_count",
    "Mesh", "MeshArrays", "read_mesh", "SeamError", "seam_error", "StitchMap", "StitchMapInfo", "Wave",
    "Device", "DeviceMap", "DeviceType", "Runtime", "RuntimeInformation", "devices",
]
