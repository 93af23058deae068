// How far a solid is from its convex hull: CoACD's concavity (Wei et al.,
// "Approximate convex decomposition for 3D meshes with collision-aware
// concavity and tree search", SIGGRAPH 2022), the measure `decompose` stops
// on and `score` reports, so that figures compare with CoACD's directly.
//
// For a closed solid P and its hull H:
//   concavity = max(H_b, k · R_v),  R_v = ∛(3 |V(H) − V(P)| / 4π),  k = 0.3,
// with H_b the two-sided Hausdorff distance between the two boundaries,
// measured on area-weighted samples of each: the largest distance from a
// sample of ∂P to ∂H, and from a sample of ∂H to ∂P. CoACD takes
// max(1000, 2000 · area) samples of each surface in its normalised frame (the
// input scaled so that its longest bounding-box side is 2); so does this,
// with the frame's unit given (ConcavityOptions::unit). Decisions where CoACD
// approximates: a sample's distance to a surface is the exact distance to its
// nearest triangle (CoACD searches the triangles of the ten nearest samples),
// and samples are stratified by area with a fixed seed, so the value is
// deterministic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/convex/convex.h"
#include "core/mesh/mesh.h"
#include "core/spatial/triangle_tree.h"

namespace solidkit {

struct ConcavityOptions {
    // Mesh units per unit of CoACD's normalised frame: half the input's
    // longest bounding-box side. Concavities are reported in this unit.
    double unit = 1;
    double k = 0.3;                   // weight of the volume term R_v
    double samples_per_area = 2000;   // per unit² of the frame
    size_t min_samples = 1000;        // per surface
    size_t max_samples = 1u << 16;    // per surface (decision: a cap CoACD does not have; 2000 × area passes it only for an area above 32 in the frame)
    uint64_t seed = 0;
};

// The number of samples for a surface of `area` (mesh units²).
size_t sampleCount(double area, const ConcavityOptions& options);

// `count` points on the triangles, area-weighted and stratified: sample i is
// at the cumulative-area position (i + u_i) / count, u_i in [0, 1) from a
// hash of (seed, i), on its triangle at uniform barycentric coordinates from
// two more. The same points for the same input on any machine and thread
// count, and whatever the order of the triangles and of their corners (they
// are taken in lexicographic order of their points, each from its least
// corner): a hull read back from a file, its faces in another order, is
// measured as it was. Degenerate triangles get none; no triangle with area:
// empty.
std::vector<Vec3> sampleSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles, size_t count,
                                uint64_t seed);

// Total area of the triangles (mesh units²).
double surfaceArea(std::span<const Vec3> positions, std::span<const Triangle> triangles);

// Distance from points to a triangle surface (exact to the nearest triangle),
// through one tree over its triangles.
class SurfaceDistance {
public:
    SurfaceDistance(std::span<const Vec3> positions, std::span<const Triangle> triangles);
    double operator()(Vec3 q) const;
    // Whether some triangle is within r of q (stops at the first).
    bool within(Vec3 q, double r) const;

private:
    struct Corners {
        Vec3 a, b, c;
    };
    std::vector<Corners> slots_;  // by tree slot
    TriangleTree tree_;
};

// The samples of a hull's boundary that concavity() measures against the
// solid's surface (its faces fanned, sampleCount(area), seed + 1).
std::vector<Vec3> hullSamples(const ConvexPolyhedron& hull, const ConcavityOptions& options);

// The parts of the measure, in mesh units.
struct Concavity {
    double hausdorff = 0;      // H_b
    double volume_term = 0;    // k · R_v
    double value() const { return hausdorff > volume_term ? hausdorff : volume_term; }
};

// The concavity of the closed solid (positions, triangles) with hull `hull`
// (its convex hull, or any convex solid holding it: simplify-hull's outer
// result). `volume` is the solid's volume.
Concavity concavity(std::span<const Vec3> positions, std::span<const Triangle> triangles, double volume,
                    const ConvexPolyhedron& hull, const ConcavityOptions& options);

// Distance from a point inside or on a convex solid to its boundary: the
// least depth below its planes (0 on or outside the boundary).
double depthInside(const ConvexPolyhedron& c, Vec3 p);

}  // namespace solidkit
