// Firewall segmentation (DESIGN §4.6).
//
// M. Eck, T. DeRose, T. Duchamp, H. Hoppe, M. Lounsbery, W. Stuetzle,
// "Multiresolution Analysis of Arbitrary Meshes", SIGGRAPH 1995, §3.2: a
// partition of the surface into Voronoi-like tiles grown from seeds on the dual
// graph, with seeds added until every tile is a disk. Differences from the
// paper: seeds come from farthest-point sampling and a few Lloyd steps, and we
// keep facets (no Delaunay-like triangulation of the seeds).
//
// Rules, in order:
//  * Dual graph: facets are nodes; every interior edge is an arc weighted by
//    |centroid(f) - midpoint(e)| + |midpoint(e) - centroid(g)|, quantised to an
//    integer (>= 1) in units of 1/4096 of the mean arc length. Integer
//    distances make ties exact, so the result does not depend on summation
//    order, and an incremental regrow equals a full one.
//  * Target count K: options.regions, else ceil(#F / facets_per_region) with
//    facets_per_region = max(64, round(2 sqrt(#F))) when 0 (about sqrt(#F) / 2
//    regions: 18 for 1.3K facets, 158 for 100K, 388 for 600K; the boundary
//    share of a region shrinks as the mesh grows while the packer keeps a
//    manageable number of pieces). K is clamped to [minimum, #F], where the
//    minimum is one region per connected component plus one more per closed
//    component (a closed surface is never a disk).
//  * Seeding graph: the dual graph, or, when #F >= 96 K, a coarser graph of
//    BFS clusters of m = floor(#F / 32 K) facets (see coarsen()): seeding then
//    costs little next to the one growth on the dual graph.
//  * Seeds on that graph: per connected component (components ordered by
//    lowest facet index) the node of its lowest facet; then, for each closed
//    component, its node farthest from that seed; then farthest-point sampling
//    (the node with the largest distance to its nearest seed, ties to the
//    lowest index) until K seeds; then kLloydRounds Lloyd steps (each seed
//    moves to the centre of its tile, see central_seeds()). Cluster seeds
//    become their facet nearest the cluster's centre.
//  * Growing: multi-source Dijkstra on the dual graph; facet f takes the region
//    minimising (distance, region index), region r being grown from seed r.
//    Every facet is reached from its region's seed through a chain of facets
//    of the same region, so every region is edge-connected.
//  * Fix-up: a region is a disk iff it has no pinched vertex (its facets
//    around each vertex form one fan) and V - E + F = 1 (connected, manifold,
//    orientable, so genus 0 with one boundary loop). Each non-disk region gets
//    one new seed, its facet farthest from its seed (across the handle or the
//    hole it wraps), and the new seeds regrow. Rounds repeat until every region
//    is a disk or kMaxFixupRounds is reached; what is left is counted in
//    Segmentation::non_disk_regions (a quality flaw, never wrong output: the
//    coalescer checks overlaps itself).
//  * Smoothing: facets that stick out of their region into another one move
//    there when that provably keeps both disks (smooth_boundaries()).
// Cost: one Dijkstra over the dual graph, about ln K over the seeding graph,
// a few linear passes; 600K facets take about 0.3 s of CPU here.
#include "build/segment.hpp"

#include "bits.hpp"
#include "error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace iseam {

