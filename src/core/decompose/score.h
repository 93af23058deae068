// The quality of a convex decomposition, any tool's, by one definition
// (issue 15, `solidkit score`; docs/score.md): how well a set of convex hulls
// stands for a closed solid. Each measure is its own function, so that a
// command can time them and `decompose` can report the same coverage.
//
// - Per hull, CoACD's concavity (concavity.h) of the part of the solid inside
//   the hull against the hull (hullPart), and that part's volume.
// - Coverage and the mesh→hulls distance, on one set of the solid's surface
//   samples (sampleSurface, seed kScoreSeed): a sample is covered when some
//   hull holds it within the tolerance; its distance is 0 inside some hull,
//   else the distance to the nearest hull.
// - The hulls→mesh distance, on the hulls' boundaries: area-weighted samples
//   of each hull's faces and its corners (where the farthest point of a hull
//   over a concave corner is); 0 for a point inside the solid (winding number
//   above 1/2), else its distance to the solid's surface. Decision: a hull's
//   interior is not sampled, as CoACD's H_b samples boundaries only; a cavity
//   closed inside the solid under a hull is seen by the volume outside, not here.
// - Overlap: the summed volume of each pair of hulls' intersection (exact
//   convex intersection of their planes, halfspace.h), pairs found by a sweep
//   over their bounding boxes.
// Deterministic: samples come from a fixed hash, parallel loops write by index
// and sums are taken in index order, so the result is the same on any thread
// count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/convex/convex.h"
#include "core/decompose/concavity.h"
#include "core/mesh/mesh.h"

namespace solidkit {

// The seed of the solid's surface samples for coverage and the mesh→hulls
// distance (decompose's coverage uses the same).
inline constexpr uint64_t kScoreSeed = 7;

// Hulls from a mesh of parts (an OBJ's `o`/`g`, a glTF's nodes): the convex
// hull of each part's triangles' vertices, in part order; a mesh without part
// ids is one part. Parts without triangles are left out.
struct PartHulls {
    std::vector<ConvexPolyhedron> hulls;
    std::vector<std::string> names;        // the part's name for each hull ("part<i>" when it has none)
    std::vector<size_t> part_vertices;     // each part's distinct vertices (by index)
    std::vector<bool> convex;              // whether every triangle of the part lies in a face plane of its hull (within tolerance)
    size_t nonconvex = 0;                  // parts that are not
    std::vector<std::string> flat;         // parts whose vertices span fewer than three dimensions: no hull, left out
    std::vector<std::vector<Vec3>> flat_points;  // each flat part's distinct vertices (for callers that take flat shapes)
    std::vector<size_t> flat_after;        // each flat part's place in part order: how many hulls come before it
};

// `tolerance` (mesh units) is how far from a face plane of its hull a part's
// triangle's corner may be and still count as on it. A part whose vertices
// span fewer than three dimensions (convexHull refuses them) encloses
// nothing: it gets no hull and is named in `flat`. Decision: left out, not
// refused: V-HACD writes such hulls (a flat one on the V-HACD set's tube1
// and hero), and a score of the rest, with the flat ones named, is what a
// comparison of tools needs.
PartHulls hullsOfParts(const Mesh& parts, double tolerance);

// Per hull: the part of the solid inside it and its concavity against it
// (hullPart), in mesh units.
struct HullFit {
    double volume = 0;       // the hull's
    double part_volume = 0;  // the solid's part inside it
    Concavity concavity;     // that part against the hull (zero when the hull misses the solid)
};

// Each hull's fit, on up to `threads` threads (0: one per core). `solid` is
// closed, consistently oriented and outward; `sampling.unit` sets the
// concavity's sample density as CoACD's frame does.
std::vector<HullFit> hullFits(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls,
                              const ConcavityOptions& sampling, int threads);

struct SurfaceCover {
    size_t samples = 0;          // surface samples of the solid
    size_t covered = 0;          // of them, held by some hull within the tolerance
    double coverage = 1;         // covered / samples (1 for no samples)
    double max_distance = 0;     // the largest sample's distance to the union of the hulls (mesh units)
};

// The solid's surface against the hulls: sampleCount(area, sampling) samples
// (seed kScoreSeed); a sample is covered when it is within `tolerance` (mesh
// units) of some hull's bounding box and no plane of that hull has it above
// by more than `tolerance` (contains), and its distance is 0 when it is
// covered, else its distance to the nearest hull (distanceToConvex). No
// hulls: coverage 0 and an infinite distance.
SurfaceCover surfaceCover(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls, double tolerance,
                          const ConcavityOptions& sampling, int threads);

// The largest distance from a point of the hulls' boundaries (each hull's
// corners and sampleCount(area, sampling) samples of its faces, seed
// kScoreSeed + 1) to the solid: 0 inside it, else the distance to its
// surface. Mesh units; 0 for no hulls.
double hullsToSolid(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls, const ConcavityOptions& sampling,
                    int threads);

struct HullOverlap {
    double volume = 0;        // Σ over pairs i < j of vol(hull_i ∩ hull_j)
    size_t box_pairs = 0;     // pairs whose bounding boxes overlap (the broad phase's candidates)
    size_t pairs = 0;         // of them, pairs whose intersection is more than 1e-9 of the smaller hull's volume
};

// The hulls' pairwise overlap, each pair's intersection by intersectionVolume
// (halfspace.h). A
// pair that only touches (a shared cut plane) adds nothing: a pair whose
// intersection is at most 1e-9 of the smaller hull's volume is not counted.
HullOverlap hullOverlap(const std::vector<ConvexPolyhedron>& hulls, int threads);

}  // namespace solidkit
