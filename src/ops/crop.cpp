#include "ops/crop.h"

#include <cmath>

#include "core/convex/halfspace.h"
#include "core/convex/hull.h"
#include "core/convex/simplify_hull.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"

namespace solidkit::ops {
namespace {

double volumeOf(const Mesh& m, int threads = 1) { return signedVolume(m.positions, m.triangles, threads); }

// A quick test before the hull: false when some vertex is above the plane of
// one of 64 triangles picked over the mesh by more than `tol` (a convex
// surface has none). Vertex by vertex against all 64 planes, so that a
// non-convex mesh is told within its first vertices and a large mesh does not
// pay for a hull it will not use.
bool mayBeConvex(const Mesh& m, double tol) {
    struct Test {
        Vec3 a, normal;
        double slack;
    };
    std::vector<Test> tests;
    // Spread by a multiplicative hash, not a stride: a regular mesh (a torus's
    // rings) can put every strided sample on its convex part.
    const size_t n = m.triangles.size();
    for (uint64_t i = 0; i < 64 && n > 0; ++i) {
        const Triangle& tri = m.triangles[(i * 0x9E3779B97F4A7C15ull) % n];
        const Vec3 a = m.positions[tri[0]];
        const Vec3 normal = cross(m.positions[tri[1]] - a, m.positions[tri[2]] - a);
        const double len = length(normal);
        if (len > 0) tests.push_back({a, normal, tol * len});
    }
    for (const Vec3& p : m.positions)
        for (const Test& t : tests)
            if (dot(t.normal, p - t.a) > t.slack) return false;
    return true;
}

// One piece of the output: a closed mesh (its surface and its cap) and its name.
struct Piece {
    std::string name;
    std::string side;  // "below", "above" (or "removed" when subtracting)
    Mesh mesh;
};

// The output: every piece, its parts renamed "<piece>" (or "<piece>.<input
// part>") and "<piece>.cap".
Mesh assemble(std::vector<Piece>& pieces, const Mesh& input, const std::string& cap_name) {
    Mesh out;
    for (Piece& p : pieces) {
        Mesh& m = p.mesh;
        if (!m.hasParts()) {
            m.parts = {Part{""}};
            m.triangle_parts.assign(m.triangles.size(), 0);
        }
        for (Part& part : m.parts) {
            if (part.name == cap_name)
                part.name = p.name + ".cap";
            else
                part.name = input.hasParts() ? p.name + "." + part.name : p.name;
        }
        append(out, m);
    }
    return out;
}

}  // namespace

std::vector<Plane> boxPlanes(Vec3 lo, Vec3 hi, Caller caller) {
    std::vector<Plane> planes;
    for (int k = 0; k < 3; ++k) {
        if (!(lo[k] < hi[k]))
            throw Error(Errc::Usage, option(caller, "box") +
                                         ": the low corner is not below the high one on every axis; give x0 < x1, y0 < y1, z0 < z1");
        Vec3 n{};
        n[k] = 1;
        planes.push_back(Plane{n, -hi[k]});  // x_k <= hi
        n[k] = -1;
        planes.push_back(Plane{n, lo[k]});   // x_k >= lo
    }
    return planes;
}

std::vector<Plane> convexPlanes(const Mesh& convex, const std::string& subject, std::vector<std::string>& warnings) {
    const ConvexHull hull = convexHull(convex.positions);
    if (!convex.triangles.empty()) {
        const double mesh_volume = signedVolume(convex.positions, convex.triangles);
        const double hull_volume = volume(hull.polyhedron);
        if (std::fabs(hull_volume - mesh_volume) > 1e-9 * std::fabs(hull_volume))
            warnings.push_back(subject + ": not convex (its volume is " + std::to_string(mesh_volume) + ", its hull's " +
                               std::to_string(hull_volume) + "); its convex hull is used");
    }
    return hull.polyhedron.planes;
}

CropResult cropMesh(Mesh mesh, const CropRequest& request) {
    if (request.planes.empty())
        throw Error(Errc::Usage, "crop: nothing to cut by; give " + option(request.caller, "plane") + ", " + option(request.caller, "box") +
                                     ", " + option(request.caller, "with") + " or " + option(request.caller, "subtract"));
    if (request.keep != "below" && request.keep != "above" && request.keep != "both")
        throw Error(Errc::Usage, option(request.caller, "keep") + " " + request.keep + ": give below, above or both");
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, "no triangles: a crop cuts a surface; give a mesh, not a point cloud");
    CropResult result;
    std::vector<std::string>& warnings = result.warnings;
    std::vector<Plane> planes = request.planes;
    const double tol = absoluteTolerance(bounds(mesh), request.weld_rel);
    const int threads = request.threads;

