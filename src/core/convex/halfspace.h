// Convex polytopes held by their planes (the talk Interaction With 3D
// Geometry, slides 34-39): half-space intersection, clipping, intersection and
// subtraction of convexes, robust by construction.
//
// A PlanePolytope is its planes. Its connectivity (which planes meet at a
// corner, the cycle of neighbouring planes around each face) is derived from
// the plane equations alone, with the exact predicates of core/exact (the sign
// of a plane at the meet of three others); a corner is the meet of three of
// its planes. Corners where four or more planes pass through one point
// (decided exactly) are one corner. Each corner's coordinates are rounded from
// its exact meet once, when it is made, for tolerances and output; no decision
// reads them. crop's convex path and simplify-hull's outer mode (planes
// through three hull corners each) are built on it.
//
// Slivers (decision): without quantised planes, a chain of cuts can make two
// distinct corners closer than any tolerance (a plane that passes 1e-15 from a
// corner). clip's policy is to set such a cut aside: a cut that would leave a
// new corner within the tolerance of another corner is treated as missing the
// polytope (the polytope is returned unchanged, outcome SliverSetAside), so the
// result never holds two corners closer than the tolerance and contains the
// exact result. The price: the whole cut is skipped, not only its part near
// the close corners, so intersect keeps and subtract loses that region (both
// count it in sliver_cuts). Callers that need every cut (convexFromPlanes)
// turn the policy off and get the exact polytope, close corners included.
//
// Quantised planes (slide 39), and when they are worth it: quantize() rounds a
// plane to integer normal coefficients |n_i| <= K on a grid of unit u (a power
// of two, so the rounding is exact to state). When every plane of a polytope
// is quantised on the same grid, every corner is rational with a denominator
// |det N| <= 6K³ in grid units, so two distinct corners differ by at least
// u / (36 K⁶) in some coordinate (cornerSeparation): with a tolerance below
// that, the sliver policy can never fire and no cut is ever set aside. The
// price is that planes move: a normal tilts by up to about 0.87 / K radian and
// the offset by up to u / (2K). Worth it for long chains of cuts whose planes may
// be coarse (destruction, fracture, tunnelling: slide 35), where a set-aside
// cut would be a visible failure; not worth it where planes must stay where
// they were given (CAD cuts, a box crop of an exact mesh). The guarantee needs
// small K: with tolerance rel_tol × diagonal and about 2^grid_bits units
// across the box, 36 K⁶ 2^grid_bits < 1 / rel_tol; at the default 1e-9, K <= 5
// with 10 grid bits, K <= 2 with 16.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/base/tolerance.h"
#include "core/convex/convex.h"
#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {

// Planes come in two kinds, with the same exact predicates (core/exact): Plane,
// its coefficients n·x + d (crop's planes, quantised planes), and PointPlane,
// the plane through three points (a hull's faces: simplify-hull's outer mode,
// exact in the input's own coordinates). One construction serves both.
template <class P>
struct BasicPolytope {
    // planes[f]: face f, the solid below it (n·x + d <= 0 for a Plane; the
    // side where orient3d(a, b, c, ·) < 0 for a PointPlane). A Plane's |n| need
    // not be 1 (quantised planes have integer normals); no two faces share a plane.
    std::vector<P> planes;
    // corners[c]: three faces whose planes meet in exactly one point, corner c.
    std::vector<std::array<uint32_t, 3>> corners;
    // Face f's boundary is entries [face_offsets[f], face_offsets[f + 1]) of
    // face_corners (its corners, counter-clockwise seen from outside) and of
    // face_neighbours (the face across the edge from that corner to the next).
    std::vector<uint32_t> face_offsets{0};
    std::vector<uint32_t> face_corners;
    std::vector<uint32_t> face_neighbours;
    // points[c]: corner c, the exact meet rounded (planeMeet): for tolerances
    // and output only.
    std::vector<Vec3> points;

    bool empty() const { return planes.empty(); }
    size_t faceCount() const { return planes.size(); }
    std::span<const uint32_t> faceCorners(size_t f) const {
        return {face_corners.data() + face_offsets[f], face_corners.data() + face_offsets[f + 1]};
    }
    std::span<const uint32_t> faceNeighbours(size_t f) const {
        return {face_neighbours.data() + face_offsets[f], face_neighbours.data() + face_offsets[f + 1]};
    }
};

