// glTF 2.0 meshes (TinyGLTF, Debian's libtinygltf): what engines and DCC tools
// exchange. Kept in lib/io/ with the other file formats.
#pragma once

#include "iseam/iseam.h"
#include "types.hpp"

#include "memory.hpp"

namespace iseam::io {

// Reads every triangle primitive of every mesh of a .gltf or .glb file (node
// transforms are not applied). TEXCOORD_0 is the GPP (v flipped: glTF's
// origin is the image's top left). glTF vertices are split wherever an
// attribute changes, UV seams included; vertices at bit-identical positions
// are welded back into one, which recovers the surface's connectivity. No
// TEXCOORD_0 anywhere: uvs empty (a build then splits the triangles into
// quads). Throws ISEAM_STATUS_IO_ERROR or INVALID_MESH naming the file, mesh
// and primitive.
Mesh read_gltf(const string& path);

// Writes mesh (per-corner UVs required) as glTF 2.0: .glb (one binary file)
// or .gltf (JSON, buffers embedded as data URIs). Polygons become triangle
// fans; corners sharing a vertex and a UV share a glTF vertex. texture_path:
// empty, or a PNG or JPEG file embedded unchanged as the base colour texture,
// its sampler set for `filter` (nearest: NEAREST, the others LINEAR; the
// B-spline filters need the shaders of examples/glsl, which the sampler's
// extras say). Written to a temporary file and renamed: nothing is left on
// failure.
void write_gltf(const string& path, const Mesh& mesh, iseam_filter filter, const string& texture_path);

}  // namespace iseam::io
