// Is this mesh a solid? (the talk Interaction With 3D Geometry, slides 16-18):
// the combinatorial defects that make volume, containment and ray parity
// untrustworthy, each counted and located so a person can find the spot.
//
// Everything is judged on the welded mesh (topology.h): vertices closer than
// the weld tolerance are one vertex. Edges and vertices in the results are
// named by their welded representative (the lowest-indexed input vertex of its
// cluster), triangles by their input index.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "core/mesh/edge_index.h"
#include "core/mesh/mesh.h"
#include "core/mesh/topology.h"

namespace solidkit {

// A count and the first few instances (in a fixed order: by lowest index).
template <class Example>
struct Finding {
    size_t count = 0;
    std::vector<Example> examples;
};

using EdgeRef = std::array<uint32_t, 2>;  // welded vertices, the lower first
using TrianglePair = std::array<uint32_t, 2>;
// A vertex on the inside of a boundary edge it is not an end of: {vertex, edge's lower end, edge's higher end}.
using TJunction = std::array<uint32_t, 3>;

// One connected component (triangles joined through shared welded vertices).
struct ComponentCheck {
    size_t triangles = 0;
    size_t vertices = 0;  // distinct welded vertices
    size_t edges = 0;     // distinct edges
    bool closed = false;  // every edge used by exactly two of its triangles
    bool oriented = false;  // every two-triangle edge used once in each direction
    // Signed volume of the component's triangles (integrateVolume): positive
    // when a closed, oriented component faces outward.
    double volume = 0;
    long euler = 0;  // V - E + F
    long genus = -1; // (2 - χ) / 2 for closed, oriented components; -1 otherwise
};

struct SolidCheckOptions {
    double weld_tolerance = 0;  // mesh units (absoluteTolerance of the relative one)
    size_t max_examples = 10;   // per finding
    bool self_intersections = true;  // the pass that costs most; off: not checked
    int threads = 0;                 // for it and the weld: 0 is one per core; the result is the same on any count
    // Called on the calling thread as each pass starts, with its name
    // ("weld", "topology", "self-intersections") and the share of the
    // passes done (for a progress display; optional).
    std::function<void(std::string_view pass, double done)> progress = nullptr;
};

struct SolidCheck {
    double weld_tolerance = 0;
    size_t welded_vertices = 0;  // input vertices merged onto another by the weld

    Finding<EdgeRef> boundary_edges;        // used by one triangle
    size_t holes = 0;                       // connected pieces of the boundary edges
    Finding<EdgeRef> nonmanifold_edges;     // used by three or more triangles
    Finding<uint32_t> nonmanifold_vertices; // triangles around them form two or more fans (bow-ties)
    Finding<EdgeRef> misoriented_edges;     // used twice in one direction: neighbours wound against each other
    Finding<uint32_t> degenerate_triangles; // two corners welded, or all three on a line within the tolerance
    Finding<TrianglePair> duplicate_triangles;  // (later, earlier) on the same three welded vertices
    Finding<uint32_t> inward_components;    // closed, oriented components of negative volume (index into components)
    // Boundary vertices within the weld tolerance of a boundary edge's inside
    // (farther than the tolerance from both its ends): the unsplit edge of a
    // T, which leaves a crack the weld cannot close. Only boundary vertices
    // and edges can form one: the edge of a T is used by one triangle.
    Finding<TJunction> t_junctions;
    // Pairs of triangles that intersect other than in the corners and edges
    // they share (trianglesIntersect, intersect.h); (lower, higher) index.
    Finding<TrianglePair> self_intersections;
    bool self_intersections_checked = false;
    // Boundary edges the weld closed: edges used once when only exactly equal
    // positions are joined, and no longer boundary at the weld tolerance.
    size_t edges_closed_by_weld = 0;

    std::vector<ComponentCheck> components;  // numbered as connectedComponents

    bool closed() const { return !components.empty() && boundary_edges.count == 0 && nonmanifold_edges.count == 0; }
    bool manifold() const { return nonmanifold_edges.count == 0 && nonmanifold_vertices.count == 0; }
    bool oriented() const { return misoriented_edges.count == 0; }
    bool outward() const { return inward_components.count == 0; }
    // Closed, manifold, oriented, outward and (when checked) free of self-intersections.
    bool solid() const { return closed() && manifold() && oriented() && outward() && self_intersections.count == 0; }
};

// What the checks call degenerate: two corners the same (after welding), or
// the triangle's height over its longest edge within `tol`.
bool degenerateTriangle(Vec3 a, Vec3 b, Vec3 c, double tol);

// The triangles `check` and `repair` both call degenerate, judged on the
// welded mesh: two corners welded together, or degenerateTriangle at `tol` on
// the positions the weld puts the corners at (their representatives'). One
// entry per triangle of `index`, which must index mesh.triangles.
std::vector<char> degenerateTriangles(const Mesh& mesh, const EdgeIndex& index, double tol);

// Runs every check on `mesh`'s triangles.
SolidCheck checkSolid(const Mesh& mesh, const SolidCheckOptions& options);

// The self-intersection pass alone, on the triangles welded by `weld`:
// degenerate triangles (welded corners, or exactly collinear) are skipped.
// `progress`, when given, is called on the calling thread with the share of
// the pass done, after each of about 16 rounds of its tasks (without it the
// tasks run in one round, which balances the threads best).
Finding<TrianglePair> findSelfIntersections(const Mesh& mesh, const Weld& weld, size_t max_examples, int threads = 0,
                                            const std::function<void(double done)>& progress = {});

// Bodies that cross one another: connected components (connectedComponents
// on `weld`) some triangles of which intersect triangles of another. Then the
// volume they share counts twice in the signed volume (their sum), which is
// not the solid they bound together. Without `within`, and with one body, the
// self-intersection pass is not run.
// With `within`, a body that crosses itself is looked at too: most such
// crossings are the slivers of a tessellated CAD part, which enclose a
// rounding's volume, but a surface folded through itself (the corpus's
// self_intersectA) winds twice around some of its volume, as two crossing
// bodies do. Each triangle of a pair within one body is probed at its
// centroid, kOverlapProbe of the box's diagonal inside it (against its
// normal); a probe whose winding number (the ray test's crossing count) is 2
// or more in magnitude is inside the surface twice.
// With two bodies or more, each that crosses no other is probed the same way
// beside its largest triangle: a body inside another that faces the same way
// (not a cavity's content) crosses nothing, but its volume counts twice as
// well.
inline constexpr double kOverlapProbe = 1e-3;
struct CrossingBodies {
    size_t bodies = 0;       // connected components
    size_t pairs = 0;        // intersecting pairs of triangles of two different bodies
    size_t pairs_within = 0;  // intersecting pairs of triangles of one body (probed with `within` only)
    size_t probes = 0;        // points probed beside their triangles
    size_t wound_twice = 0;   // of those, the ones the surface winds around twice or more
    size_t nested = 0;        // bodies that cross no other, inside another that faces the same way
    bool overlaps() const { return pairs > 0 || wound_twice > 0 || nested > 0; }
};
CrossingBodies crossingBodies(const Mesh& mesh, const Weld& weld, int threads = 0, bool within = false);

}  // namespace solidkit
