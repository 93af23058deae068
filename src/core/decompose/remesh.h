// A closed surface rebuilt from any triangles (open meshes, non-manifold
// ones, soups): the boundary of the solid the generalized winding number says
// they enclose (Jacobson, Kavan and Sorkine-Hornung 2013; query/winding.h),
// extracted by marching tetrahedra on a regular grid, so that `decompose` can
// split what it could not read as a solid. It sits in `decompose` because
// nothing else uses it; it needs only query (the winding number), mesh and
// base.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/decompose/concavity.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct RemeshOptions {
    // Grid step in mesh units (> 0). `decompose` gives half the concavity
    // threshold in mesh units (docs/decompose.md, "Preprocessing").
    double cell = 0;
    // At most this many grid points (decision: 2^22, about 160³: the winding
    // number there takes a few seconds on one core and the grid 32 MiB). Above
    // it the cell grows until the grid fits; RemeshResult::capped says so.
    size_t max_grid_points = size_t{1} << 22;
    // Each crossing vertex is placed by this many bisection steps of the
    // field along its grid edge (its error: the edge / 2^steps); 0 places it
    // by linear interpolation of the two grid values instead, which is wrong
    // by up to half an edge where the winding number jumps at the input
    // surface (measured in docs/decompose.md).
    int refine_steps = 6;
    int threads = 0;  // 0: one per core; the result is the same on any count
    // Build the shell (RemeshResult::shell) without trying the winding
    // number first: for a soup whose triangles share no edge, where |w| >= 1/2
    // marks only the overlaps of loose triangles' solid angles (measured on
    // tests/corpus/soup.stl: 33 components, 762k triangles, of no meaning).
    bool shell_only = false;
};

struct RemeshResult {
    // Closed, manifold and consistently oriented (outward) by construction;
    // empty when the input encloses nothing and has no area.
    Mesh mesh;
    double cell = 0;                      // the step used (mesh units), larger than asked when capped
    std::array<size_t, 3> grid_points{};  // along x, y, z
    bool capped = false;                  // the cell was grown to fit max_grid_points
    // Some input triangles are not near the winding-number solid's surface
    // nor inside it (farther than two cells from it: open sheets such as a mask or a cape,
    // parts thinner than a cell, every triangle of a soup or when nothing is
    // enclosed), so the solid also holds the points within
    // `shell_half_width` (two cells) of those `shell_triangles`. That shell is
    // the one outward offset, and the rebuilt-to-input distance reports it.
    bool shell = false;
    size_t shell_triangles = 0;
    double shell_half_width = 0;
    size_t components = 0;          // closed components kept
    size_t dropped_components = 0;  // components enclosing less than one cell³, dropped
    double volume = 0;              // enclosed by the result (mesh units³)
};

// The solid {p : |w(p)| >= 1/2}, w the generalized winding number of the
// triangles (|w| so that a surface facing inward, w = -1 inside, gives the
// same solid), with a shell around the triangles it misses (above), sampled on the grid over the triangles' bounding box padded by
// two cells; the grid's outer layer counts as outside, so the surface is
// closed. Each cube is split into the six tetrahedra of Kuhn's triangulation
// (one per order of the axes, all sharing the cube's main diagonal), which
// conform across neighbouring cubes, and the zero set of the sign in each
// tetrahedron is one or two triangles: the level set of a piecewise-linear
// field at a non-grid value, so closed and manifold with no case table;
// triangles are oriented with the inside behind them. Components enclosing
// less than cell³ (specks of noise, voids smaller than a cell) are dropped.
// Deterministic, the same bytes on any thread count.
// Throws Error{Errc::Usage} for a cell that is not positive and finite.
RemeshResult rebuildClosedSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                  const RemeshOptions& options);

// How far apart two surfaces are, both ways (mesh units): the largest
// distance from an area-weighted sample of one to the other's nearest
// triangle (concavity.h's samples and distance, `sampling` the counts).
struct SurfaceGap {
    double a_to_b = 0;
    double b_to_a = 0;
    double hausdorff() const { return a_to_b > b_to_a ? a_to_b : b_to_a; }
};
SurfaceGap surfaceGap(std::span<const Vec3> a_positions, std::span<const Triangle> a_triangles,
                      std::span<const Vec3> b_positions, std::span<const Triangle> b_triangles,
                      const ConcavityOptions& sampling, int threads = 0);

}  // namespace solidkit
