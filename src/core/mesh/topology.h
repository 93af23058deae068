// Surface topology facts: welding coincident positions, edge incidence,
// closedness, orientation consistency and connected components.
//
// Topology is judged after welding positions closer than a tolerance
// (docs/conventions.md, "Tolerances"): files repeat a vertex with its last digit changed, and a mesh
// closed to every eye must not be reported open.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/tolerance.h"
#include "core/mesh/edge_index.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct Weld {
    // representative[i]: the index of the position vertex i was welded onto
    // (the lowest-indexed vertex of its cluster; representative[r] == r). Every
    // vertex of a cluster is within the tolerance of its representative.
    std::vector<uint32_t> representative;
    size_t merged = 0;  // vertices mapped onto another one
};

// Welds positions closer than `abs_tol` (mesh units, strictly closer) to each
// other. Vertices are taken in index order; vertex i is welded onto the
// lowest-indexed earlier representative (an earlier vertex not itself welded
// onto another) closer than abs_tol to it, and becomes a representative when
// there is none. Welding does not chain: a vertex close only to a vertex that
// was itself welded away stays apart (at 0, 0.9 and 1.8 with abs_tol 1 the
// second joins the first, the third stays on its own), and where two
// representatives are in reach the lower index wins, not the nearer one. So
// the result depends on nothing but the positions and their order. abs_tol ==
// 0 welds exactly equal positions only (-0 equals +0), each onto its first
// occurrence. Deterministic; O(n) expected (hash grid). On up to `threads`
// threads (0: one per core), the same on any count: only vertices with other
// positions in reach wait for the index order (topology.cpp).
Weld weldPositions(std::span<const Vec3> positions, double abs_tol, int threads = 1);

// Number of distinct positions among the vertices that `triangles` reference
// (exact comparison; -0 equals +0).
size_t countDistinctReferencedPositions(std::span<const Vec3> positions, std::span<const Triangle> triangles);

struct EdgeFacts {
    size_t edges = 0;                  // distinct undirected edges between distinct welded vertices
    size_t boundary_edges = 0;         // used by exactly one triangle
    size_t nonmanifold_edges = 0;      // used by three or more triangles
    size_t misoriented_edges = 0;      // some direction a->b used by more than one triangle
    size_t degenerate_triangles = 0;   // two or three corners welded together (their edges
                                       // between equal corners are not edges)
    size_t unbalanced_edges = 0;       // used more often one way than the other (a boundary edge is one)
    bool closed = false;               // at least one triangle, every edge used exactly twice
    bool consistently_oriented = false;// no directed edge used twice: every edge shared by
                                       // two triangles is used once in each direction
    // At least one triangle and no unbalanced edge: a closed surface in the
    // sense of a boundary-free 2-cycle, which may touch itself along edges used
    // four times (two each way) where it is not manifold. A cut exactly
    // along a valley edge with no snap distance (cutByPlane's exact mode)
    // leaves such a piece: its two sides meet there.
    bool watertight = false;
};

// Edge incidence of `triangles` with vertex ids replaced by `weld.representative`.
// An empty triangle list is neither closed nor inconsistently oriented
// (consistently_oriented is true, closed false). The same facts as the edge
// index's (analyzeEdges(EdgeIndex)), on any number of threads (0: one per
// core), without building the index.
EdgeFacts analyzeEdges(std::span<const Triangle> triangles, const Weld& weld, int threads = 1);
// The same facts from an edge index already built.
EdgeFacts analyzeEdges(const EdgeIndex& index);

// Connected components of the triangles, two triangles being connected when
// they share a welded vertex. Returns the component of each triangle, numbered
// 0.. in order of first appearance, and the count in `count`.
struct Components {
    std::vector<uint32_t> triangle_component;
    size_t count = 0;
};
Components connectedComponents(std::span<const Triangle> triangles, const Weld& weld);

}  // namespace solidkit

namespace solidkit {

// The topology facts `info` reports, for a whole mesh or a subset of its triangles.
struct TopologySummary {
    double weld_tolerance = 0;     // mesh units: rel_tol × bounding-box diagonal
    size_t welded_vertices = 0;    // vertices merged onto another by the weld
    size_t positions_unique = 0;   // distinct positions among referenced vertices (exact)
    EdgeFacts edges;
    size_t components = 0;
};

// Welds `mesh` at rel_tol of its bounding-box diagonal and summarises the edge
// incidence and components of all its triangles.
TopologySummary summarizeTopology(const Mesh& mesh, double rel_tol);

// The same facts for the triangles listed in `subset` (indices into
// mesh.triangles), using a weld computed for the whole mesh.
TopologySummary summarizeTopology(const Mesh& mesh, const Weld& weld, double weld_tolerance,
                                  std::span<const uint32_t> subset);

// The same facts for `triangles` themselves (indices into mesh.positions):
// the mesh's own, with no copy of them.
TopologySummary summarizeTriangles(const Mesh& mesh, const Weld& weld, double weld_tolerance,
                                   std::span<const Triangle> triangles);

}  // namespace solidkit

namespace solidkit {

// Triangles wound against their neighbours: orientation is propagated across
// every edge shared by exactly two triangles, and in each connected piece the
// smaller of the two orientation classes counts as flipped. 0 for a
// consistently oriented mesh; k when k triangles of a closed surface are flipped
// (and k is less than half of it).
size_t countFlippedTriangles(std::span<const Triangle> triangles, const Weld& weld);

// The orientation classes behind it: triangles joined across edges used by
// exactly two of them form pieces; parity[t] is 1 when t is wound against its
// piece's lowest triangle. A piece is not orientable when a cycle of
// neighbours disagrees with itself (a Möbius band); its labels are then the
// first ones the walk gave.
struct OrientationClasses {
    struct Piece {
        size_t triangles = 0;
        size_t flipped = 0;  // with parity 1
        bool orientable = true;
    };
    std::vector<int8_t> parity;   // per triangle, 0 or 1
    std::vector<uint32_t> piece;  // per triangle
    std::vector<Piece> pieces;
};
OrientationClasses orientationClasses(std::span<const Triangle> triangles, const Weld& weld);
// The same classes from an edge index already built.
OrientationClasses orientationClasses(const EdgeIndex& index);

}  // namespace solidkit
