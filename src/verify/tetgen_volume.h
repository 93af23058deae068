// The TetGen cross-check for mass properties: an independent route to the same
// integrals, through a tetrahedral mesh of the solid instead of surface formulas.
// TetGen (AGPL-3.0; README "Licence") is called from its own module,
// tetgen_plugin.cpp, loaded only when the cross-check runs.
#pragma once

#include <cstddef>
#include <vector>

#include "core/mass/mass.h"
#include "core/mesh/mesh.h"

namespace solidkit::verify {

struct TetgenVolume {
    VolumeIntegrals integrals;   // density 1, over TetGen's tetrahedra
    size_t tetrahedra = 0;
    size_t steiner_points = 0;   // points TetGen added
    bool surface_preserved = false;  // true: the tetrahedra tile exactly the input surface ("Y")
};

struct TetgenOptions {
    double weld_tolerance = 0;   // mesh units: positions closer than this are merged first
    double timeout_s = 60;       // per TetGen run; it runs in a child process
};

// Tetrahedralizes the solid bounded by `mesh` with TetGen, as a piecewise-linear
// complex without quality refinement, keeping the surface unchanged ("pYzQ") or,
// where that fails or runs out of time, allowing Steiner points on it ("pzQ"),
// and integrates volume,
// centre of mass and covariance over the tetrahedra (each tetrahedron's exact
// moments, compensated sums about a reference point near the mesh). Positions
// closer than `weld_tolerance` are merged first and faces that collapse, or
// repeat another, are left out: TetGen needs a clean surface.
// Throws Error{Geometry} when TetGen rejects the surface or does not finish in
// time; for self-intersections
// the message names up to ten intersecting triangles (indices into
// mesh.triangles), found with TetGen's own check ("d").
TetgenVolume tetgenVolume(const Mesh& mesh, const TetgenOptions& options);

}  // namespace solidkit::verify
