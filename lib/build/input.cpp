// Stage 1 (DESIGN §4.1): meshes from arrays, their checks and connectivity.
#include "build/input.hpp"

#include "error.hpp"

#include <algorithm>
#include <cmath>

namespace iseam {

void Mesh::set_facet_sizes(vector<uint32_t> sizes) {
    facet_sizes = std::move(sizes);
    facet_offsets.assign(facet_sizes.size() + 1, 0);
    for (size_t f = 0; f < facet_sizes.size(); ++f) facet_offsets[f + 1] = facet_offsets[f] + facet_sizes[f];
}

namespace {

// The header's size limits (ISEAM_MAX_FACETS ...), checked before any array
// of that size is read or allocated.
void check_mesh_counts(uint64_t facets, uint64_t vertices, uint64_t corners, const char* what) {
    ISEAM_CHECK(facets <= ISEAM_MAX_FACETS, ISEAM_STATUS_LIMIT_EXCEEDED, "%s has %llu facets, at most %u are accepted",
                what, (unsigned long long)facets, ISEAM_MAX_FACETS);
    ISEAM_CHECK(vertices <= ISEAM_MAX_VERTICES, ISEAM_STATUS_LIMIT_EXCEEDED,
                "%s has %llu vertices, at most %u are accepted", what, (unsigned long long)vertices,
                ISEAM_MAX_VERTICES);
    ISEAM_CHECK(corners <= ISEAM_MAX_CORNERS, ISEAM_STATUS_LIMIT_EXCEEDED, "%s has %llu corners, at most %u are accepted",
                what, (unsigned long long)corners, ISEAM_MAX_CORNERS);
}

void check_facet_size(uint64_t f, uint64_t corners) {
    ISEAM_CHECK(corners >= 3, ISEAM_STATUS_INVALID_MESH, "facet %llu has %llu corners (at least 3 are needed)",
                (unsigned long long)f, (unsigned long long)corners);
    // Several stages visit a facet's corners once per texel or per corner.
    ISEAM_CHECK(corners <= ISEAM_MAX_FACET_CORNERS, ISEAM_STATUS_LIMIT_EXCEEDED,
                "facet %llu has %llu corners; at most %u are accepted (split the polygon)", (unsigned long long)f,
                (unsigned long long)corners, ISEAM_MAX_FACET_CORNERS);
}

}  // namespace

Mesh mesh_from_desc(const iseam_mesh_desc& d) {
    const auto bad = ISEAM_STATUS_INVALID_MESH;
    ISEAM_CHECK(d.facet_count > 0, bad, "mesh has no facets");
    ISEAM_CHECK(d.vertex_count > 0 && d.positions, bad, "mesh has no vertices (positions NULL or vertex_count 0)");
    ISEAM_CHECK(d.corners, bad, "mesh corners array is NULL");
    check_mesh_counts(d.facet_count, d.vertex_count, 0, "the mesh");
    Mesh m;
    vector<uint32_t> sizes(d.facet_count, 3);
    uint64_t total = 3 * uint64_t(d.facet_count);
    if (d.facet_sizes) {
        total = 0;
        for (size_t f = 0; f < d.facet_count; ++f) {
            check_facet_size(f, d.facet_sizes[f]);
            sizes[f] = d.facet_sizes[f];
            total += sizes[f];
        }
    }
    check_mesh_counts(d.facet_count, d.vertex_count, total, "the mesh");
    m.set_facet_sizes(std::move(sizes));
    m.positions.assign(d.positions, d.positions + 3 * d.vertex_count);
    m.corners.assign(d.corners, d.corners + m.facet_offsets.back());
    if (d.uvs) m.uvs.assign(d.uvs, d.uvs + 2 * m.corners.size());
    validate_mesh(m);
    return m;
}

void validate_mesh(const Mesh& m) {
    const auto bad = ISEAM_STATUS_INVALID_MESH;
    ISEAM_CHECK(m.facet_count() > 0, bad, "mesh has no facets");
    check_mesh_counts(m.facet_count(), m.vertex_count(), m.corner_count(), "the mesh");
    for (size_t v = 0; v < m.vertex_count(); ++v)
        for (int a = 0; a < 3; ++a)
            ISEAM_CHECK(std::isfinite(m.positions[3 * v + a]), bad, "vertex %zu has a non-finite position (%g, %g, %g)",
                        v, m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
    for (size_t f = 0; f < m.facet_count(); ++f) {
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        check_facet_size(f, e - b);
        for (uint32_t c = b; c < e; ++c) {
            ISEAM_CHECK(m.corners[c] < m.vertex_count(), bad, "facet %zu corner %u: vertex index %u out of range (%zu vertices)",
                        f, c - b, m.corners[c], m.vertex_count());
            for (uint32_t c2 = b; c2 < c; ++c2)
                ISEAM_CHECK(m.corners[c2] != m.corners[c], bad, "facet %zu uses vertex %u twice", f, m.corners[c]);
            if (m.has_uvs())
                ISEAM_CHECK(std::isfinite(m.uvs[2 * c]) && std::isfinite(m.uvs[2 * c + 1]), bad,
                            "facet %zu corner %u (vertex %u) has a non-finite UV (%g, %g)", f, c - b, m.corners[c],
                            m.uvs[2 * c], m.uvs[2 * c + 1]);
        }
    }
}

Connectivity build_connectivity(const Mesh& m) {
    const auto bad = ISEAM_STATUS_INVALID_MESH;
    const size_t nc = m.corner_count();
    Connectivity k;
    k.corner_facet.resize(nc);
    k.next.resize(nc);
    k.prev.resize(nc);
    k.opposite.assign(nc, -1);
    for (size_t f = 0; f < m.facet_count(); ++f) {
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1];
        for (uint32_t c = b; c < e; ++c) {
            k.corner_facet[c] = uint32_t(f);
            k.next[c] = c + 1 < e ? c + 1 : b;
            k.prev[c] = c > b ? c - 1 : e - 1;
        }
    }
    // Half-edges keyed by (min vertex, max vertex): sorting gives a deterministic
    // pairing and finds every edge used more than twice.
    struct Key {
        uint32_t lo, hi, corner;
        bool operator<(const Key& o) const { return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : corner < o.corner; }
    };
    vector<Key> keys(nc);
    for (uint32_t c = 0; c < nc; ++c) {
        uint32_t a = m.corners[c], b = m.corners[k.next[c]];
        keys[c] = {std::min(a, b), std::max(a, b), c};
    }
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < nc;) {
        size_t j = i;
        while (j < nc && keys[j].lo == keys[i].lo && keys[j].hi == keys[i].hi) ++j;
        const uint32_t c0 = keys[i].corner;
        ISEAM_CHECK(j - i <= 2, bad, "non-manifold edge (%u, %u): used by %zu facets (facets %u, %u, %u...)",
                    keys[i].lo, keys[i].hi, j - i, k.corner_facet[c0], k.corner_facet[keys[i + 1].corner],
                    k.corner_facet[keys[i + 2].corner]);
        if (j - i == 2) {
            const uint32_t c1 = keys[i + 1].corner;
            ISEAM_CHECK(m.corners[c0] != m.corners[c1], bad,
                        "edge (%u, %u): facets %u and %u run it the same way (inconsistent orientation or "
                        "non-manifold)",
                        keys[i].lo, keys[i].hi, k.corner_facet[c0], k.corner_facet[c1]);
            k.opposite[c0] = int32_t(c1);
            k.opposite[c1] = int32_t(c0);
            ++k.interior_edges;
        } else {
            ++k.boundary_edges;
        }
        i = j;
    }
    // Non-manifold vertices: the corners at a vertex must form a single fan.
    // Walk each fan (through opposite/prev) and count fans per vertex.
    vector<uint8_t> seen(nc, 0);
    vector<uint32_t> fans(m.vertex_count(), 0);
    for (uint32_t c = 0; c < nc; ++c) {
        if (seen[c]) continue;
        const uint32_t v = m.corners[c];
        // Rotate backwards to the fan's start (a boundary) or around once.
        uint32_t start = c;
        for (;;) {
            int32_t o = k.opposite[k.prev[start]];  // half-edge into v, its opposite leaves v
            if (o < 0 || uint32_t(o) == c) break;
            start = uint32_t(o);
        }
        uint32_t cur = start;
        for (;;) {
            seen[cur] = 1;
            int32_t o = k.opposite[cur];  // half-edge leaving v at cur; the neighbour's next corner is at v
            if (o < 0) break;
            uint32_t nxt = k.next[uint32_t(o)];
            if (nxt == start || seen[nxt]) break;
            cur = nxt;
        }
        ISEAM_CHECK(++fans[v] == 1, bad, "non-manifold vertex %u: its facets form more than one fan (facet %u)", v,
                    k.corner_facet[c]);
    }
    return k;
}

