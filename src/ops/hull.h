// `hull` and `simplify-hull` on points in memory: the verified hull, the
// budget a request names (an engine preset, explicit limits), the simplified
// hull with its verification and measured error, and the reports' fields
// (docs/hull.md, docs/simplify-hull.md). The commands write the hulls; the
// Python module returns them as arrays.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "core/convex/hull.h"
#include "core/convex/simplify_hull.h"
#include "ops/common.h"

namespace solidkit::ops {

// "points", "vertices", "faces", "planes", "triangles", "volume", "area",
// "tolerance", "max_outside_distance", "max_outside_distance_rel"; with
// `details`, "vertex_sources", "face_planes" and (triangles only)
// "triangle_planes". `polygons`: faces counted as the convex polygons, not
// their triangles.
io::Json hullReport(const VerifiedHull& h, size_t points, bool polygons, bool details);

// A hull's corners and planes into a report's entry j (decompose --json):
// "corners" [[x, y, z], ...] and "hull_planes" [[nx, ny, nz, d], ...] (outward).
void addHullDetails(io::Json& j, const ConvexPolyhedron& c);

// The per-hull limits of an engine preset and a vertex limit (the smaller
// where both give one): decompose's. Throws Error{Usage} for an unknown
// preset and for fewer than 4 vertices.
HullBudget hullBudgetFor(const std::string& preset, std::optional<size_t> max_vertices, std::string_view vertices_option,
                         Caller caller);

struct SimplifyRequest {
    std::optional<size_t> max_vertices, max_planes, max_faces_per_vertex;
    std::optional<double> max_error_rel;  // fraction of the bounding-box diagonal
    std::string mode;    // "inner", "outer"; empty: inner, or outer when only a plane budget is given
    std::string preset;  // "", "physx", "physx-gpu", "jolt"
    bool float32_corners = false;  // outer corners pushed past float32 rounding (formats that store float32)
    bool details = false;          // "vertex_sources" (inner) or "plane_sources" (outer)
    Caller caller = Caller::Cli;
};

// The budget and mode the request names. Throws Error{Usage} for limits
// below a hull's minimum, an unknown preset or mode, and no budget at all.
struct SimplifyPlan {
    HullBudget budget;  // max_error still relative (the points' box gives it its length)
    SimplifyMode mode = SimplifyMode::Inner;
};
SimplifyPlan simplifyPlan(const SimplifyRequest& request);

struct SimplifyResult {
    SimplifiedHull result;
    ConvexHull full;
    // "mode", "budget", "unchanged", "points", "vertices", "planes",
    // "max_faces_per_vertex", "triangles", "volume", "full_hull",
    // "max_outside_distance", ("corners"), "hausdorff", (details).
    io::Json report;
};

// The simplified hull of the points, verified: the limits hold, and in outer
// mode every point is inside the exact hull of the result's corners (what a
// writer receives). A failure is solidkit's bug: Error{Internal}.
SimplifyResult simplifyHullOf(std::span<const Vec3> points, const SimplifyRequest& request);

}  // namespace solidkit::ops
