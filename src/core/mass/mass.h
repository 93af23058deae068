// Mass properties of the solid bounded by a closed triangle mesh: volume,
// centre of mass, second moment (covariance) and inertia tensor, and the
// principal frame (the talk Interaction With 3D Geometry, slides 41-56).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/mesh/mesh.h"

namespace solidkit {

// Integrals over the solid, for density 1.
struct VolumeIntegrals {
    double volume = 0;     // signed: negative when the surface faces inward
    double unsigned_sum = 0;  // Σ |signed tetrahedron volume|: the scale of the cancellation in `volume`
    double area = 0;          // surface area of the triangles (integrateVolume computes it in the same pass)
    Vec3 center_of_mass;   // undefined (zero) when volume == 0
    Mat3 covariance;       // ∫ (x - c)(x - c)ᵀ dV about the centre of mass
};

// Integrates the solid bounded by `triangles` (counter-clockwise from outside)
// as signed tetrahedra from a reference point near the mesh (the centre of the
// bounding box of the used vertices), with compensated sums, so the result does
// not depend on where the mesh sits: moving it 1e6 units changes nothing but
// the centre of mass, by the move. Degenerate triangles contribute nothing.
// The result is meaningful for closed, consistently oriented surfaces; for
// others it is the integral of the signed tetrahedra all the same. The
// triangles are summed in fixed runs, on up to `threads` at once (0: one per
// core): the same bits on any count.
VolumeIntegrals integrateVolume(std::span<const Vec3> positions, std::span<const Triangle> triangles, int threads = 1);

// The signed volume alone, from integrateVolume's reference point, at a
// fraction of its cost: for reports that need no moments. The same runs and
// sums as integrateVolume's, so the same number as its `volume`.
double signedVolume(std::span<const Vec3> positions, std::span<const Triangle> triangles, int threads = 1);

// The signed volume of two triangle lists taken as one surface, `a` over
// `positions_a` and then `b` over `positions_b`: the same number as
// signedVolume of the mesh that joins them in that order (the same reference
// point and sums), without building it.
double signedVolume(std::span<const Vec3> positions_a, std::span<const Triangle> a, std::span<const Vec3> positions_b,
                    std::span<const Triangle> b, int threads = 1);

// Raw moments about a reference point r (density 1): volume, first moment
// ∫ (x - r) dV and the second moments ∫ (x - r)(x - r)ᵀ dV as xx yy zz xy xz yz.
struct RawMoments {
    Vec3 reference;
    double volume = 0;
    Vec3 first;
    std::array<double, 6> second{};
};

// Centre of mass and covariance about it from raw moments (c = r + M₁/V,
// C = C_r - V (c - r)(c - r)ᵀ). Zero volume gives zero integrals.
VolumeIntegrals integralsFromMoments(const RawMoments& moments);

// Inertia tensor about the centre of mass from the covariance: trace(C)·I - C.
Mat3 inertiaFromCovariance(const Mat3& covariance);

// Principal frame of an inertia tensor: moments ascending, axes as the columns
// of a proper rotation R (det +1) with Rᵀ·I·R diagonal, and R as a unit quaternion.
struct PrincipalFrame {
    Vec3 moments;
    Mat3 axes;
    Quat rotation;
};
PrincipalFrame principalFrame(const Mat3& inertia);

// Unit quaternion of a proper rotation matrix (Shepperd's method), w >= 0.
Quat quaternionFromRotation(const Mat3& r);

// True when `integrals.volume` is zero up to the rounding of its own sum: the
// surface encloses nothing (a flat or doubled-over mesh).
bool enclosesNoVolume(const VolumeIntegrals& integrals);

// The same integrals for the surface with every triangle's winding reversed.
VolumeIntegrals reversed(const VolumeIntegrals& integrals);

// Mass properties of a body of uniform density.
struct MassProperties {
    double volume = 0;      // mesh units³
    double area = 0;        // mesh units²
    double density = 1;     // mass per unit volume
    double mass = 0;        // density × volume
    Vec3 center_of_mass;
    Mat3 covariance;        // density × ∫ (x - c)(x - c)ᵀ dV: mass × length²
    Mat3 inertia;           // about the centre of mass, world axes: mass × length²
};

// Mass properties of the solid bounded by `triangles` at `density`. An
// inside-out surface (negative signed volume) is reversed: its properties are
// those of the solid, and `outward` says it was reversed. Throws
// Error{Geometry} when the surface encloses no volume (enclosesNoVolume).
// `threads` as integrateVolume's.
struct SolidMass {
    MassProperties properties;
    bool outward = true;
};
SolidMass solidMassProperties(std::span<const Vec3> positions, std::span<const Triangle> triangles, double density,
                              int threads = 1);

// Scales density-1 integrals to `density`.
MassProperties massProperties(const VolumeIntegrals& integrals, double area, double density);

// The same body at another density: mass, covariance and inertia scale with it.
MassProperties withDensity(const MassProperties& p, double density);

// The body made of all `parts`: masses and first moments add, and each part's
// covariance is moved to the combined centre of mass by the parallel-axis rule
// (C + m·d·dᵀ). Densities may differ; the result's density is mass / volume.
MassProperties combine(std::span<const MassProperties> parts);

}  // namespace solidkit