namespace {

constexpr uint64_t kFar = UINT64_MAX;
constexpr uint32_t kNone = UINT32_MAX;
constexpr size_t kMaxFixupRounds = 32;

struct Front {
    uint64_t d;
    uint32_t r, f;
};

// Monotone priority queue on integer distances (a radix heap: R. Ahuja,
// K. Mehlhorn, J. Orlin, R. Tarjan, "Faster algorithms for the shortest path
// problem", JACM 1990): entries sit in bucket i when their distance first
// differs from the last popped one in bit i - 1, so each entry moves at most
// 64 times, through contiguous arrays. Entries of equal distance pop in no
// particular order, which is enough: the result of the growth below is the
// unique fixpoint "each facet takes the smallest (distance, region)", whatever
// the order of equal distances.
class RadixHeap {
public:
    bool empty() const { return size_ == 0; }
    void reset() {
        for (auto& b : buckets_) b.clear();
        last_ = 0, size_ = 0;
    }
    // d >= the last popped distance.
    void push(const Front& e) {
        buckets_[bucket(e.d)].push_back(e);
        ++size_;
    }
    Front pop() {
        if (buckets_[0].empty()) {
            size_t i = 1;
            while (buckets_[i].empty()) ++i;
            uint64_t m = kFar;
            for (const Front& e : buckets_[i]) m = std::min(m, e.d);
            last_ = m;
            for (const Front& e : buckets_[i]) buckets_[bucket(e.d)].push_back(e);
            buckets_[i].clear();
        }
        Front e = buckets_[0].back();
        buckets_[0].pop_back();
        --size_;
        return e;
    }

private:
    size_t bucket(uint64_t d) const { return d == last_ ? 0 : size_t(64 - count_leading_zeros(uint64_t(d ^ last_))); }
    vector<Front> buckets_[65];
    uint64_t last_ = 0;
    size_t size_ = 0;
};

// Nodes are grouped in blocks of kBlock consecutive indices, each with its
// farthest node, recomputed lazily when one of its nodes changed: the global
// farthest node is then a scan over #nodes / kBlock maxima (a heap of nodes
// spends most of its time popping stale entries).
constexpr uint32_t kBlock = 256;

struct Arc {
    uint32_t to;      // node across, or kNone (a boundary half-edge of the dual graph)
    uint32_t length;  // integer units, >= 1
};

// A weighted graph in CSR form: the arcs of node i are [offsets[i], offsets[i+1]).
struct Graph {
    vector<uint32_t> offsets;
    vector<Arc> arcs;
    vector<uint8_t> border;  // per node: 1 if it touches the mesh boundary
    size_t nodes() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// Integer arc lengths in units of 1/4096 of the mean: at least 1 so that every
// step lengthens a path (needed for connected regions), saturated for wild
// outliers.
void quantise(const vector<double>& length, Graph& g) {
    double total = 0;
    size_t n = 0;
    for (size_t c = 0; c < g.arcs.size(); ++c)
        if (g.arcs[c].to != kNone) total += length[c], ++n;
    double unit = n && total > 0 ? total / double(n) / 4096.0 : 0.0;
    for (size_t c = 0; c < g.arcs.size(); ++c) {
        double w = unit > 0 ? std::round(length[c] / unit) : 1.0;
        g.arcs[c].length = !(w >= 1.0) ? 1u : w > 4294967295.0 ? 4294967295u : uint32_t(w);  // NaN -> 1
    }
}

// The dual graph, one arc per half-edge (kNone on the boundary), and the facet
// centroids (#F by 3).
Graph dual_graph(const Mesh& mesh, const Connectivity& conn, vector<double>& centroid) {
    const size_t nf = mesh.facet_count(), nc = mesh.corner_count();
    const double* p = mesh.positions.data();
    centroid.assign(3 * nf, 0.0);
    for (size_t f = 0; f < nf; ++f) {
        double s[3] = {0, 0, 0};
        for (uint32_t c = mesh.facet_offsets[f]; c < mesh.facet_offsets[f + 1]; ++c)
            for (int k = 0; k < 3; ++k) s[k] += p[3 * size_t(mesh.corners[c]) + k];
        for (int k = 0; k < 3; ++k) centroid[3 * f + k] = s[k] / mesh.facet_size(f);
    }
    Graph g;
    g.offsets = mesh.facet_offsets;
    g.arcs.assign(nc, Arc{kNone, 1});
    g.border.assign(nf, 0);
    vector<double> length(nc, 0.0);
    for (uint32_t c = 0; c < nc; ++c) {
        int32_t o = conn.opposite[c];
        if (o < 0) {
            g.border[conn.corner_facet[c]] = 1;
            continue;
        }
        g.arcs[c].to = conn.corner_facet[uint32_t(o)];
        if (uint32_t(o) < c) continue;  // once per edge, so both directions agree
        const double* a = p + 3 * size_t(mesh.corners[c]);
        const double* b = p + 3 * size_t(mesh.corners[conn.next[c]]);
        const double* cf = &centroid[3 * size_t(conn.corner_facet[c])];
        const double* cg = &centroid[3 * size_t(g.arcs[c].to)];
        double l0 = 0, l1 = 0;
        for (int k = 0; k < 3; ++k) {
            double m = 0.5 * (a[k] + b[k]);
            l0 += (cf[k] - m) * (cf[k] - m);
            l1 += (cg[k] - m) * (cg[k] - m);
        }
        length[c] = length[uint32_t(o)] = std::sqrt(l0) + std::sqrt(l1);
    }
    quantise(length, g);
    return g;
}

struct Node {
    uint64_t d;  // distance to the seed of region r
    uint32_t r;
};

// Multi-source Dijkstra on a graph, seeds added incrementally.
class Grower {
public:
    explicit Grower(const Graph& graph) : graph_(graph) { reset(); }

