// PLY with per-corner UVs: a `texcoord` list on each face (u0 v0 u1 v1 ...,
// MeshLab's and texture tools' convention). OpenMesh does not read it (and
// misreads the faces after it), so these files have their own reader; other
// PLY files go through OpenMesh (mesh_io.cpp).
#pragma once

#include "types.hpp"

#include <string>

namespace iseam::io {

// Does the PLY header declare a `texcoord` list property on its faces?
bool ply_has_corner_texcoords(const std::string& path);

// Reads ascii, binary_little_endian or binary_big_endian PLY: vertex x, y, z
// and face vertex_indices (or vertex_index) with texcoord (2 values per
// corner); other elements and properties are skipped. Errors name the file
// and the element (vertex / face index).
Mesh read_ply_corner_uvs(const std::string& path);

}  // namespace iseam::io