    // Closed in: judged after the weld, as `check` judges it; the weld's
    // positions are then made exact (each vertex moved onto its weld
    // representative, at most the tolerance), so that the cut, which works on
    // exact points, sees the surface closed too.
    // note: exactly equal positions are tried first, which is all the cut
    // needs and cheaper than the weld at the tolerance (tried second).
    // note: the edge facts alone (on every thread), not solidSurface, whose
    // welded copy and volume the crop does not use.
    Weld weld = weldPositions(mesh.positions, 0, threads);
    EdgeFacts edges = analyzeEdges(mesh.triangles, weld, threads);
    if (!(edges.closed && edges.consistently_oriented) && tol > 0) {
        weld = weldPositions(mesh.positions, tol);
        edges = analyzeEdges(mesh.triangles, weld, threads);
    }
    const bool closed_in = edges.closed && edges.consistently_oriented;
    if (!closed_in && !request.allow_open)
        throw Error(Errc::Geometry,
                    "not a closed, consistently oriented surface (" +
                        surfaceFaults(edges, edges.consistently_oriented ? 0 : countFlippedTriangles(mesh.triangles, weld)).counts +
                        "); a crop caps a solid: close it (solidkit check says where), or pass " + flagSet(request.caller, "allow_open") +
                        " to cut the surface without caps");
    size_t snapped = 0;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3 r = mesh.positions[weld.representative[i]];
        if (!(mesh.positions[i] == r)) mesh.positions[i] = r, ++snapped;
    }
    if (!closed_in)
        warnings.push_back("not a closed surface (" + std::to_string(edges.boundary_edges) +
                           " boundary edges); cut without caps (" + flagSet(request.caller, "allow_open") + "): the pieces are open");

    // quantize: every plane on one grid over the input's box (halfspace.h).
    if (request.quantize > 0) {
        const QuantizeGrid grid = quantizeGrid(bounds(mesh), request.quantize);
        for (Plane& p : planes) p = quantize(p, grid);
    }

    CutOptions cut_options;
    cut_options.caps = closed_in;
    cut_options.cap_uv_scale = request.cap_uv;
    cut_options.threads = threads;
    const bool float32_output = request.float32_output;
    if (float32_output) {
        // The output stores float32: the input is rounded as the writer would
        // round it and the cut's new points are rounded too, so that the
        // pieces verified below are the pieces written.
        for (Vec3& p : mesh.positions) p = roundedToFloat32(p);
        cut_options.float32_positions = true;
    }
    cut_options.snap_distance = cropSnapDistance(mesh, tol, float32_output);
    // The pieces the output holds: the kept side, the removed ones, or both;
    // removed pieces that are not written are not built (their volumes are).
    const bool subtract = request.subtract;
    const bool removed_pieces = subtract || request.keep != "below";
    cut_options.removed_meshes = removed_pieces;
    PlanePolytope solid;
    // The convex path (decision): a convex input that carries nothing but
    // positions (no parts, UVs, normals or skin, which planes cannot hold) is
    // cut as a solid held by its planes (halfspace.h): exact connectivity,
    // convex pieces. Convex: closed, and its volume is its hull's to 1e-12.
    // Only where three faces meet at every corner (a box, a prism): where
    // more do (a sphere's hull), the rounded planes do not meet in one point
    // but in several a rounding apart, which would be written as corners a
    // rounding apart (degenerate triangles, edges that touch) after a clip
    // that costs in proportion to them; such an input takes the mesh path.
    bool convex_path = false;
    if (closed_in && !mesh.hasParts() && !mesh.hasUvs() && !mesh.hasNormals() && !mesh.hasSkin() && mayBeConvex(mesh, tol)) {
        const ConvexHull hull = convexHull(mesh.positions);
        const double hull_volume = volume(hull.polyhedron);
        convex_path = std::fabs(hull_volume - volumeOf(mesh)) <= 1e-12 * hull_volume && maxFacesPerVertex(hull.polyhedron) <= 3;
        if (convex_path) solid = convexFromHull(hull);
    }
    Crop crop = convex_path ? cropConvex(solid, planes, cut_options, cut_options.float32_positions ? 0x1p-22 : kDefaultRelTol)
                            : cropByPlanes(mesh, planes, cut_options);
    if (crop.sliver_cuts > 0)
        warnings.push_back(std::to_string(crop.sliver_cuts) +
                           " cuts would leave corners closer than the tolerance and were set aside (they cut nothing); " +
                           option(request.caller, "quantize") + " avoids them");

    const bool kept_piece = !subtract && request.keep != "above" && !crop.kept.triangles.empty();
    const bool removed_any = !crop.removed_plane.empty();
    if (!removed_any && !subtract) warnings.push_back("the planes do not cut the mesh: it is kept whole");
    if (!kept_piece && (!removed_pieces || !removed_any))
        throw Error(Errc::Geometry, std::string("nothing is left ") +
                                        (subtract ? "of it outside the convex" : request.keep == "above" ? "above the planes" : "below the planes") +
                                        "; check the planes' signs (a plane keeps n.x + d <= 0) or " + option(request.caller, "keep"));

    // What the user receives, verified as written (exactly equal points are
    // one vertex): each piece watertight, every edge used as often each way,
    // and closed. The cut pushes points where a piece would touch itself on
    // a plane off it (a saddle, a valley along the plane: plane_cut.h), so a
    // piece of a closed input that is watertight but not closed is not
    // expected; a warning would say so. Each check, and the volumes of the
    // input and of the kept side, run on the request's threads, one after the other (the
    // removed pieces' volumes come with the crop, summed the same way over
    // each piece): the same numbers on any count.
    // Sides: 0 the kept one, k + 1 the removed piece k (where built).
    std::vector<const Mesh*> sides{&crop.kept};
    for (const Mesh& m : crop.removed) sides.push_back(&m);
    std::vector<size_t> checked;  // the sides that become pieces, in output order
    if (kept_piece) checked.push_back(0);
    if (removed_pieces)
        for (size_t k = 0; k < crop.removed.size(); ++k) checked.push_back(k + 1);
    std::vector<EdgeFacts> side_facts(sides.size());
    std::vector<double> side_volumes{0};
    side_volumes.insert(side_volumes.end(), crop.removed_volumes.begin(), crop.removed_volumes.end());
    double input_volume = 0;
    for (const size_t s : checked)
        side_facts[s] = analyzeEdges(sides[s]->triangles, weldPositions(sides[s]->positions, 0, threads), threads);
    input_volume = volumeOf(mesh, threads);
    side_volumes[0] = volumeOf(crop.kept, threads);
    const double kept_volume = side_volumes[0];
    double removed_volume = 0;
    for (const double v : crop.removed_volumes) removed_volume += v;

    std::vector<Piece> pieces;
    std::vector<EdgeFacts> piece_facts;
    std::vector<double> piece_volumes;
    for (const size_t s : checked) {
        piece_facts.push_back(side_facts[s]);
        piece_volumes.push_back(side_volumes[s]);
        if (s == 0) {
            pieces.push_back({"below", "below", std::move(crop.kept)});
            continue;
        }
        const std::string side = subtract ? "removed" : "above";
        const bool one = crop.removed.size() == 1 && !subtract;
        pieces.push_back({one ? side : (subtract ? "piece" : side) + "." + std::to_string(s), subtract ? "difference" : side,
                          std::move(crop.removed[s - 1])});
    }
    io::Json pieces_json = io::Json::array();
    bool all_closed = true, all_watertight = true;
    for (size_t k = 0; k < pieces.size(); ++k) {
        const Piece& p = pieces[k];
        const EdgeFacts& e = piece_facts[k];
        const bool closed = e.closed && e.consistently_oriented;
        all_closed = all_closed && closed;
        all_watertight = all_watertight && e.watertight;
        if (e.watertight && !closed)
            warnings.push_back(p.name + ": touches itself at " + std::to_string(e.nonmanifold_edges) +
                               " edges (watertight, but not manifold there); please report this input");
        pieces_json.push_back(io::Json{{"name", p.name}, {"side", p.side}, {"volume", piece_volumes[k]},
                                       {"triangles", p.mesh.triangles.size()}, {"closed", closed}, {"watertight", e.watertight}});
    }
    if (closed_in && !all_watertight)
        throw Error(Errc::Internal, "a piece of the cut is not watertight although the input is closed; please report this input");

    result.output = assemble(pieces, mesh, cut_options.cap_part);
    const Mesh& output = result.output;
    io::Json& out = result.report;
    out["keep"] = subtract ? "difference" : request.keep;
    out["input_volume"] = input_volume;
    out["input_triangles"] = mesh.triangles.size();
    out["input_closed"] = closed_in;
    out["path"] = convex_path ? "convex" : "mesh";
    out["sliver_cuts"] = crop.sliver_cuts;
    out["vertices_welded"] = snapped;
    out["vertices_moved_near_planes"] = crop.vertices_snapped;
    out["volume_kept"] = kept_volume;
    out["volume_removed"] = removed_volume;
    out["closed"] = all_closed;
    out["watertight"] = all_watertight;
    out["triangles"] = output.triangles.size();
    io::Json planes_json = io::Json::array();
    for (size_t i = 0; i < planes.size(); ++i) {
        const CapStats& c = crop.caps[i];
        planes_json.push_back(io::Json{{"plane", planeJson(planes[i])},
                                       {"loops", c.loops},
                                       {"cap_area", c.area},
                                       {"cap_triangles", c.triangles}});
    }
    out["planes"] = std::move(planes_json);
    out["pieces"] = std::move(pieces_json);
    if (request.details) {
        io::Json parts = io::Json::array();
        std::vector<size_t> count(output.parts.size(), 0);
        for (uint32_t p : output.triangle_parts) ++count[p];
        for (size_t p = 0; p < output.parts.size(); ++p) parts.push_back(io::Json{{"name", output.parts[p].name}, {"triangles", count[p]}});
        out["parts"] = std::move(parts);
    }
    return result;
}

}  // namespace solidkit::ops
