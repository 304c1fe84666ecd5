// Stages 3-4 (DESIGN §4.3-4.4): texel classes by union-find across interior
// edges, and the class value positions.
#pragma once

#include "texels.hpp"

namespace iseam {

// Classes of the border texels; every other required texel is a class of its own.
struct Classes {
    std::vector<uint32_t> of;           // per border texel: class id, dense, in order of first texel
    std::vector<uint32_t> value_texel;  // per class: the member whose value every member takes
    std::vector<uint32_t> member_start; // count + 1: members of class c are members[member_start[c] ..]
    std::vector<uint32_t> members;      // texel ids grouped by class, in id order within a class
    size_t count = 0;
    // Classes whose inner texels are two or more distinct surface points
    // (a constraint on the painted surface), and their inner texels.
    size_t constrained_inner_classes = 0, constrained_inner_texels = 0;
};

// For every interior edge e of facet p, each texel t of p whose influence area
// meets the closed segment e is united with tau_e(t) of the neighbour (DESIGN §4.3).
// The value position of a class is its member with the smallest signed distance
// to its own facet (negative inside), ties by (facet, j, i) (DESIGN §4.4).
// Unions happen in half-edge order whatever the thread count.
Classes compute_classes(const Mesh& mesh, const Connectivity& conn, const TexelFrame& frame,
                        const BorderTexels& texels, const FilterGeometry& g, unsigned threads,
                        const Progress& progress);

// Disjoint sets with path halving and union by rank; the smaller root index
// wins ties so the result does not depend on the order of unions' arguments.
class DisjointSets {
public:
    explicit DisjointSets(size_t n);
    uint32_t find(uint32_t x);
    void unite(uint32_t a, uint32_t b);

private:
    std::vector<uint32_t> parent_;
    std::vector<uint8_t> rank_;
};

}  // namespace iseam