bool split_into_quads(Mesh& m) {
    const size_t nf = m.facet_count(), nv = m.vertex_count();
    bool all_quads = true;
    for (size_t f = 0; f < nf && all_quads; ++f) all_quads = m.facet_size(f) == 4;
    if (all_quads) return false;
    const size_t nc = m.corner_count();
    // One quad per corner, a vertex per facet centroid and per edge midpoint.
    check_mesh_counts(nc, uint64_t(nv) + nc + nf, 4 * uint64_t(nc), "the mesh split into quads");
    // Midpoints by edge (smaller vertex, larger vertex), numbered in order of first use.
    vector<std::pair<uint64_t, uint32_t>> edges(nc);  // (edge key, corner)
    for (size_t f = 0; f < nf; ++f)
        for (uint32_t c = m.facet_offsets[f]; c < m.facet_offsets[f + 1]; ++c) {
            const uint32_t a = m.corners[c], b = m.corners[c + 1 < m.facet_offsets[f + 1] ? c + 1 : m.facet_offsets[f]];
            edges[c] = {(uint64_t(std::min(a, b)) << 32) | std::max(a, b), c};
        }
    std::sort(edges.begin(), edges.end());
    vector<uint32_t> midpoint(nc);  // per corner: the midpoint of the edge it starts
    {
        vector<uint32_t> first_use;  // per distinct edge, its smallest corner
        vector<uint32_t> edge_of(nc);
        for (size_t k = 0; k < nc; ++k) {
            if (k == 0 || edges[k].first != edges[k - 1].first) first_use.push_back(edges[k].second);
            edge_of[edges[k].second] = uint32_t(first_use.size() - 1);
        }
        vector<uint32_t> order(first_use.size());
        for (uint32_t e = 0; e < order.size(); ++e) order[e] = e;
        std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return first_use[x] < first_use[y]; });
        vector<uint32_t> number(order.size());
        for (uint32_t k = 0; k < order.size(); ++k) number[order[k]] = uint32_t(nv + k);
        for (size_t c = 0; c < nc; ++c) midpoint[c] = number[edge_of[c]];
    }
    const size_t edge_count = midpoint.empty() ? 0 : *std::max_element(midpoint.begin(), midpoint.end()) + 1 - nv;
    Mesh q;
    q.positions = m.positions;
    q.positions.resize(3 * (nv + edge_count + nf));
    const bool colours = !m.colors.empty();
    if (colours) q.colors = m.colors, q.colors.resize(3 * (nv + edge_count + nf));
    vector<uint8_t> done(edge_count, 0);
    q.corners.reserve(4 * nc);
    vector<uint32_t> sizes;
    sizes.reserve(nc);
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t b = m.facet_offsets[f], e = m.facet_offsets[f + 1], n = e - b;
        const uint32_t centre = uint32_t(nv + edge_count + f);
        for (uint32_t c = b; c < e; ++c) {
            const uint32_t a = m.corners[c], z = m.corners[c + 1 < e ? c + 1 : b];
            for (int d = 0; d < 3; ++d) q.positions[3 * centre + d] += m.positions[3 * a + d] / n;
            if (colours)
                for (int d = 0; d < 3; ++d) q.colors[3 * centre + d] += m.colors[3 * a + d] / float(n);
            const uint32_t mid = midpoint[c];
            if (!done[mid - nv]) {
                done[mid - nv] = 1;
                for (int d = 0; d < 3; ++d) q.positions[3 * mid + d] = (m.positions[3 * a + d] + m.positions[3 * z + d]) / 2;
                if (colours)
                    for (int d = 0; d < 3; ++d) q.colors[3 * mid + d] = (m.colors[3 * a + d] + m.colors[3 * z + d]) / 2;
            }
        }
        // Corner k's quad: the corner, the midpoint of the edge it starts, the
        // centroid, the midpoint of the edge it ends (the facet's orientation).
        for (uint32_t c = b; c < e; ++c) {
            const uint32_t before = c > b ? c - 1 : e - 1;
            q.corners.insert(q.corners.end(), {m.corners[c], midpoint[c], centre, midpoint[before]});
            sizes.push_back(4);
        }
    }
    q.set_facet_sizes(std::move(sizes));
    m = std::move(q);
    return true;
}

void assign_quad_uvs(Mesh& m) {
    static const double unit[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    m.uvs.resize(2 * m.corner_count());
    for (size_t f = 0; f < m.facet_count(); ++f) {
        ISEAM_CHECK(m.facet_size(f) == 4, ISEAM_STATUS_INVALID_MESH,
                    "mesh has no UVs and facet %zu has %u corners: only a pure quad mesh is accepted without UVs "
                    "(each quad one grid cell)",
                    f, m.facet_size(f));
        std::copy(unit, unit + 8, m.uvs.begin() + 2 * m.facet_offsets[f]);
    }
}

}  // namespace iseam