using PlanePolytope = BasicPolytope<Plane>;
using PointPolytope = BasicPolytope<PointPlane>;

// The axis-aligned box as a polytope: six faces (-x, +x, -y, +y, -z, +z), eight
// corners, exact (a PointPlane face through three of its corners). Throws
// Error{Geometry} when the box is empty or flat in some axis (lo >= hi) or not
// finite.
template <class P = Plane>
BasicPolytope<P> boxPolytope(const Aabb& box);

// The solid below every plane (n_i·x + d_i <= 0), by clipping a box that
// holds it with every plane in turn, exactly (no sliver policy: the planes are
// what the caller asked for). Planes that do not touch the solid's boundary in
// a face are dropped; duplicates are one face. `face_plane`, when given,
// receives each face's index in `planes`. The box is 2^k times the planes'
// largest distance from the origin (for a PointPlane, the largest coordinate
// of its points) and grows by 2^20 up to three times while the solid reaches
// it. Throws Error{InvalidInput} for a plane with a non-finite coefficient or
// a zero normal (three collinear points); Error{Geometry} when the solid is
// empty or has no interior, and when it is unbounded (it still reaches the
// box at 2^60 times the planes' scale, which fewer than four planes always do).
PlanePolytope convexFromPlanes(std::span<const Plane> planes, std::vector<uint32_t>* face_plane = nullptr);
PointPolytope convexFromPlanes(std::span<const PointPlane> planes, std::vector<uint32_t>* face_plane = nullptr);

// A ConvexPolyhedron's or a hull's own planes (convexFromPlanes of them).
PlanePolytope convexFromPolyhedron(const ConvexPolyhedron& c);
PlanePolytope convexFromHull(const ConvexHull& hull);

// The polytope as a ConvexPolyhedron: its rounded corners, faces
// counter-clockwise from outside, one plane per face (the face's plane scaled
// to a unit normal). An empty polytope gives an empty polyhedron.
ConvexPolyhedron toConvexPolyhedron(const PlanePolytope& p);

struct ClipOptions {
    // Sliver tolerance, relative to the bounding-box diagonal of the polytope's
    // rounded corners before the cut: a cut that would leave a new corner
    // within it of another corner is set aside. Negative: no policy, every cut
    // is made exactly.
    double rel_tol = kDefaultRelTol;
};

enum class ClipOutcome {
    Cut,             // the plane cut the polytope: the result has its face
    Missed,          // nothing was above the plane (it may touch): unchanged
    Emptied,         // nothing was strictly below it (or the polytope was empty): empty result
    SliverSetAside,  // the cut would leave corners within the tolerance: unchanged
};

template <class P>
struct BasicClipResult {
    BasicPolytope<P> polytope;
    ClipOutcome outcome = ClipOutcome::Missed;
    // Each face of the result: its face in the clipped polytope, or UINT32_MAX
    // for the cutting plane's own face.
    std::vector<uint32_t> face_source;
};
using ClipResult = BasicClipResult<Plane>;
using PointClipResult = BasicClipResult<PointPlane>;

// The part of p below `plane`. Which side each corner is on is decided
// exactly; corners on the plane stay corners (the plane passes through them),
// new corners are the meets of the plane with the edges it crosses strictly,
// and faces left without area are dropped. A Plane need not be unit.
ClipResult clip(const PlanePolytope& p, const Plane& plane, const ClipOptions& options = {});
PointClipResult clip(const PointPolytope& p, const PointPlane& plane, const ClipOptions& options = {});

// The plane with the other side inside, exactly: (-n, -d), or the same three
// points in the other order.
Plane flipped(const Plane& plane);
PointPlane flipped(const PointPlane& plane);

struct Intersection {
    PlanePolytope polytope;  // empty when a and b share no interior
    size_t sliver_cuts = 0;  // cuts by b's planes set aside (ClipOutcome::SliverSetAside)
};

// a ∩ b: a clipped by every plane of b in order (slide 34).
Intersection intersect(const PlanePolytope& a, const PlanePolytope& b, const ClipOptions& options = {});

struct ConvexPieces {
    std::vector<PlanePolytope> pieces;  // pairwise interior-disjoint, each with interior
    size_t sliver_cuts = 0;             // cuts by b's planes set aside (see subtract)
};

