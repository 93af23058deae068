// Cutting a closed triangle mesh by planes, with closed caps (the talk
// Interaction With 3D Geometry, slides 34-36 and 40; docs/crop.md).
//
// Robust by construction:
// - Which side a vertex is on is decided exactly (planeSide: the sign of
//   n·x + d for the double coefficients), once per vertex, so every triangle
//   that shares a vertex sees it on the same side. A vertex on the plane is on
//   it: a plane through vertices, along edges or containing whole faces cuts
//   no edge there and leaves no sliver.
// - A crossing edge gets one cut vertex, computed once from the edge's two
//   ends (in a fixed order), which both of its triangles use.
// - A triangle lying in the plane goes to the side its normal points away
//   from (normal along +n: it bounds the solid below, so it stays below), so a
//   cut along a face keeps that face where the solid is and needs no cap.
// - The cap is made from the cut's boundary: the edges in the plane that have
//   a below triangle on one side and an above triangle on the other. Those
//   edges form closed loops (the input is closed), the below side's cap is
//   bounded by them and faces +n, and the above side's cap is the same
//   triangles reversed: the two sides' caps match vertex for vertex and no
//   T-junction appears.
// - Cap loops are triangulated together, holes and nested islands included,
//   as the region of non-zero winding number: each loop counter-clockwise seen
//   from +n adds its inside, each clockwise one (a hole) removes it. Where the
//   input is self-intersecting, loops may overlap, and overlapping regions
//   are capped once per loop that covers them (the cap is the signed sum of the
//   loops), so the signed volumes of the two sides still add up to the input's.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/base/math.h"
#include "core/convex/halfspace.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct CutOptions {
    // false: cut the surface without caps (an open input: --allow-open).
    bool caps = true;
    // Cap texture coordinates: the cap's points projected on two axes of the
    // plane (u along the first axis of the plane's frame, v along the second),
    // divided by this length in mesh units (slide 40). The input's UVs, if
    // any, are interpolated along cut edges.
    double cap_uv_scale = 1;
    // The part the cap triangles get (appended to the mesh's parts).
    std::string cap_part = "cap";
    // Vertices closer to the plane than this (mesh units) are moved onto it
    // and count as on it (0: none moved). A vertex an ulp off the plane would
    // otherwise give its edges cut vertices an ulp from it: triangles of zero
    // size, which a weld at any tolerance folds. `crop` passes its weld
    // tolerance.
    //
    // Decision (closed in, closed out): with a snap distance, a point on the
    // plane (exactly, or moved onto it) where a side would pinch or touch
    // itself is pushed off it, to four times this distance, so that both
    // sides are solids (manifold at `check`'s weld tolerance), not lobes that
    // meet there as the exact geometry does:
    // - where the section would pass through it more than once (more than two
    //   cap edges there: a saddle whose neighbours alternate sides, loops that
    //   touch at a vertex): to the side it was moved onto the plane from, or,
    //   for one exactly on it, the side of most of its neighbours (below on a
    //   tie; the fewer neighbours across, the fewer new cut vertices). Either
    //   side separates the lobes or joins them by a neck of that thickness;
    // - where an edge from it lies in the plane with both its triangles on one
    //   side and the solid on the edge's reflex side (a valley along the
    //   plane, which the other side's cap covers), or where all its triangles
    //   are on one side, none in the plane, with the solid around them (a pit
    //   whose bottom touches the other side's cap): to that side, which cuts
    //   none of its triangles (a slab of that thickness joins the valley's two
    //   sides).
    // The points are judged one after the other (a point pushed off changes
    // what its neighbours see, and they are judged again), a point with all
    // the ids that repeat it. Pushed points count in
    // PlaneCut::vertices_snapped and are listed in PlaneCut::moved. With 0 the
    // cut stays exact and such a side is watertight but not manifold there.
    double snap_distance = 0;
    // Cut vertices and vertices moved onto the plane rounded to float32, for
    // formats that store float32 (the input's positions must be float32
    // values already): the cut then is what is written, and snap_distance
    // should be at least float32's resolution at the mesh's size.
    bool float32_positions = false;
    // Threads for the vertex sides (0: one per core); the result is the same on any count.
    int threads = 0;
    // cropByPlanes: the removed pieces as meshes (Crop::removed); false: their
    // volumes alone (Crop::removed_volumes has them either way), for a crop
    // that keeps only what is below the planes.
    bool removed_meshes = true;
};

