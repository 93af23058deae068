// Soft bodies made from a mesh (the talk Interaction With 3D Geometry,
// slide 60): point masses on springs, either on the mesh itself (a point per
// welded vertex, springs on its edges and, for bending, across each edge
// between the two triangles' far corners) or on a cube lattice that fills
// the mesh and carries it ("the topology can differ from the visual mesh"):
// each vertex then follows the corners of its lattice cell, by trilinear
// weights.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/mesh/mesh.h"
#include "sim/soft_body.h"

namespace solidkit::sim {

struct SpringOptions {
    double stiffness = 100;     // every spring's k
    double damping = 0.1;       // every spring's c
    double mass = 1;            // the body's total, lumped on its points
    double weld_tolerance = 0;  // mesh bodies: vertices this close (mesh units) are one point
};

// A point per welded vertex (UV seams do not tear), its mass lumped by area
// (a third of each triangle's to each corner, scaled to the total; a point
// on no triangle of any area gets the mean share), a spring per edge, and
// with bending one across each edge used by two triangles, between their
// far corners (when those differ and are not joined by an edge already).
struct MeshBody {
    SoftBody body;
    std::vector<uint32_t> point_of;  // per mesh vertex, its point
    size_t bending = 0;              // the springs across edges
};

// Throws Error{Geometry} when the triangles have no area.
MeshBody meshBody(const Mesh& mesh, bool bending, const SpringOptions& options);

// A cube lattice over the mesh's bounding box: `points` points along its
// longest side (cubic cells of that side over points - 1; the other sides get
// as many cells as cover them, at least one, the lattice centred on the
// box). A cell is kept when its centre is inside the mesh (|winding number|
// above 1/2, so an inward-facing mesh fills too) or a vertex lies in it;
// the body is the kept cells' corners, with the mass lumped by volume (an
// eighth of each kept cell's to each of its corners, scaled to the total),
// and springs on the kept cells' edges, on both diagonals of their faces and
// on their four body diagonals (each once), so that the lattice resists
// shear as well as stretch. Each vertex lies in one kept cell (a vertex on a
// face between cells takes one of them that is inside, where there is one)
// and follows its 8 corners by
// trilinear weights, so that any affine motion of the lattice moves the
// mesh by the same map exactly, and a vertex stays in the hull of its cell's
// corners (above a ground plane that they are above).
struct LatticeBody {
    SoftBody body;
    double spacing = 0;                 // the cells' side
    Vec3 origin;                        // the lattice's lowest corner
    std::array<uint32_t, 3> cells{};    // cells along x, y and z
    size_t kept_cells = 0;
    size_t edge_springs = 0, face_springs = 0, body_springs = 0;
    std::vector<std::array<uint32_t, 8>> carrier;  // per mesh vertex, the points of its cell
    std::vector<std::array<double, 8>> weights;    // and their weights (summing to 1)
};

// Throws Error{Usage} for fewer than 2 points, or so many that the lattice
// would pass 2^31 points; Error{Geometry} for a mesh of no vertices or whose
// box has no extent.
LatticeBody latticeBody(const Mesh& mesh, int points, const SpringOptions& options);

// The mesh's vertices where the lattice's points are now.
std::vector<Vec3> carriedPositions(const LatticeBody& lattice, std::span<const Vec3> points);

}  // namespace solidkit::sim