// a − b as convex pieces (slide 35, destruction): with b's planes b_0..b_{m-1},
// piece i is a ∩ below(b_0..b_{i-1}) ∩ above(b_i); pieces with empty interior
// are dropped. Their union is the closure of a − b. A cut by b_i that the
// sliver policy sets aside drops piece i and leaves the rest uncut by b_i: the
// pieces stay disjoint but miss a ∩ above(b_i) ∩ below(b's other planes).
// Quantised planes never need it.
ConvexPieces subtract(const PlanePolytope& a, const PlanePolytope& b, const ClipOptions& options = {});

struct QuantizeGrid {
    double unit = 1;     // mesh units, a power of two: plane offsets are multiples of it
    int max_normal = 4;  // K: every normal coefficient is an integer in [-K, K]
};

// The grid for a solid in `box`: unit = 2^(ceil(log2(diagonal)) - grid_bits),
// so the box spans about 2^grid_bits units. The defaults (K = 4, 10 bits)
// keep the no-sliver guarantee at the default tolerance (36·4⁶·2^10, about
// 1.5e8, is below 1e9). Throws Error{Usage} unless 1 <= max_normal <= 2^16
// and 1 <= grid_bits <= 40, Error{Geometry} for an empty or single-point box.
QuantizeGrid quantizeGrid(const Aabb& box, int max_normal = 4, int grid_bits = 10);

// The plane rounded to the grid: scaled so its largest normal coefficient is
// ±K, normal coefficients rounded to integers, offset rounded to a multiple of
// grid.unit. Not unit-normal (the predicates do not need it). Throws
// Error{InvalidInput} for a non-finite plane or a zero normal, Error{Usage}
// when the offset needs more than 2^53 units (the grid is too fine for a
// plane that far from the origin).
Plane quantize(const Plane& plane, const QuantizeGrid& grid);

// Sorts planes into one order that depends only on their coefficients, by a
// hash of their bits (-0 as +0; ties by the coefficients): the same planes
// given in any order are cut in the same order. Decision: a hash, not the
// coefficients' own order, which puts a smooth hull's nearly parallel
// neighbours one after the other, so each cut makes slivers along the edges
// the one before made (decompose.cpp's hullPart measures what that costs).
void sortByCoefficientHash(std::span<Plane> planes);

// The volume of the solid below every plane inside `box` (a non-empty box:
// the caller's bound on the solid), computed by halving the box along its
// longest side while more than a few planes cross a cell: a plane with the
// whole cell below it is dropped there, one with the whole cell above it
// empties it (both decided with a bound on the rounding of n·x + d), and a
// cell crossed by at most 32 planes (or 24 halvings deep) is clipped exactly
// (clip, no sliver policy). The cells' volumes are summed in one order, so
// the result does not depend on threads. Cost: about the planes crossing
// each cell, not the product of the planes and the solid's size that
// convexFromPlanes pays on thousands of planes. Throws as clip does for a
// plane with a non-finite coefficient.
double volumeBelowPlanes(std::span<const Plane> planes, const Aabb& box);

// The volume of a ∩ b. Through the dual (slide 37's duality, as
// simplify-hull's plane budget): from a point c inside both (the mean of the
// corners of each inside the other, and of the middles of each edge's
// stretch inside the other, by 1e-9 of the diagonal of the box the two boxes
// share; checked against every plane), each plane n·x + d <= 0 of either becomes the
// point n / -(n·c + d); the exact hull of those points has a facet for each
// corner of a ∩ b (its corner c - m / e for the facet's plane m·y + e = 0),
// and the volume is that of the exact hull of the corners. Two hulls: about
// n log n for n planes, where clipping one polytope by the other's planes
// copies the polytope at each cut (n² on thousands of planes). Accurate to
// the rounding of the corners (about 1e-12 of the volume; not exact as the
// clips are). Where that gives no c inside both or the dual is flat: 0 when
// a face plane of one has every corner of the other on or above it within
// the margin (two hulls of a split, meeting on their cut plane), else
// volumeBelowPlanes on both sets of planes inside the shared box. 0 when the
// boxes share no interior.
double intersectionVolume(const ConvexPolyhedron& a, const ConvexPolyhedron& b);

// The least distance between two distinct corners of planes all quantised on
// `grid`: unit / (36 K⁶) (in mesh units). A sliver tolerance below it never
// sets a cut aside.
double cornerSeparation(const QuantizeGrid& grid);

}  // namespace solidkit
