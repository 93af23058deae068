// Contact between two convex polyhedra (the talk Interaction With 3D
// Geometry, slide 24): whether they are apart, touching or overlapping; the
// distance and closest points, or the penetration depth and its normal; and
// the contact manifold, a point, a segment or a convex polygon.
//
// Method (docs/contact.md): GJK (gjk.h) gives the distance of shapes that
// are apart; the separating axis test (sat.h) gives the depth of shapes that
// overlap and the axis of every contact; the manifold is clipped the way
// engines clip it (slide 24): the face of the axis is the reference face,
// the other shape's face most against its normal is the incident face, and
// the incident face is clipped by the reference face's side planes and then
// by its plane. Where the closest features of shapes that are apart are not
// a face (corner to corner, corner to edge, parallel edges), the manifold is
// where the features nearest each other along the normal overlap.
//
// Tolerance: one per pair, rel_tol (1e-9 by default) times the larger of
// the two posed bounding-box diagonals. Shapes whose distance, or whose
// depth, is within it touch: distance and depth are both 0, so a
// configuration that touches exactly does not jitter between apart and
// overlapping. Corners within it of one another are one manifold point.
#pragma once

#include <optional>
#include <vector>

#include "core/base/math.h"
#include "core/base/tolerance.h"
#include "core/contact/convex_shape.h"
#include "core/contact/gjk.h"
#include "core/contact/sat.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct ContactManifold {
    enum class Kind { Point, Segment, Polygon };
    Kind kind = Kind::Point;
    // The corners (a polygon's in order about the normal): each midway
    // between the two shapes' surfaces along the normal.
    std::vector<Vec3> points;
    // Each corner's gap along the normal: positive apart, negative
    // overlapping (minus its depth).
    std::vector<double> separations;
};

struct Contact {
    enum class State { Apart, Touching, Overlapping };
    State state = State::Apart;
    double distance = 0;  // Apart: the least distance between the shapes; else 0
    double depth = 0;     // Overlapping: the penetration depth; else 0
    // Unit, from A towards B: the direction of the closest points (Apart),
    // the axis of contact (Touching), or the direction to move B by `depth`
    // to separate it from A (Overlapping).
    Vec3 normal;
    // Apart: the closest points of A and of B. Otherwise the deepest
    // points along the normal: the witness corner and its projection on the
    // reference face, or the nearest points of the two witness edges.
    Vec3 point_a, point_b;
    SatAxis axis;  // the separating axis test's best axis: the witness features
    ContactManifold manifold;
    double tolerance = 0;  // what touching means for this pair, in world units
    int gjk_iterations = 0;
    bool gjk_exhausted = false;  // GJK's iteration limit was reached (reported, never silent)
};

struct ContactOptions {
    double rel_tol = kDefaultRelTol;
};

// The contact of A, placed by pose_a, with B, placed by pose_b. Poses need
// positive determinants: Error{Geometry} otherwise (posed()).
Contact contact(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                const ContactOptions& options = {});

// The same for shapes already placed (posed(): each part of a set posed
// once for all its pairs).
Contact contact(const PosedShape& a, const PosedShape& b, const ContactOptions& options = {});

// contact(), unless a support point proves the shapes farther apart than
// `gap` (gjkDistance's apart_beyond, inside the one GJK run contact() makes):
// then nothing. For a broad phase's pairs, most of which are near.
std::optional<Contact> contactWithin(const PosedShape& a, const PosedShape& b, double gap,
                                     const ContactOptions& options = {});

// The pair's tolerance: rel_tol times the larger posed diagonal, each shape's
// diagonal scaled by its pose's largest column length (exact for rigid poses).
double contactTolerance(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                        double rel_tol = kDefaultRelTol);

}  // namespace solidkit