// One plane's cap, for the report.
struct CapStats {
    size_t loops = 0;      // closed loops of cut boundary
    size_t triangles = 0;  // cap triangles (on each side)
    double area = 0;       // cap area, mesh units squared (compensated sum)
};

// PlaneCut::below_origin and above_origin: a vertex the cut made.
inline constexpr uint32_t kNewVertex = 0xffffffffu;
// PlaneCut::below_source and above_source: a triangle of the cut's cap.
inline constexpr uint32_t kCapTriangle = 0xffffffffu;

struct PlaneCut {
    Mesh below;  // n·x + d <= 0, with its cap facing +n
    Mesh above;  // n·x + d >= 0, with its cap facing -n
    // For each vertex of below and of above: the input vertex it is (at its
    // moved position where it was moved), or kNewVertex where the cut made it
    // (a cut vertex, or a cap vertex's copy with the cap's normal and UV).
    std::vector<uint32_t> below_origin, above_origin;
    // For each triangle of below and of above: the input triangle it is (a
    // whole or a piece of it), or kCapTriangle for the cap's.
    std::vector<uint32_t> below_source, above_source;
    CapStats cap;
    size_t vertices_on_plane = 0;  // input vertices on the plane (exactly, or moved onto it)
    size_t vertices_snapped = 0;   // moved onto it or pushed off it (options.snap_distance)
    // The input vertices moved (index, new position), by index: the input as
    // cut is the input with these moves, and the two sides' signed volumes add
    // up to its volume.
    std::vector<std::pair<uint32_t, Vec3>> moved;
    size_t edges_cut = 0;          // input edges crossing it (one new vertex each)
};

// The snap distance a crop of `mesh` uses (CutOptions::snap_distance): the
// weld tolerance, or one float32 step at the mesh's largest coordinate where
// that is larger and the points are float32 (every position a float32 value,
// as glTF, GLB and binary STL store them) or will be (`float32_output`): a
// vertex nearer the plane than the points' own resolution is on it.
double cropSnapDistance(const Mesh& mesh, double weld_tolerance, bool float32_output);

// Cuts `mesh` by `plane`. The input's parts and per-vertex attributes carry
// over (attributes interpolated along cut edges; skin weights taken from the
// nearer end); cap triangles form one more part, options.cap_part, with
// normals ±n where the mesh has normals. The cap's loops are the cut boundary
// whatever the input; the caller decides whether the input is closed (a cap
// of an open input bounds what its boundary happens to cross).
// Throws Error{Geometry} when the plane's normal is zero or not finite.
PlaneCut cutByPlane(const Mesh& mesh, const Plane& plane, const CutOptions& options = {});

struct Crop {
    Mesh kept;                          // inside every plane (below each)
    size_t vertices_snapped = 0;        // moved onto or off a plane, over all cuts
    std::vector<Mesh> removed; // closed pieces whose union is the rest: piece i is below planes 0..i-1 and above plane i (empty pieces skipped; none kept without CutOptions::removed_meshes)
    std::vector<size_t> removed_plane;  // removed[k] was cut off by planes[removed_plane[k]]
    std::vector<double> removed_volumes;  // piece k's signed volume, as signedVolume of removed[k] (mass.h)
    std::vector<CapStats> caps;         // one per plane, the cap of the cut by that plane
    size_t sliver_cuts = 0;             // cropConvex: cuts set aside by the sliver policy (halfspace.h)
};

// Keeps the part of `mesh` below every plane, cutting by one plane after the
// other: the half-space intersection of the planes, with one cap per plane.
// Each cut touches only the triangles the plane can change (plane_cut.cpp).
// The kept piece's caps are triangulated again after each cut without the
// points it made on earlier caps' triangle edges (on the line where two
// planes meet), so that their corners are only where the surface crosses a
// plane or three planes meet, however many planes there are; the removed
// pieces keep those points.
Crop cropByPlanes(const Mesh& mesh, std::span<const Plane> planes, const CutOptions& options = {});

// The same crop of a convex solid held by its planes (halfspace.h): every cut
// is clip's, exact in its connectivity, and each piece is convex. A cut the
// sliver policy sets aside (`rel_tol`, negative: none) cuts nothing, on
// either side, and is counted. The meshes are the polytopes' rounded corners
// with their faces fanned; faces on a cutting plane form the part
// options.cap_part (each plane's cap is one convex face: loops is 1 where it
// cut). Positions only: a solid held by planes has no attributes.
Crop cropConvex(const PlanePolytope& solid, std::span<const Plane> planes, const CutOptions& options = {},
                double rel_tol = kDefaultRelTol);

}  // namespace solidkit
