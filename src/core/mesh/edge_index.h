// The edge index: every use of an undirected edge by a triangle, grouped by
// edge. One index answers what the topology facts, the solid check and
// repair ask of the edges: boundary and non-manifold edges, misoriented
// neighbours, boundary loops, the fans around each vertex (bow-ties) and the
// orientation classes.
//
// Vertices are welded ids: each triangle corner is replaced by its weld
// representative (topology.h) before anything is counted, so two corners
// welded together are one vertex. A corner pair of equal ids is not an edge:
// a degenerate triangle (two or three corners welded) contributes only the
// edges between its distinct corners.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/csr.h"
#include "core/mesh/mesh.h"

namespace solidkit {

// One use of an edge by a triangle.
struct EdgeUse {
    uint32_t triangle = 0;
    uint8_t lo_corner = 0, hi_corner = 0;  // the triangle's corners (0..2) at the edge's lo and hi end
    bool forward = false;                  // the triangle runs lo -> hi
};

// An undirected edge between two distinct welded vertices, lo < hi.
struct IndexedEdge {
    uint32_t lo = 0, hi = 0;
    uint32_t uses = 0;     // triangles using it (a triangle using it twice counts twice)
    uint32_t forward = 0;  // of them, those that run lo -> hi

    uint32_t backward() const { return uses - forward; }
    bool boundary() const { return uses == 1; }
    bool nonmanifold() const { return uses >= 3; }
    // Some direction is used by more than one triangle: neighbours wound against each other.
    bool misoriented() const { return forward > 1 || backward() > 1; }
};

// A boundary loop: boundary edges walked head to tail, each in the direction
// its triangle runs it (so a hole in an outward surface runs clockwise seen
// from outside). vertices[i] -> vertices[i + 1] is edges[i]; when `closed`,
// the last edge returns to vertices[0].
struct BoundaryLoop {
    std::vector<uint32_t> vertices;
    std::vector<uint32_t> edges;  // indices into EdgeIndex::edges()
    bool closed = true;           // false where the walk stopped at a vertex with no boundary edge left leaving it
};

// Two triangles joined across a manifold edge (used by exactly those two),
// `same` when they run it in the same direction (wound against each other).
struct TriangleLink {
    uint32_t other = 0;
    bool same = false;
};

class EdgeIndex {
public:
    // The index of `triangles`, their corners replaced by representative[corner]
    // (every corner must be below representative.size()). An identity
    // representative indexes the triangles as they are. The edges, their uses
    // and the links take any uint32 welded id; the per-vertex answers
    // (boundaryPieces, boundaryLoops, fanCounts, duplicatePairs) need the
    // welded ids below vertexCount(), as a Weld's always are, and throw
    // Error{Internal} otherwise. O(n): a radix sort of the uses.
    EdgeIndex(std::span<const Triangle> triangles, std::span<const uint32_t> representative);

    size_t vertexCount() const { return vertex_count_; }  // representative.size()
    size_t triangleCount() const { return welded_.size(); }
    // Triangle t with its corners welded.
    const Triangle& welded(size_t t) const { return welded_[t]; }
    // Two or three of t's corners welded together.
    bool degenerate(size_t t) const {
        const Triangle& v = welded_[t];
        return v[0] == v[1] || v[1] == v[2] || v[2] == v[0];
    }

    // The edges, sorted by (lo, hi).
    std::span<const IndexedEdge> edges() const { return edges_; }
    // Edge e's uses, by triangle index (a triangle's two uses of one edge: by corner).
    std::span<const EdgeUse> uses(size_t e) const { return uses_.row(e); }
    // The edge between welded vertices a and b (either order); SIZE_MAX when there is none.
    size_t find(uint32_t a, uint32_t b) const;

    // Per triangle, its neighbours across manifold edges (edges used by
    // exactly two uses of two different triangles), in edge order.
    Csr<TriangleLink> manifoldLinks() const;

    // The boundary edges' connected pieces (joined where they share a vertex):
    // piece[i] for boundaryEdges()[i], numbered 0.. in edge order.
    struct BoundaryPieces {
        std::vector<uint32_t> edges;  // indices of the boundary edges, in edge order
        std::vector<uint32_t> piece;  // per boundary edge
        size_t count = 0;             // holes
    };
    BoundaryPieces boundaryPieces() const;

    // The boundary edges as loops. Each walk starts from the lowest boundary
    // edge not yet walked and at each vertex takes the lowest unwalked edge
    // leaving it, so that a vertex two holes meet at (more than one boundary
    // edge leaves it) splits them deterministically. Loops come in the order
    // of their first edge. Every boundary edge is in exactly one loop. Where
    // neighbours are misoriented an edge can run against the walk; the loop
    // then ends open at that vertex.
    std::vector<BoundaryLoop> boundaryLoops() const;

    // Fans: the triangles around a welded vertex that are joined, corner to
    // corner, across the edges at that vertex (any edge, manifold or not), and
    // the corners of one degenerate triangle at one vertex are one corner.
    // fans[v] is the number of fans at v (0 for an unused vertex); a vertex
    // with two or more is a non-manifold vertex (a bow-tie, or a cone of
    // surfaces meeting in a point).
    std::vector<uint32_t> fanCounts() const;

    // Duplicate triangles: (later, earlier) for every triangle on the same
    // three welded vertices as an earlier one, in either winding, `earlier`
    // the first such triangle. Degenerate triangles (welded corners) are left
    // out, and so are those with skip[t] != 0 when `skip` is given (one entry
    // per triangle). In the order of the sorted vertex triple, then of `later`.
    std::vector<std::array<uint32_t, 2>> duplicatePairs(std::span<const char> skip = {}) const;

private:
    void requireVertexIds() const;  // throws Error{Internal} unless every welded id is below vertexCount()

    size_t vertex_count_ = 0;
    bool ids_below_count_ = true;
    std::vector<Triangle> welded_;
    std::vector<IndexedEdge> edges_;
    Csr<EdgeUse> uses_;  // row e: edge e's uses
};

}  // namespace solidkit
