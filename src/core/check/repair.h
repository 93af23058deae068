// Repairs that need no guess at geometry (`check --fix`): weld coincident
// vertices, drop degenerate and duplicate triangles, and orient each connected
// piece consistently and, where it is closed, outward. Holes, non-manifold
// edges, T-junctions and self-intersections are left as they are: closing or
// separating them means inventing surface.
#pragma once

#include <cstddef>

#include "core/mesh/mesh.h"

namespace solidkit {

struct RepairReport {
    size_t vertices_welded = 0;        // vertices merged onto another (then dropped if unused)
    size_t degenerate_dropped = 0;     // triangles with welded or exactly collinear corners
    size_t duplicates_dropped = 0;     // later copies of a triangle on the same three vertices, either winding
    size_t triangles_flipped = 0;      // wound the other way in the result than in the input
    size_t components_reversed = 0;    // closed components turned outward
    size_t nonorientable_pieces = 0;   // pieces with no consistent orientation (a Möbius band): left as they were
};

struct RepairResult {
    Mesh mesh;  // positions and triangles only: welding merges vertices, so per-vertex attributes are not kept
    RepairReport report;
};

// The repaired mesh. `weld_tolerance` in mesh units, as for checkSolid.
RepairResult repairMesh(const Mesh& mesh, double weld_tolerance);

}  // namespace solidkit
