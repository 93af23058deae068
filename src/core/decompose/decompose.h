// Approximate convex decomposition (the talk Interaction With 3D Geometry,
// slides 32-33): collision proxies for a non-convex solid, as convex hulls of
// closed pieces of it.
//
// The method (docs/decompose.md has the decisions and their measurements):
// 1. Split. A piece whose concavity (concavity.h, CoACD's measure) is above
//    the threshold is cut by one plane, or by a slab of two parallel planes,
//    with closed caps (cutByPlane, exact sides, so pieces are closed and meet
//    only on their cut planes); each connected part of each side is a new
//    piece. Candidates: planes normal to the three axes (CoACD's only kind)
//    and to the piece's principal axes at evenly spaced offsets, planes
//    through the piece's deepest pockets, and slabs between two of the
//    offsets. Each is scored in parallel by CoACD's search cost, the largest
//    volume term among the pieces it leaves, with each connected part of
//    each side taken apart (and, for a piece whose volume term is within
//    the threshold and whose Hausdorff term is not, the larger of that and
//    an estimate of the hull-to-part distance); the best plane is refined (its offset, then its
//    normal tilted), and a slab is taken only where no plane reaches the
//    threshold and the slab is better.
// 2. Merge. Pairs of hulls whose merged hull's concavity estimate (CoACD's
//    hull-against-hulls cost, on their union's boundary) is within four times the
//    threshold are merged, cheapest first, each merge verified with the
//    concavity of the input's part inside the merged hull; then, while there
//    are more than max_hulls, the cheapest pairs whatever their cost.
// 3. Refine. Each hull's part of the input (hullPart) is measured; a hull
//    whose part is above the threshold (its piece was within it, but a
//    neighbour reaches into its hull) is replaced by the hulls of that part
//    split again, a few rounds at most. Not with max_hulls. A hull inside
//    another is dropped.
// 4. Limit. A hull over the per-hull budget is replaced by simplify-hull's
//    outer hull within it, which contains it: the hulls still cover the input.
// Deterministic: no random choice (samples come from a fixed hash), ties go to
// the lowest index, and parallel loops write by index, so the result is the
// same on any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/base/math.h"
#include "core/convex/convex.h"
#include "core/convex/simplify_hull.h"
#include "core/decompose/concavity.h"
#include "core/mesh/mesh.h"
#include "core/query/raycast.h"

namespace solidkit {

// Where a decomposition is, for a progress display: reported on the calling
// thread, between steps (never from a worker), so it cannot change the result.
struct DecomposeProgress {
    enum class Stage { Split, Merge, Finish };
    Stage stage = Stage::Split;
    size_t done = 0;   // split: pieces settled; merge: pairs tried; finish: hulls measured
    size_t total = 0;  // split: pieces settled and queued (it grows as pieces split); merge: pairs tried and waiting; finish: hulls
};

struct DecomposeOptions {
    // The concavity to reach, in CoACD's normalised unit (half the input's
    // longest bounding-box side): 0.05 is CoACD's default.
    double concavity = 0.05;
    // Mesh units per unit of that frame; 0: concavityUnit of the solid's box.
    // A caller that rebuilt the solid (--preprocess) passes the input's, so
    // that the threshold is the one asked for on the input.
    double unit = 0;
    size_t max_hulls = 0;  // merge down to at most this many hulls; 0: no limit
    HullBudget hull_budget;  // per-hull limits (simplify-hull's outer mode); zero: none
    size_t max_depth = 12;   // splits along one branch at most (a piece that deep is kept as it is)
    int threads = 0;         // 0: one per core; the result is the same on any count
    std::function<void(const DecomposeProgress&)> progress;  // optional
};

struct DecomposedHull {
    ConvexPolyhedron hull;
    Concavity concavity;          // of the input's part inside the hull, against it (mesh units)
    double part_volume = 0;       // volume of that part
    std::vector<uint32_t> pieces;  // the split's pieces it holds (indices into Decomposition::piece_volumes; the pieces of a hull step 3 replaced are held by none)
    bool simplified = false;      // replaced by its outer hull within the budget
};

struct Decomposition {
    std::vector<DecomposedHull> hulls;
    std::vector<double> piece_volumes;  // each piece the split left, by index
    double unit = 1;                    // mesh units per unit of the normalised frame
    size_t splits = 0;                  // cuts made
    size_t merges = 0;
    size_t depth_limited = 0;           // pieces kept above the threshold at max_depth
    size_t refined = 0;                 // hulls replaced by the hulls of their part split again (step 3)
    size_t inside_others = 0;           // hulls dropped because another holds them (after step 3)
    double input_volume = 0;
    struct Seconds {
        double split = 0, merge = 0, finish = 0;  // wall time of each step (finish: the budget and each hull's part)
    } seconds;
};

// Decomposes a closed, consistently oriented, outward solid (positions and
// triangles; other attributes are ignored). Throws Error{Geometry} for an
// input without volume.
Decomposition decompose(const Mesh& solid, const DecomposeOptions& options = {});

// The part of `solid` inside the convex `hull` (the solid cut by each of its
// planes), as a closed mesh, and its concavity against the hull: the measure
// `score` reports for a hull of any decomposition.
struct HullPart {
    Mesh part;
    double volume = 0;
    Concavity concavity;
};
HullPart hullPart(const Mesh& solid, const ConvexPolyhedron& hull, const ConcavityOptions& options);

// A lower bound on hullPart's measure without the cut: a sample of the
// hull's boundary (hullSamples, the ones the measure takes) outside the solid
// is at least as far from the part inside as from the solid's surface (the
// part's boundary is that surface inside the hull and the hull's faces inside
// the solid, and the way from an outside point to either crosses the
// surface). So exceeds(hull, r) implies hullPart(solid, hull).concavity
// .hausdorff > r. Inside means the ray test's (containsByRay), exact for a
// closed, consistently oriented solid.
class PartBound {
public:
    explicit PartBound(const Mesh& solid);
    // Whether a sample of the hull's boundary is outside the solid and more
    // than r from its surface (stops at the first).
    bool exceeds(const ConvexPolyhedron& hull, double r, const ConcavityOptions& options) const;

private:
    SurfaceDistance surface_;
    RayTracer tracer_;
};

// CoACD's normalised unit for a mesh: half its longest bounding-box side.
double concavityUnit(const Aabb& box);

}  // namespace solidkit
