// PLY, read by our own reader (OpenMesh's crashes on malformed headers, and
// misreads the faces after a texcoord list): ascii, binary_little_endian or
// binary_big_endian; vertex x, y, z and optional UVs (u v, s t, texture_u
// texture_v or texture_s texture_t), face vertex_indices (or vertex_index)
// and optional per-corner UVs as a face `texcoord` list (u0 v0 u1 v1 ...,
// MeshLab's and texture tools' convention), which win over vertex UVs.
// Other elements and properties are skipped. Errors name the file and the
// element (vertex / face index).
#pragma once

#include "types.hpp"

#include "memory.hpp"

namespace iseam::io {

Mesh read_ply(const string& path);

}  // namespace iseam::io