    // Inserts seeds as regions seeds(), seeds()+1, ... and lets them take
    // every node where they win (distance, region).
    void add_seeds(const vector<uint32_t>& seeds);
    // The node farthest from its nearest seed (ties: lowest index; nodes no
    // seed reaches are the farthest).
    uint32_t farthest();
    void reset();

    size_t seeds() const { return seeds_; }
    uint64_t dist(uint32_t f) const { return node_[f].d; }
    uint32_t region(uint32_t f) const { return node_[f].r; }
    vector<uint32_t> regions() const {
        vector<uint32_t> r(node_.size());
        for (size_t f = 0; f < node_.size(); ++f) r[f] = node_[f].r;
        return r;
    }

private:
    const Graph& graph_;
    vector<Node> node_;
    RadixHeap front_;
    vector<uint32_t> block_far_;  // per block: its farthest node (lowest index on ties)
    vector<uint8_t> block_dirty_;
    size_t seeds_ = 0;
};

void Grower::reset() {
    node_.assign(graph_.nodes(), Node{kFar, kNone});
    size_t blocks = (graph_.nodes() + kBlock - 1) / kBlock;
    block_far_.assign(blocks, kNone);
    block_dirty_.assign(blocks, 1);
    seeds_ = 0;
}

void Grower::add_seeds(const vector<uint32_t>& seeds) {
    const uint32_t* offsets = graph_.offsets.data();
    const Arc* arc = graph_.arcs.data();
    Node* node = node_.data();
    front_.reset();
    for (uint32_t s : seeds) {
        uint32_t r = uint32_t(seeds_++);
        // A seed always wins its own node: no earlier seed sits there (callers
        // pick nodes at positive distance), and distance 0 beats the rest.
        node[s] = Node{0, r};
        front_.push({0, r, s});
    }
    // Tentative values are stored at push time; an entry whose values are no
    // longer the node's was superseded. An entry popped at distance d is
    // final: later pushes are at distance > d (arcs have length >= 1).
    while (!front_.empty()) {
        Front t = front_.pop();
        if (t.d != node[t.f].d || t.r != node[t.f].r) continue;
        block_dirty_[t.f / kBlock] = 1;
        for (uint32_t c = offsets[t.f]; c < offsets[t.f + 1]; ++c) {
            uint32_t g = arc[c].to;
            if (g == kNone) continue;
            uint64_t d = t.d + arc[c].length;
            if (d < node[g].d || (d == node[g].d && t.r < node[g].r)) {
                node[g] = Node{d, t.r};
                front_.push({d, t.r, g});
            }
        }
    }
}

uint32_t Grower::farthest() {
    const uint32_t nf = uint32_t(node_.size());
    uint32_t best = kNone;
    for (size_t b = 0; b < block_far_.size(); ++b) {
        if (block_dirty_[b]) {
            uint32_t end = std::min<uint32_t>(nf, uint32_t(b + 1) * kBlock), m = uint32_t(b) * kBlock;
            for (uint32_t f = m + 1; f < end; ++f)
                if (node_[f].d > node_[m].d) m = f;
            block_far_[b] = m, block_dirty_[b] = 0;
        }
        uint32_t f = block_far_[b];
        if (best == kNone || node_[f].d > node_[best].d) best = f;
    }
    // Unreached facets (no seed in their component) count as farthest; callers
    // seed every component first.
    return best;
}

struct Components {
    vector<uint32_t> facet_component;  // #F
    vector<uint32_t> lowest;           // per component: its lowest facet index
    vector<uint32_t> size;             // per component: facet count
    vector<uint8_t> closed;            // per component: no boundary edge
};

Components connected_components(const Graph& dual) {
    Components cc;
    const size_t nf = dual.nodes();
    cc.facet_component.assign(nf, kNone);
    vector<uint32_t> queue;
    queue.reserve(nf);
    for (uint32_t f0 = 0; f0 < nf; ++f0) {
        if (cc.facet_component[f0] != kNone) continue;
        uint32_t id = uint32_t(cc.lowest.size());
        bool closed = true;
        queue.clear();
        queue.push_back(f0);
        cc.facet_component[f0] = id;
        for (size_t i = 0; i < queue.size(); ++i) {
            uint32_t f = queue[i];
            for (uint32_t c = dual.offsets[f]; c < dual.offsets[f + 1]; ++c) {
                uint32_t g = dual.arcs[c].to;
                if (g == kNone) closed = false;
                else if (cc.facet_component[g] == kNone) cc.facet_component[g] = id, queue.push_back(g);
            }
        }
        cc.lowest.push_back(f0);
        cc.size.push_back(uint32_t(queue.size()));
        cc.closed.push_back(closed);
    }
    return cc;
}

// Seeds are chosen on a coarser graph when the mesh is much larger than K
// regions: farthest-point sampling costs about ln K passes over its graph,
// the final growth one pass over the dual graph. Clusters are grown by BFS
// from the lowest unclustered facet, up to m facets (half a closed component
// at most, so that it keeps two clusters); nodes sit at the mean of their
// facets' centroids, arcs join touching clusters with their straight
// distance. A cluster's seed facet is its facet nearest to that mean (ties:
// lowest index).
struct Coarse {
    Graph graph;
    vector<uint32_t> facet_cluster;  // #F
    vector<uint32_t> seed_facet;     // per cluster
};

Coarse coarsen(const Graph& dual, const vector<double>& centroid, const Components& cc, uint32_t m) {
    const size_t nf = dual.nodes();
    Coarse k;
    k.facet_cluster.assign(nf, kNone);
    vector<uint32_t> members;  // facets, cluster after cluster
    vector<uint32_t> begin;    // per cluster: its first entry in members
    members.reserve(nf);
    for (uint32_t f0 = 0; f0 < nf; ++f0) {
        if (k.facet_cluster[f0] != kNone) continue;
        uint32_t comp = cc.facet_component[f0];
        uint32_t cap = cc.closed[comp] ? std::max<uint32_t>(1, std::min(m, cc.size[comp] / 2)) : m;
        uint32_t id = uint32_t(begin.size());
        begin.push_back(uint32_t(members.size()));
        k.facet_cluster[f0] = id;
        members.push_back(f0);
        for (size_t i = begin.back(); i < members.size() && members.size() - begin.back() < cap; ++i)
            for (uint32_t c = dual.offsets[members[i]]; c < dual.offsets[members[i] + 1]; ++c) {
                uint32_t g = dual.arcs[c].to;
                if (g == kNone || k.facet_cluster[g] != kNone) continue;
                k.facet_cluster[g] = id, members.push_back(g);
                if (members.size() - begin.back() == cap) break;
            }
    }
    const size_t n = begin.size();
    begin.push_back(uint32_t(members.size()));
    vector<double> pos(3 * n, 0.0);
    k.seed_facet.assign(n, kNone);
    for (size_t i = 0; i < n; ++i) {
        double inv = 1.0 / double(begin[i + 1] - begin[i]);
        for (uint32_t j = begin[i]; j < begin[i + 1]; ++j)
            for (int a = 0; a < 3; ++a) pos[3 * i + a] += centroid[3 * size_t(members[j]) + a] * inv;
        double best = 0;
        for (uint32_t j = begin[i]; j < begin[i + 1]; ++j) {
            uint32_t f = members[j];
            double d = 0;
            for (int a = 0; a < 3; ++a) d += (centroid[3 * size_t(f) + a] - pos[3 * i + a]) * (centroid[3 * size_t(f) + a] - pos[3 * i + a]);
            if (k.seed_facet[i] == kNone || d < best || (d == best && f < k.seed_facet[i])) best = d, k.seed_facet[i] = f;
        }
    }
    // Arcs to each touching cluster once, in order of first touch.
    vector<uint32_t> stamp(n, kNone);
    vector<double> length;
    k.graph.offsets.assign(1, 0);
    k.graph.border.assign(n, 0);
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = begin[i]; j < begin[i + 1]; ++j)
            for (uint32_t c = dual.offsets[members[j]]; c < dual.offsets[members[j] + 1]; ++c) {
                uint32_t g = dual.arcs[c].to;
                if (g == kNone) {
                    k.graph.border[i] = 1;
                    continue;
                }
                uint32_t h = k.facet_cluster[g];
                if (h == i || stamp[h] == i) continue;
                stamp[h] = i;
                double d = 0;
                for (int a = 0; a < 3; ++a) d += (pos[3 * i + a] - pos[3 * h + a]) * (pos[3 * i + a] - pos[3 * h + a]);
                k.graph.arcs.push_back(Arc{h, 1});
                length.push_back(std::sqrt(d));
            }
        k.graph.offsets.push_back(uint32_t(k.graph.arcs.size()));
    }
    quantise(length, k.graph);
    return k;
}

