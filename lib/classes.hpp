// Stages 3-4 (DESIGN §4.3-4.4): texel classes by union-find across interior
// edges, and the class value positions.
#pragma once

#include "texels.hpp"

#include <atomic>

namespace iseam {

// Classes of the border texels; every other required texel is a class of its own.
struct Classes {
    std::vector<uint32_t> of;           // per border texel: class id, dense, in order of first texel
                                        // (the build drops it after coalescing)
    std::vector<uint32_t> member_start; // count + 1: members of class c are members[member_start[c] ..]
    std::vector<uint32_t> members;      // texel ids grouped by class, in id order within a class
    size_t count = 0;
    // Classes whose inner texels are two or more distinct surface points
    // (a constraint on the painted surface), and their inner texels.
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
};

// For every interior edge e of facet p, each texel t of p whose influence area
// meets the closed segment e is united with tau_e(t) of the neighbour (DESIGN §4.3).
// The classes (connected components) do not depend on the thread count.
Classes compute_classes(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame,
                        const BorderTexels& texels, const FilterGeometry& g, unsigned threads,
                        const Progress& progress);

// The value position of class cl (DESIGN §4.4): its member with the smallest
// signed distance to its own facet's boundary (negative inside), ties by
// (facet, j, i). Only classes that reach two atlas texels need one, so the
// stitch map asks for it class by class.
uint32_t class_value_texel(const Mesh& mesh, const std::vector<P2>& corners, const BorderTexels& texels,
                           const FilterGeometry& g, const Classes& classes, uint32_t cl);

// Disjoint sets that several threads may unite at once (find and unite are
// lock-free); a set's root is its smallest member.
class DisjointSets {
public:
    explicit DisjointSets(size_t n);
    uint32_t find(uint32_t x);
    void unite(uint32_t a, uint32_t b);

private:
    std::vector<std::atomic<uint32_t>> parent_;
};

}  // namespace iseam
