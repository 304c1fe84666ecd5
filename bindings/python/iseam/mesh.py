"""Meshes: iseam_mesh_desc from numpy arrays, and meshes read from files.

Shapes (iseam.h "meshes"):
  positions   #V by 3 floats
  facets      #F by k integer vertex indices (k = 3: triangles; any k >= 3 for
              facets of one size), or a list of #F polygons of any sizes;
              counter-clockwise seen from outside
  uvs         #corners by 2 floats, per corner in facet order (GPP coordinates,
              grid unit 1), or None: each quad one grid cell (a mesh that is not
              all quads is split into quads by the build)
"""

import ctypes

import numpy as np

from .ffi import MeshRef, ObjectRef, address_of, borrowed_array, fsencode, init_struct, lib

_U32 = ctypes.POINTER(ctypes.c_uint32)
_F64 = ctypes.POINTER(ctypes.c_double)


def _float_array(value, name, columns):
    a = np.asarray(value)
    if a.dtype.kind not in "fiu":
        raise TypeError(f"{name} must hold real numbers, not {a.dtype}")
    if a.ndim != 2 or a.shape[1] != columns:
        raise ValueError(f"{name} must be an N x {columns} array, got shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def _index_array(value, name):
    a = np.asarray(value)
    if a.size and a.dtype.kind not in "iu":
        raise TypeError(f"{name} must hold integer vertex indices, not {a.dtype}")
    if a.size:
        lo, hi = int(a.min()), int(a.max())
        if lo < 0:
            raise ValueError(f"{name}: negative vertex index {lo} at facet entry {int(np.argmin(a.ravel()))}")
        if hi > 0xFFFFFFFF:
            raise ValueError(f"{name}: vertex index {hi} does not fit in 32 bits")
    return np.ascontiguousarray(a, dtype=np.uint32)


def _facet_arrays(facets):
    """(facet_sizes or None for triangles, corners) as uint32 arrays."""
    if isinstance(facets, np.ndarray) or (len(facets) and len({len(f) for f in facets}) == 1):
        a = np.asarray(facets)
        if a.ndim != 2:
            raise ValueError(f"facets must be an #F x k array or a list of polygons, got shape {a.shape}")
        corners = _index_array(a, "facets").reshape(-1)
        k = a.shape[1]
        sizes = None if k == 3 else np.full(a.shape[0], k, np.uint32)
        return sizes, corners, a.shape[0]
    polygons = [np.asarray(f).reshape(-1) for f in facets]
    sizes = np.array([len(p) for p in polygons], np.uint32)
    corners = _index_array(np.concatenate(polygons) if polygons else np.zeros(0, np.int64), "facets")
    return sizes, corners, len(polygons)


def desc_from_arrays(positions, facets, uvs=None):
    """(iseam_mesh_desc, arrays it borrows): keep the second alive during the call."""
    pos = _float_array(positions, "positions", 3)
    sizes, corners, facet_count = _facet_arrays(facets)
    uv = None
    if uvs is not None:
        uv = np.asarray(uvs)
        if uv.ndim == 3 and uv.shape[0] == facet_count and uv.shape[2] == 2:  # #F x k x 2
            uv = uv.reshape(-1, 2)
        uv = _float_array(uv, "uvs", 2)
        if uv.shape[0] != corners.shape[0]:
            raise ValueError(f"uvs has {uv.shape[0]} rows but the facets have {corners.shape[0]} corners "
                             f"(uvs are per corner, in facet order)")
    desc = init_struct("iseam_mesh_desc_init")
    desc.positions = pos.ctypes.data_as(_F64)
    desc.vertex_count = pos.shape[0]
    desc.facet_sizes = sizes.ctypes.data_as(_U32) if sizes is not None else None
    desc.corners = corners.ctypes.data_as(_U32)
    desc.facet_count = facet_count
    desc.uvs = uv.ctypes.data_as(_F64) if uv is not None else None
    return desc, (pos, sizes, corners, uv)


class MeshArrays:
    """The arrays of an iseam_mesh_desc owned by the library, as read-only
    numpy views that keep their owner alive."""

    def __init__(self, desc, keep):
        self._desc = desc
        self._res = keep

    def _keep(self):
        return self._res

    @property
    def vertex_count(self):
        return self._desc.vertex_count

    @property
    def facet_count(self):
        return self._desc.facet_count

    @property
    def positions(self):
        """#V x 3 float64."""
        d = self._desc
        return borrowed_array(address_of(d.positions), np.float64, (d.vertex_count, 3), self._keep())

    @property
    def facet_sizes(self):
        """#F uint32 corner counts."""
        d = self._desc
        if not d.facet_sizes:
            return np.full(d.facet_count, 3, np.uint32)
        return borrowed_array(address_of(d.facet_sizes), np.uint32, (d.facet_count,), self._keep())

    @property
    def corner_count(self):
        return int(self.facet_sizes.sum(dtype=np.uint64))

    @property
    def corners(self):
        """Vertex index of each corner, facets one after another (uint32)."""
        return borrowed_array(address_of(self._desc.corners), np.uint32, (self.corner_count,), self._keep())

    @property
    def facets(self):
        """#F x k uint32 when all facets have k corners, else a list of arrays."""
        sizes = self.facet_sizes
        corners = self.corners
        if sizes.size and np.all(sizes == sizes[0]):
            return corners.reshape(-1, int(sizes[0]))
        return np.split(corners, np.cumsum(sizes, dtype=np.int64)[:-1])

    @property
    def uvs(self):
        """#corners x 2 float64, or None when the mesh has no UVs."""
        d = self._desc
        if not d.uvs:
            return None
        return borrowed_array(address_of(d.uvs), np.float64, (self.corner_count, 2), self._keep())


class Mesh(ObjectRef, MeshArrays):
    """A mesh read from a file (iseam_mesh), see read_mesh()."""

    _destroy = "iseam_mesh_destroy"

    def __init__(self, ptr):
        ObjectRef.__init__(self, ptr)
        desc = init_struct("iseam_mesh_desc_init")
        lib.iseam_mesh_get_desc(self._ptr, ctypes.byref(desc))
        self._desc = desc

    def __repr__(self):
        if self.closed:
            return "<iseam.Mesh closed>"
        return f"<iseam.Mesh {self.vertex_count} vertices, {self.facet_count} facets{'' if self.uvs is not None else ', no UVs'}>"


def read_mesh(path):
    """Reads OBJ (per-corner vt; .obj.gz too), PLY, OFF or OM, by extension."""
    ptr = MeshRef()
    lib.iseam_mesh_read(fsencode(path), ctypes.byref(ptr))
    return Mesh(ptr)


def mesh_desc_of(mesh):
    """(iseam_mesh_desc, what to keep alive) for a Mesh, the mesh of an Atlas
    (anything with _iseam_mesh(): this module does not import atlas.py, which
    imports it), MeshArrays, a (positions, facets[, uvs]) tuple or a dict with
    those keys."""
    source = getattr(mesh, "_iseam_mesh", None)
    if source is not None:
        mesh = source()
    if isinstance(mesh, MeshArrays):
        return mesh._desc, mesh._keep()
    if isinstance(mesh, dict):
        unknown = set(mesh) - {"positions", "facets", "uvs"}
        if unknown:
            raise TypeError(f"unknown mesh keys {sorted(unknown)} (expected positions, facets, uvs)")
        return desc_from_arrays(mesh["positions"], mesh["facets"], mesh.get("uvs"))
    if isinstance(mesh, (tuple, list)) and len(mesh) in (2, 3):
        return desc_from_arrays(*mesh)
    raise TypeError(f"expected an iseam.Mesh, an iseam.Atlas or (positions, facets, uvs) arrays, "
                    f"not {type(mesh).__name__}")