// Lloyd-like relaxation (S. Lloyd, "Least squares quantization in PCM",
// 1982, with graph distances): each region's seed moves to its centre, the
// node farthest from the region's boundary (nodes next to another region or
// to the mesh boundary), distances measured inside the region; ties: lowest
// index. A region without boundary keeps its seed. Farthest-point seeds sit
// on the surface's extremities and boundaries, where their tiles are halves
// or quarters; centred seeds give rounder tiles of more even size.
vector<uint32_t> central_seeds(const Graph& g, const Grower& grow, const vector<uint32_t>& seeds) {
    const size_t n = g.nodes();
    vector<uint64_t> dist(n, kFar);
    RadixHeap heap;
    for (uint32_t v = 0; v < n; ++v) {
        bool edge = g.border[v] != 0;
        for (uint32_t c = g.offsets[v]; c < g.offsets[v + 1] && !edge; ++c)
            edge = g.arcs[c].to != kNone && grow.region(g.arcs[c].to) != grow.region(v);
        if (edge) dist[v] = 0, heap.push({0, 0, v});
    }
    while (!heap.empty()) {
        Front t = heap.pop();
        if (t.d != dist[t.f]) continue;
        for (uint32_t c = g.offsets[t.f]; c < g.offsets[t.f + 1]; ++c) {
            uint32_t w = g.arcs[c].to;
            if (w == kNone || grow.region(w) != grow.region(t.f)) continue;
            uint64_t d = t.d + g.arcs[c].length;
            if (d < dist[w]) dist[w] = d, heap.push({d, 0, w});
        }
    }
    vector<uint32_t> centre(seeds);
    vector<uint64_t> best(seeds.size(), 0);
    for (uint32_t v = 0; v < n; ++v) {
        uint32_t r = grow.region(v);
        if (dist[v] != kFar && dist[v] > best[r]) best[r] = dist[v], centre[r] = v;
    }
    return centre;
}

