// Stages 3-4 (DESIGN §4.3-4.4): texel classes by union-find across interior
// edges, and the class value positions.
#pragma once

#include "build/texels.hpp"

#include <atomic>

namespace iseam {

// Per-texel labels kept in the array that was the disjoint sets' parents
// (DisjointSets::take_labels): the build holds one such array, not two.
class Labels {
public:
    uint32_t operator[](size_t i) const { return v_[i].load(std::memory_order_relaxed); }
    size_t size() const { return v_.size(); }
    static Labels of(const vector<uint32_t>& labels) {
        Labels l;
        l.v_ = vector<std::atomic<uint32_t>>(labels.size());
        for (size_t i = 0; i < labels.size(); ++i) l.v_[i].store(labels[i], std::memory_order_relaxed);
        return l;
    }
    void clear() { vector<std::atomic<uint32_t>>().swap(v_); }

private:
    friend class DisjointSets;
    vector<std::atomic<uint32_t>> v_;
};

// Classes of the border texels; every other required texel is a class of its own.
struct Classes {
    Labels of;                          // per border texel: class id, dense, in order of first texel
    size_t count = 0;
    // Classes whose inner texels are two or more distinct surface points
    // (a constraint on the painted surface), and their inner texels.
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
};

// For every interior edge e of facet p, each texel t of p whose influence area
// meets the closed segment e is united with tau_e(t) of the neighbour (DESIGN §4.3).
// The classes (connected components) do not depend on the thread count.
// Texels whose centres coincide on an edge (one surface point) are kept in
// sparse sets when they are few, else one set per texel; tests force either.
enum class PointSets { automatic, sparse, dense };
// active (non-empty): only edges between two facets with active[f] unite
// (one level of an adaptive build: the texels of border_texels(active)).
Classes compute_classes(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame,
                        const BorderTexels& texels, const FilterGeometry& g, unsigned threads,
                        const Progress& progress, PointSets point_sets = PointSets::automatic,
                        const vector<uint8_t>& active = vector<uint8_t>());

// A member of a class: a border texel and its facet.
struct ClassMember {
    uint32_t texel, facet;
};

// The value position of a class (DESIGN §4.4): of its members (all of them,
// in texel id order), the one with the smallest signed distance to its own
// facet's boundary (negative inside), ties by (facet, j, i), i.e. the first
// best. Returns its index in members. Only classes that reach two atlas
// texels need one, so the stitch map asks for it class by class.
size_t class_value_texel(const Mesh& mesh, const vector<P2>& corners, const BorderTexels& texels,
                         const FilterGeometry& g, const ClassMember* members, size_t count);

// Disjoint sets that several threads may unite at once (find and unite are
// lock-free); a set's root is its smallest member.
class DisjointSets {
public:
    explicit DisjointSets(size_t n);
    uint32_t find(uint32_t x);
    void unite(uint32_t a, uint32_t b);
    // Numbers the sets 0, 1, ... in order of their smallest member and
    // returns every element's set number, in the parents' own array (no
    // copy); count receives the number of sets. The sets are empty after.
    Labels take_labels(size_t& count);

private:
    vector<std::atomic<uint32_t>> parent_;
};

}  // namespace iseam
