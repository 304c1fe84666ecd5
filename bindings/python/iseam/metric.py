"""The seam metric of DESIGN.md §8 (iseam.h "seam metric")."""

import ctypes
from dataclasses import dataclass

from .atlas import Atlas
from .ffi import SeamErrorResult, as_uint, init_struct, lib
from .filters import Filter, as_filter
from .images import image_view
from .mesh import mesh_desc_of


@dataclass(frozen=True)
class SeamError:
    seam_edges: int    # interior edges whose two sides have different UVs
    samples: int       # samples compared
    max_error: float   # largest |difference|, in the image's normalised units (uint8: 1/255 a step)
    rms_error: float


def seam_error(mesh, image, filter=None, *, samples_per_edge=None, seed=None):
    """Compares the filtered texture on the two sides of every seam edge.

    mesh: an iseam.Atlas (its final UVs; filter defaults to the atlas's), an
    iseam.Mesh, or (positions, facets, uvs) arrays with hardware-convention UVs
    into image. image: H x W x C or H x W (see iseam.images). Options left as
    None take the C defaults of iseam_seam_error_options_init()."""
    if filter is None:
        filter = mesh.filter if isinstance(mesh, Atlas) else Filter.BILINEAR
    desc, keep = mesh_desc_of(mesh)
    view = image_view(image, "image")
    options = init_struct("iseam_seam_error_options_init")
    if samples_per_edge is not None:
        options.samples_per_edge = as_uint(samples_per_edge, "samples_per_edge")
    if seed is not None:
        options.seed = as_uint(seed, "seed", bits=64)
    out = SeamErrorResult()
    lib.iseam_seam_error(ctypes.byref(desc), ctypes.byref(view), as_filter(filter), ctypes.byref(options),
                         ctypes.byref(out))
    return SeamError(out.seam_edges, out.samples, out.max_error, out.rms_error)