constexpr int kLloydRounds = 3;

// Farthest-point sampling on a graph whose nodes belong to the components of
// cc (node_component): the component's node first_node[k] first, then each
// closed component's node farthest from it, then the node farthest from all
// seeds until target seeds. Returns the seed nodes in order.
vector<uint32_t> farthest_point_seeds(const Graph& graph, const vector<uint32_t>& node_component,
                                           const vector<uint32_t>& first_node, const Components& cc,
                                           size_t target, const Progress& progress) {
    Grower grow(graph);
    vector<uint32_t> seeds(first_node);
    grow.add_seeds(seeds);
    vector<uint64_t> best(first_node.size(), 0);
    vector<uint32_t> second(first_node.size(), kNone);
    for (uint32_t v = 0; v < graph.nodes(); ++v) {
        uint32_t k = node_component[v];
        if (cc.closed[k] && grow.dist(v) > best[k]) best[k] = grow.dist(v), second[k] = v;
    }
    vector<uint32_t> batch;
    for (uint32_t v : second)
        if (v != kNone) batch.push_back(v);
    grow.add_seeds(batch);
    seeds.insert(seeds.end(), batch.begin(), batch.end());
    while (seeds.size() < target) {
        uint32_t v = grow.farthest();
        if (v == kNone || grow.dist(v) == 0) break;  // every node is a seed
        grow.add_seeds({v});
        seeds.push_back(v);
        if ((seeds.size() & 63) == 0) progress("segment", 0.1 + 0.5 * double(seeds.size()) / double(target));
    }
    for (int round = 0; round < kLloydRounds; ++round) {
        seeds = central_seeds(graph, grow, seeds);
        grow.reset();
        grow.add_seeds(seeds);
    }
    return seeds;
}

