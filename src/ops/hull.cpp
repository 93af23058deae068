#include "ops/hull.h"

#include <algorithm>

namespace solidkit::ops {
namespace {

// The tighter of two limits, 0 meaning none.
size_t tighter(size_t a, size_t b) { return a == 0 ? b : b == 0 ? a : std::min(a, b); }

io::Json distanceJson(double d, double diag) { return io::Json{{"absolute", d}, {"relative", diag > 0 ? d / diag : 0.0}}; }

io::Json limitJson(size_t limit) { return limit ? io::Json(limit) : io::Json(nullptr); }

HullBudget presetBudget(const std::string& preset, Caller caller) {
    if (preset.empty()) return {};
    const std::optional<HullBudget> budget = engineBudget(preset);
    if (!budget) throw Error(Errc::Usage, option(caller, "preset") + " " + preset + ": not an engine preset; use physx, physx-gpu or jolt");
    return *budget;
}

}  // namespace

io::Json hullReport(const VerifiedHull& h, size_t points, bool polygons, bool details) {
    const ConvexPolyhedron& c = h.hull.polyhedron;
    const std::vector<Triangle> triangles = triangulateFaces(c.boundary);
    io::Json out;
    out["points"] = points;
    out["vertices"] = c.vertices().size();
    out["faces"] = polygons ? c.faceCount() : triangles.size();
    out["planes"] = c.faceCount();
    out["triangles"] = triangles.size();
    out["volume"] = volume(c);
    out["area"] = area(c);
    out["tolerance"] = h.tolerance;
    out["max_outside_distance"] = h.max_outside;
    out["max_outside_distance_rel"] = h.box.diagonal() > 0 ? h.max_outside / h.box.diagonal() : 0.0;
    if (details) {
        out["vertex_sources"] = h.hull.source;
        io::Json planes = io::Json::array();
        for (const Plane& p : c.planes) planes.push_back(planeJson(p));
        out["face_planes"] = std::move(planes);
        if (!polygons) {
            // Which plane each output triangle lies in (triangles come face by face).
            std::vector<uint32_t> plane_of;
            plane_of.reserve(triangles.size());
            for (uint32_t f = 0; f < c.faceCount(); ++f) plane_of.insert(plane_of.end(), c.boundary.face(f).size() - 2, f);
            out["triangle_planes"] = plane_of;
        }
    }
    return out;
}

void addHullDetails(io::Json& j, const ConvexPolyhedron& c) {
    io::Json corners = io::Json::array(), planes = io::Json::array();
    for (const Vec3& x : c.vertices()) corners.push_back(io::Json::array({x.x, x.y, x.z}));
    for (const Plane& p : c.planes) planes.push_back(io::Json::array({p.n.x, p.n.y, p.n.z, p.d}));
    j["corners"] = std::move(corners);
    j["hull_planes"] = std::move(planes);
}

HullBudget hullBudgetFor(const std::string& preset, std::optional<size_t> max_vertices, std::string_view vertices_option,
                         Caller caller) {
    HullBudget budget = presetBudget(preset, caller);
    if (max_vertices) {
        if (*max_vertices < 4)
            throw Error(Errc::Usage, option(caller, vertices_option) + " " + std::to_string(*max_vertices) +
                                         ": a hull has at least 4 vertices; give 4 or more");
        budget.max_vertices = tighter(budget.max_vertices, *max_vertices);
    }
    return budget;
}

SimplifyPlan simplifyPlan(const SimplifyRequest& request) {
    const Caller caller = request.caller;
    SimplifyPlan plan;
    HullBudget& budget = plan.budget;
    budget = hullBudgetFor(request.preset, request.max_vertices, "max_vertices", caller);
    if (request.max_planes) {
        if (*request.max_planes < 4)
            throw Error(Errc::Usage, option(caller, "max_planes") + " " + std::to_string(*request.max_planes) +
                                         ": a hull has at least 4 planes; give 4 or more");
        budget.max_planes = tighter(budget.max_planes, *request.max_planes);
    }
    if (request.max_faces_per_vertex) {
        if (*request.max_faces_per_vertex < 3)
            throw Error(Errc::Usage, option(caller, "max_faces_per_vertex") + " " + std::to_string(*request.max_faces_per_vertex) +
                                         ": at least 3 planes meet at a corner; give 3 or more");
        budget.max_faces_per_vertex = tighter(budget.max_faces_per_vertex, *request.max_faces_per_vertex);
    }
    if (request.max_error_rel && !(*request.max_error_rel >= 0 && *request.max_error_rel <= 1))
        throw Error(Errc::Usage, option(caller, "max_error") + " " + std::to_string(*request.max_error_rel) +
                                     ": give a fraction of the bounding-box diagonal from 0 to 1");
    if (budget.max_vertices == 0 && budget.max_planes == 0 && budget.max_faces_per_vertex == 0 && !request.max_error_rel)
        throw Error(Errc::Usage, "simplify-hull: no budget given; give " + option(caller, "max_vertices") + ", " +
                                     option(caller, "max_planes") + ", " + option(caller, "max_error") + " or " +
                                     option(caller, "preset"));
    if (!request.mode.empty() && request.mode != "inner" && request.mode != "outer")
        throw Error(Errc::Usage, option(caller, "mode") + " " + request.mode + ": not a mode; give inner or outer");
    const bool planes_only = request.max_planes && !request.max_vertices && request.preset.empty();
    plan.mode = request.mode == "outer" || (request.mode.empty() && planes_only) ? SimplifyMode::Outer : SimplifyMode::Inner;
    return plan;
}

SimplifyResult simplifyHullOf(std::span<const Vec3> points, const SimplifyRequest& request) {
    const SimplifyPlan plan = simplifyPlan(request);
    HullBudget budget = plan.budget;
    const SimplifyMode mode = plan.mode;
    Aabb box;
    for (const Vec3& p : points) box.grow(p);
    const double diag = box.diagonal();
    if (request.max_error_rel) budget.max_error = *request.max_error_rel * diag;

    // note: not an aggregate initialiser around convexHull, which throws for
    // flat input: GCC 12.2 then destroys an earlier member twice when its
    // default member initialiser allocates (PolygonMesh's face_offsets{0}):
    // a double free, seen here and reproduced in a ten-line program.
    SimplifyResult out;
    out.full = convexHull(points);
    const ConvexHull& full = out.full;
    SimplifyOptions simplify;
    simplify.float32_corners = request.float32_corners;
    out.result = simplifyHull(full, mode, budget, simplify);
    const SimplifiedHull& result = out.result;
    const ConvexPolyhedron& c = result.polyhedron;

    // Verification: the limits hold, and in outer mode every input point is
    // inside what is written: the exact hull of the written corners (the
    // copied planes would prove nothing). It is enough to test the full
    // hull's corners, which are input points whose exact hull holds every
    // other. A failure is solidkit's bug.
    const size_t per_vertex = maxFacesPerVertex(c);
    if ((budget.max_vertices && c.vertices().size() > budget.max_vertices) || (budget.max_planes && c.faceCount() > budget.max_planes) ||
        (budget.max_faces_per_vertex && per_vertex > budget.max_faces_per_vertex))
        throw Error(Errc::Internal, "the simplified hull breaks its budget; please report this input");
    if (mode == SimplifyMode::Outer) {
        const ConvexHull written = convexHull(c.vertices());
        if (countOutside(written.polyhedron, full.polyhedron.vertices()) > 0)
            throw Error(Errc::Internal, "an input point is " + std::to_string(maxOutsideDistance(written.polyhedron, points)) +
                                            " outside the written outer hull; please report this input");
    }
    const HullDistances d = hullDistances(c, full.polyhedron);

    io::Json& r = out.report;
    r["mode"] = mode == SimplifyMode::Inner ? "inner" : "outer";
    r["budget"] = io::Json{{"max_vertices", limitJson(budget.max_vertices)},
                           {"max_planes", limitJson(budget.max_planes)},
                           {"max_faces_per_vertex", limitJson(budget.max_faces_per_vertex)},
                           {"max_error", request.max_error_rel ? distanceJson(budget.max_error, diag) : io::Json(nullptr)},
                           {"preset", request.preset.empty() ? io::Json(nullptr) : io::Json(request.preset)}};
    r["unchanged"] = result.unchanged;
    r["points"] = points.size();
    r["vertices"] = c.vertices().size();
    r["planes"] = c.faceCount();
    r["max_faces_per_vertex"] = per_vertex;
    r["triangles"] = c.boundary.corners.size() - 2 * c.faceCount();  // a fan per face
    r["volume"] = volume(c);
    r["full_hull"] = io::Json{{"vertices", full.polyhedron.vertices().size()}, {"planes", full.polyhedron.faceCount()},
                              {"volume", volume(full.polyhedron)}};
    r["max_outside_distance"] = distanceJson(mode == SimplifyMode::Outer ? 0.0 : d.full_to_result, diag);  // outer: proved 0 above
    if (mode == SimplifyMode::Outer)
        r["corners"] = io::Json{{"merged", result.corners_merged},
                                {"max_push", distanceJson(result.max_corner_push, diag)},
                                {"sliver_cuts", result.sliver_cuts}};
    r["hausdorff"] = io::Json{{"full_to_result", distanceJson(d.full_to_result, diag)},
                              {"result_to_full", distanceJson(d.result_to_full, diag)}};
    if (request.details) {
        if (mode == SimplifyMode::Inner) r["vertex_sources"] = result.vertex_source;
        else r["plane_sources"] = result.plane_source;
    }
    return out;
}

}  // namespace solidkit::ops
