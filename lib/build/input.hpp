// Stage 1 (DESIGN §4.1): the mesh from arrays, checked, and its half-edge
// connectivity. Every rejection names the facet, corner, vertex or edge.
#pragma once

#include "types.hpp"

namespace iseam {

// Copies the arrays of desc into a Mesh (uvs empty when desc.uvs is NULL) and
// checks shapes and values: facet sizes >= 3, vertex indices in range, no
// repeated vertex in a facet, finite positions and UVs.
Mesh mesh_from_desc(const iseam_mesh_desc& desc);
void validate_mesh(const Mesh& mesh);

// Half-edge c runs from vertex corners[c] to vertex corners[next[c]] inside
// facet corner_facet[c]; opposite[c] is the half-edge of the neighbouring facet
// on the same edge (running the other way), or -1 on the boundary.
struct Connectivity {
    vector<uint32_t> corner_facet;  // #corners
    vector<uint32_t> next;          // #corners
    vector<uint32_t> prev;          // #corners
    vector<int32_t> opposite;       // #corners
    size_t interior_edges = 0;
    size_t boundary_edges = 0;
};

// Rejects non-manifold edges (three or more facets, or two facets that run the
// edge the same way: inconsistent orientation) and non-manifold vertices (a
// vertex whose facets form more than one fan).
Connectivity build_connectivity(const Mesh& mesh);

// A mesh without UVs whose facets are not all quads (quad-dominant remesher
// output: quads with some triangles and pentagons) becomes a quad mesh by one
// linear split: each n-gon becomes n quads through its centroid and its edge
// midpoints, a midpoint shared by the facets on its edge. Vertices: the
// input's, then the midpoints in order of first use (facets, then corners, in
// order), then the centroids in facet order; positions (and colours) are the
// averages. Returns false, leaving the mesh as it is, for a pure quad mesh.
bool split_into_quads(Mesh& mesh);

// Each quad becomes the unit grid cell (0,0),(1,0),(1,1),(0,1) in its own frame:
// a valid GPP (DESIGN §4.1). Rejects any non-quad facet, naming it.
void assign_quad_uvs(Mesh& mesh);

}  // namespace iseam