// Per region: is it a topological disk? See the rules at the top.
class DiskCheck {
public:
    DiskCheck(const Mesh& mesh, const Connectivity& conn);
    // bad[r] = 1 iff region r is not a disk; returns the count.
    size_t non_disks(const vector<uint32_t>& region, size_t regions, vector<uint8_t>& bad);
    // Does every facet at vertex v other than f lie in region r?
    bool others_in(uint32_t v, uint32_t f, uint32_t r, const vector<uint32_t>& region) const {
        for (uint32_t i = vertex_offsets_[v]; i < vertex_offsets_[v + 1]; ++i) {
            uint32_t g = conn_.corner_facet[vertex_corners_[i]];
            if (g != f && region[g] != r) return false;
        }
        return true;
    }

private:
    const Mesh& mesh_;
    const Connectivity& conn_;
    vector<uint32_t> vertex_offsets_, vertex_corners_;  // corners around each vertex (CSR)
    vector<int64_t> chi_;
    vector<uint32_t> stamp_, fans_, inner_, touched_;
};

DiskCheck::DiskCheck(const Mesh& mesh, const Connectivity& conn) : mesh_(mesh), conn_(conn) {
    const size_t nv = mesh.vertex_count(), nc = mesh.corner_count();
    vertex_offsets_.assign(nv + 1, 0);
    for (uint32_t v : mesh.corners) ++vertex_offsets_[v + 1];
    for (size_t v = 0; v < nv; ++v) vertex_offsets_[v + 1] += vertex_offsets_[v];
    vertex_corners_.resize(nc);
    vector<uint32_t> fill(vertex_offsets_.begin(), vertex_offsets_.end() - 1);
    for (uint32_t c = 0; c < nc; ++c) vertex_corners_[fill[mesh.corners[c]]++] = c;
}

size_t DiskCheck::non_disks(const vector<uint32_t>& region, size_t regions, vector<uint8_t>& bad) {
    const vector<uint32_t>& cf = conn_.corner_facet;
    const vector<int32_t>& opp = conn_.opposite;
    chi_.assign(regions, 0);
    bad.assign(regions, 0);
    stamp_.assign(regions, kNone);
    fans_.resize(regions), inner_.resize(regions);
    // + F - E, with E = half-edges - edges with both sides in the region.
    for (size_t f = 0; f < mesh_.facet_count(); ++f) chi_[region[f]] += 1 - int64_t(mesh_.facet_size(f));
    for (uint32_t c = 0; c < mesh_.corner_count(); ++c) {
        int32_t o = opp[c];
        if (o > int32_t(c) && region[cf[c]] == region[cf[uint32_t(o)]]) ++chi_[region[cf[c]]];
    }
    // + V; a region's facets around v form (facets - inner edges) fans, or one
    // closed fan when those are equal.
    for (uint32_t v = 0; v + 1 < vertex_offsets_.size(); ++v) {
        touched_.clear();
        for (uint32_t i = vertex_offsets_[v]; i < vertex_offsets_[v + 1]; ++i) {
            uint32_t c = vertex_corners_[i], r = region[cf[c]];
            if (stamp_[r] != v) stamp_[r] = v, fans_[r] = 0, inner_[r] = 0, touched_.push_back(r);
            ++fans_[r];
            // Half-edge c leaves v: each inner edge at v leaves v in exactly one of its facets.
            if (opp[c] >= 0 && region[cf[uint32_t(opp[c])]] == r) ++inner_[r];
        }
        for (uint32_t r : touched_) {
            ++chi_[r];
            if (fans_[r] - inner_[r] >= 2) bad[r] = 1;  // pinched at v
        }
    }
    size_t count = 0;
    for (size_t r = 0; r < regions; ++r) {
        if (chi_[r] != 1) bad[r] = 1;
        count += bad[r];
    }
    return count;
}

