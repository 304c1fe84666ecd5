// Mesh files: OBJ (own reader), PLY (ply_io), OFF and OM through OpenMesh,
// glTF (gltf_io), by extension. OpenMesh is included only by mesh_io.cpp.
#pragma once

#include "types.hpp"

#include "memory.hpp"

namespace iseam::io {

// OBJ (own reader, so errors name the line; .obj.gz through zlib), PLY (own
// reader, io/ply_io.hpp), OFF, OM (OpenMesh, with vertex and face counts
// checked against the file's header, since OpenMesh silently duplicates
// vertices at non-manifold edges).
// Throws ISEAM_STATUS_IO_ERROR (missing, unreadable) or ISEAM_STATUS_INVALID_MESH
// ("file:line: what"). A file with faces but no UVs gives mesh.uvs empty.
// .gltf and .glb go to read_gltf (io/gltf_io.hpp).
Mesh read_mesh(const string& path);

// OBJ with positions, one vt per corner and f v/vt; every number the
// shortest decimal that reads back as the same double.
// Written to path + a temporary suffix and renamed; nothing is left on failure.
void write_obj(const string& path, const Mesh& mesh);

}  // namespace iseam::io
