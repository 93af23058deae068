// Point containment by the generalized winding number (Jacobson, Kavan and
// Sorkine-Hornung 2013; fast evaluation after Barill, Dickson, Schmidt, Levin and
// Jacobson 2018, "Fast winding numbers for soups and clouds"), and the distance
// from a point to the surface. Works on open meshes and triangle soups: the
// winding number is 1 inside a closed outward surface, 0 outside, and
// fractional where holes let the outside in.
#pragma once

#include <span>
#include <vector>

#include "core/mesh/mesh.h"
#include "core/spatial/triangle_tree.h"

namespace solidkit {

struct WindingOptions {
    // A tree node is replaced by its far-field expansion (second order: its
    // area-weighted normal at its area-weighted centre, and the first moment of
    // the normals about it) when the point is farther than beta × the node's
    // radius from that centre; larger is more accurate and slower, infinity is
    // exact (every triangle's solid angle). Barill et al. use 2. Leaves are
    // always summed exactly.
    double beta = 2.0;
};

class WindingNumber {
public:
    WindingNumber(std::span<const Vec3> positions, std::span<const Triangle> triangles, const WindingOptions& options = {});

    // Σ solid angle / 4π over the triangles (near ones exactly, by the
    // van Oosterom-Strackee formula; far clusters by their expansion).
    double at(Vec3 q) const;

    // Distance from q to the nearest point of any triangle (infinity for no
    // triangles); the search stops early once it is certain to exceed `limit`
    // (then the result is some value > limit).
    double distance(Vec3 q, double limit = std::numeric_limits<double>::infinity()) const;

private:
    struct Dipole {
        Vec3 centre;    // area-weighted centroid of the node's triangles
        Vec3 normal;    // Σ area × unit normal (= Σ ½ (b - a) × (c - a))
        Mat3 moment;    // Σ area × normal ⊗ (triangle centroid - centre): the second-order term
        double radius;  // largest distance from centre to a corner in the node
    };
    struct Packed {
        Vec3 a, b, c;
    };
    // The corners by slot (tree order), in float when every one is exactly a
    // float (cornersAreFloats: the same doubles back, half the memory), else
    // in double.
    struct FloatPacked {
        float p[9];
    };
    Packed corners(uint32_t slot) const {
        if (!float_corners_) return tri_[slot];
        const float* p = float_tri_[slot].p;
        return {{p[0], p[1], p[2]}, {p[3], p[4], p[5]}, {p[6], p[7], p[8]}};
    }
    bool float_corners_ = true;
    std::vector<FloatPacked> float_tri_;
    std::vector<Packed> tri_;
    std::vector<Dipole> dipole_;  // by tree node
    TriangleTree tree_;
    double beta_;
};

}  // namespace solidkit