// Boundary smoothing: Dijkstra tiles have ragged, facet-sized teeth, which
// become notches in the charts. A facet f of region R moves to region S when
// its edges are one run facing S and one shorter run facing R (no boundary
// edge, no third region), every vertex inside the S run has all its other
// facets in S, and every vertex inside the R run all its other facets in R.
// Then R loses an ear and S gains one: both keep V - E + F, stay connected,
// and their fans stay single, so disks stay disks. Regions flagged in skip
// (not disks) are left alone. Sweeps in facet order, up to kSmoothSweeps;
// returns the number of moves.
constexpr int kSmoothSweeps = 3;

size_t smooth_boundaries(const Mesh& mesh, const Connectivity& conn, const DiskCheck& topo,
                         const vector<uint8_t>& skip, vector<uint32_t>& region) {
    size_t moves = 0;
    for (int sweep = 0; sweep < kSmoothSweeps; ++sweep) {
        size_t before = moves;
        for (uint32_t f = 0; f < mesh.facet_count(); ++f) {
            const uint32_t b = mesh.facet_offsets[f], n = mesh.facet_size(f), r = region[f];
            if (skip[r]) continue;
            auto side = [&](uint32_t i) {  // region across edge i of f, kNone on the boundary
                int32_t o = conn.opposite[b + i % n];
                return o < 0 ? kNone : region[conn.corner_facet[uint32_t(o)]];
            };
            uint32_t other = kNone, facing = 0, runs = 0;
            bool ok = true;
            for (uint32_t i = 0; i < n && ok; ++i) {
                uint32_t x = side(i);
                if (x == kNone || (x != r && ((other != kNone && x != other) || skip[x]))) ok = false;
                if (x != r) other = x, ++facing;
                runs += x != side(i + 1);
            }
            // One run each way, the S run the longer.
            if (!ok || runs != 2 || 2 * facing <= n) continue;
            // Vertex between edges i and i+1 of f: the start of half-edge i+1.
            for (uint32_t i = 0; i < n && ok; ++i) {
                uint32_t x = side(i);
                if (x == side(i + 1)) ok = topo.others_in(mesh.corners[b + (i + 1) % n], f, x, region);
            }
            if (!ok) continue;
            region[f] = other;
            ++moves;
        }
        if (moves == before) break;
    }
    return moves;
}

uint32_t target_regions(size_t facets, const SegmentOptions& o) {
    if (o.regions) return o.regions;
    double per = o.facets_per_region ? double(o.facets_per_region) : std::max(64.0, std::round(2.0 * std::sqrt(double(facets))));
    return uint32_t(std::min<double>(std::ceil(double(facets) / per), double(UINT32_MAX)));
}

}  // namespace

Segmentation segment_surface(const Mesh& mesh, const Connectivity& conn, const SegmentOptions& options,
                             const Progress& progress) {
    const size_t nf = mesh.facet_count(), nc = mesh.corner_count();
    ISEAM_CHECK(conn.opposite.size() == nc && conn.corner_facet.size() == nc && conn.next.size() == nc,
                ISEAM_STATUS_INTERNAL_ERROR, "segment: connectivity has %zu half-edges for %zu corners",
                conn.opposite.size(), nc);
    ISEAM_CHECK(nf < kNone, ISEAM_STATUS_INVALID_ARGUMENT, "segment: %zu facets exceed the limit", nf);
    Segmentation s;
    s.firewall.assign(nc, 0);
    s.facet_region.assign(nf, 0);
    if (nf == 0) return s;
    s.regions = 1;
    if (!options.enabled) return s;
    progress("segment", 0.0);

    vector<double> centroid;
    const Graph dual = dual_graph(mesh, conn, centroid);
    const Components cc = connected_components(dual);
    const size_t ncomp = cc.lowest.size();
    size_t closed = 0;
    for (uint8_t c : cc.closed) closed += c;
    const size_t target = std::min<size_t>(std::max<size_t>(target_regions(nf, options), ncomp + closed), nf);

    // Seeds: on clusters of m facets (about 32 clusters per region), or on the
    // dual graph itself when that is small.
    vector<uint32_t> seeds;
    const size_t m = nf / (32 * target);
    if (m >= 3) {
        Coarse coarse = coarsen(dual, centroid, cc, uint32_t(std::min<size_t>(m, kNone)));
        vector<uint32_t> cluster_component(coarse.graph.nodes()), first(ncomp);
        for (uint32_t i = 0; i < coarse.graph.nodes(); ++i) cluster_component[i] = cc.facet_component[coarse.seed_facet[i]];
        for (size_t k = 0; k < ncomp; ++k) first[k] = coarse.facet_cluster[cc.lowest[k]];
        progress("segment", 0.1);
        seeds = farthest_point_seeds(coarse.graph, cluster_component, first, cc, target, progress);
        for (uint32_t& v : seeds) v = coarse.seed_facet[v];
    } else {
        progress("segment", 0.1);
        seeds = farthest_point_seeds(dual, cc.facet_component, cc.lowest, cc, target, progress);
    }
    progress("segment", 0.6);
    Grower grow(dual);
    grow.add_seeds(seeds);
    progress("segment", 0.8);

    DiskCheck check(mesh, conn);
    vector<uint8_t> bad;
    vector<uint32_t> region;
    vector<uint64_t> far_dist;
    vector<uint32_t> far_facet;
    for (;;) {
        region = grow.regions();
        size_t n = check.non_disks(region, grow.seeds(), bad);
        s.non_disk_regions = n;
        if (n == 0 || s.fixup_rounds == kMaxFixupRounds) break;
        ++s.fixup_rounds;
        far_dist.assign(grow.seeds(), 0);
        far_facet.assign(grow.seeds(), kNone);
        for (uint32_t f = 0; f < nf; ++f) {
            uint32_t r = region[f];
            if (bad[r] && grow.dist(f) > far_dist[r]) far_dist[r] = grow.dist(f), far_facet[r] = f;
        }
        seeds.clear();
        for (uint32_t f : far_facet)
            if (f != kNone) seeds.push_back(f);
        // A non-disk region has at least two facets, so a farthest facet at
        // positive distance; nothing to add would mean a bug above.
        ISEAM_CHECK(!seeds.empty(), ISEAM_STATUS_INTERNAL_ERROR, "segment: %zu non-disk regions but no new seed", n);
        grow.add_seeds(seeds);
    }

    // Smoothing keeps disks by construction; the check after it is a guard
    // (were it to find a new non-disk region, the unsmoothed regions stand).
    vector<uint32_t> smoothed = region;
    if (smooth_boundaries(mesh, conn, check, bad, smoothed) > 0) {
        vector<uint8_t> still;
        if (check.non_disks(smoothed, grow.seeds(), still) <= s.non_disk_regions) region.swap(smoothed);
    }
    progress("segment", 0.95);
    s.facet_region = std::move(region);
    s.regions = grow.seeds();
    for (uint32_t c = 0; c < nc; ++c) {
        int32_t o = conn.opposite[c];
        s.firewall[c] = o >= 0 && s.facet_region[conn.corner_facet[c]] != s.facet_region[conn.corner_facet[uint32_t(o)]];
    }
    progress("segment", 1.0);
    return s;
}

}  // namespace iseam
