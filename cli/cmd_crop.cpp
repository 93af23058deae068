// solidkit crop: cut a closed mesh by planes, a box, or a convex mesh, with
// closed caps; or subtract a convex mesh as closed pieces (docs/crop.md).
#include <algorithm>
#include <cmath>
#include <memory>

#include "command.h"
#include "core/base/tolerance.h"
#include "core/convex/halfspace.h"
#include "core/convex/hull.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "io/file_guard.h"

namespace solidkit::cli {
namespace {

struct CropCommandOptions {
    InputOptions input;
    std::string output;         // empty: report only
    std::string output_format;  // empty: from the output's extension
    bool ascii = false;
    std::vector<std::string> planes;  // nx,ny,nz,d each
    std::string box;                  // x0,y0,z0,x1,y1,z1
    std::string keep = "below";
    std::string with;      // a convex mesh to intersect with
    std::string subtract;  // a convex mesh to remove
    bool allow_open = false;
    double cap_uv = 1;
    bool details = false;
    double weld_rel = kDefaultRelTol;
    int threads = 0;
    int quantize = 0;  // K: plane normals rounded to integers in [-K, K] (0: planes as given)
};

// The planes the options name, in order: every --plane, then the box's six.
std::vector<Plane> namedPlanes(const CropCommandOptions& options) {
    std::vector<Plane> planes;
    for (const std::string& text : options.planes) {
        const std::vector<double> v = parseNumbers(text, 4, "--plane", "nx,ny,nz,d (keeps nx*x + ny*y + nz*z + d <= 0)");
        if (v[0] == 0 && v[1] == 0 && v[2] == 0)
            throw Error(Errc::Usage, "--plane " + text + ": the normal is zero; give a nonzero nx,ny,nz");
        planes.push_back(Plane{{v[0], v[1], v[2]}, v[3]});
    }
    if (!options.box.empty()) {
        const std::vector<double> v = parseNumbers(options.box, 6, "--box", "x0,y0,z0,x1,y1,z1 with x0 < x1, y0 < y1, z0 < z1");
        for (int k = 0; k < 3; ++k) {
            if (!(v[k] < v[k + 3]))
                throw Error(Errc::Usage, "--box " + options.box + ": the low corner is not below the high one on every axis; give x0 < x1, y0 < y1, z0 < z1");
            Vec3 n{};
            n[k] = 1;
            planes.push_back(Plane{n, -v[k + 3]});  // x_k <= hi
            n[k] = -1;
            planes.push_back(Plane{n, v[k]});       // x_k >= lo
        }
    }
    return planes;
}

// The outward planes of a convex mesh's hull, read from `path`.
std::vector<Plane> convexPlanes(const std::string& path, std::vector<std::string>& warnings) {
    const io::ReadResult read = readInput(InputOptions{path, ""});
    printWarnings(read.report.warnings);
    const ConvexHull hull = convexHull(read.mesh.positions);
    if (!read.mesh.triangles.empty()) {
        const double mesh_volume = signedVolume(read.mesh.positions, read.mesh.triangles);
        const double hull_volume = volume(hull.polyhedron);
        if (std::fabs(hull_volume - mesh_volume) > 1e-9 * std::fabs(hull_volume))
            warnings.push_back(path + ": not convex (its volume is " + std::to_string(mesh_volume) + ", its hull's " +
                               std::to_string(hull_volume) + "); its convex hull is used");
    }
    return hull.polyhedron.planes;
}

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
    std::string side;  // "below", "above" (or "removed" for --subtract)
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

int runCrop(const CropCommandOptions& options) {
    if (!options.subtract.empty() && (!options.planes.empty() || !options.box.empty() || !options.with.empty()))
        throw Error(Errc::Usage, "--subtract: removes a convex and does not combine with --plane, --box or --with; subtract first, then crop its output");
    if (options.planes.empty() && options.box.empty() && options.with.empty() && options.subtract.empty())
        throw Error(Errc::Usage, "crop: nothing to cut by; give --plane, --box, --with or --subtract");
    const std::string& tool = options.subtract.empty() ? options.with : options.subtract;
    if (!tool.empty() && tool == "-" && options.input.path == "-")
        throw Error(Errc::Usage, "-: the input and the convex cannot both be stdin; give one of them as a file");
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) {
        write = meshWriteOptions(options.output, options.output_format, options.ascii, options.threads);
    }

    std::vector<std::string> warnings;
    std::vector<Plane> planes = namedPlanes(options);
    if (!tool.empty()) {
        const std::vector<Plane> convex = convexPlanes(tool, warnings);
        planes.insert(planes.end(), convex.begin(), convex.end());
    }

    // The input: read last, so that the core's errors from here on name it.
    io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    Mesh& mesh = read.mesh;
    // Refused now rather than after the cut: the one write path refuses it too.
    if (write) io::refuseInputOverwrite(options.output);
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, "no triangles: a crop cuts a surface; give a mesh, not a point cloud");
    const double tol = absoluteTolerance(bounds(mesh), options.weld_rel);

    // Closed in: judged after the weld, as `check` judges it; the weld's
    // positions are then made exact (each vertex moved onto its weld
    // representative, at most the tolerance), so that the cut, which works on
    // exact points, sees the surface closed too.
    // note: exactly equal positions are tried first, which is all the cut
    // needs and cheaper than the weld at the tolerance (tried second).
    // note: the edge facts alone (on every thread), not solidSurface, whose
    // welded copy and volume the crop does not use.
    Weld weld = weldPositions(mesh.positions, 0, options.threads);
    EdgeFacts edges = analyzeEdges(mesh.triangles, weld, options.threads);
    if (!(edges.closed && edges.consistently_oriented) && tol > 0) {
        weld = weldPositions(mesh.positions, tol);
        edges = analyzeEdges(mesh.triangles, weld, options.threads);
    }
    const bool closed_in = edges.closed && edges.consistently_oriented;
    if (!closed_in && !options.allow_open)
        throw Error(Errc::Geometry,
                    "not a closed, consistently oriented surface (" +
                        surfaceFaults(edges, edges.consistently_oriented ? 0 : countFlippedTriangles(mesh.triangles, weld)).counts +
                        "); a crop caps a solid: close it (solidkit check says where), or pass --allow-open to cut the "
                        "surface without caps");
    size_t snapped = 0;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3 r = mesh.positions[weld.representative[i]];
        if (!(mesh.positions[i] == r)) mesh.positions[i] = r, ++snapped;
    }
    if (!closed_in)
        warnings.push_back("not a closed surface (" + std::to_string(edges.boundary_edges) +
                           " boundary edges); cut without caps (--allow-open): the pieces are open");

    // --quantize: every plane on one grid over the input's box (halfspace.h).
    if (options.quantize > 0) {
        const QuantizeGrid grid = quantizeGrid(bounds(mesh), options.quantize);
        for (Plane& p : planes) p = quantize(p, grid);
    }

    CutOptions cut_options;
    cut_options.caps = closed_in;
    cut_options.cap_uv_scale = options.cap_uv;
    cut_options.threads = options.threads;
    const bool float32_output = write && io::storesFloat32(*write->format, *write);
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
    const bool subtract = !options.subtract.empty();
    const bool removed_pieces = subtract || options.keep != "below";
    cut_options.removed_meshes = removed_pieces;
    PlanePolytope solid;
    // The convex path (decision): a convex input that carries nothing but
    // positions (no parts, UVs, normals or skin, which planes cannot hold) is
    // cut as a solid held by its planes (halfspace.h): exact connectivity,
    // convex pieces. Convex: closed, and its volume is its hull's to 1e-12.
    bool convex_path = false;
    if (closed_in && !mesh.hasParts() && !mesh.hasUvs() && !mesh.hasNormals() && !mesh.hasSkin() && mayBeConvex(mesh, tol)) {
        const ConvexHull hull = convexHull(mesh.positions);
        const double hull_volume = volume(hull.polyhedron);
        convex_path = std::fabs(hull_volume - volumeOf(mesh)) <= 1e-12 * hull_volume;
        if (convex_path) solid = convexFromHull(hull);
    }
    Crop crop = convex_path ? cropConvex(solid, planes, cut_options, cut_options.float32_positions ? 0x1p-22 : kDefaultRelTol)
                            : cropByPlanes(mesh, planes, cut_options);
    if (crop.sliver_cuts > 0)
        warnings.push_back(std::to_string(crop.sliver_cuts) +
                           " cuts would leave corners closer than the tolerance and were set aside (they cut nothing); "
                           "--quantize avoids them");

    const bool kept_piece = !subtract && options.keep != "above" && !crop.kept.triangles.empty();
    const bool removed_any = !crop.removed_plane.empty();
    if (!removed_any && !subtract) warnings.push_back("the planes do not cut the mesh: it is kept whole");
    if (!kept_piece && (!removed_pieces || !removed_any))
        throw Error(Errc::Geometry, std::string("nothing is left ") +
                                        (subtract ? "of it outside the convex" : options.keep == "above" ? "above the planes" : "below the planes") +
                                        "; check the planes' signs (a plane keeps n.x + d <= 0) or --keep");

    // What the user receives, verified as written (exactly equal points are
    // one vertex): each piece watertight, every edge used as often each way,
    // and closed. The cut pushes points where a piece would touch itself on
    // a plane off it (a saddle, a valley along the plane: plane_cut.h), so a
    // piece of a closed input that is watertight but not closed is not
    // expected; a warning would say so. Each check, and the volumes of the
    // input and of the kept side, run on --threads, one after the other (the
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
        side_facts[s] = analyzeEdges(sides[s]->triangles, weldPositions(sides[s]->positions, 0, options.threads), options.threads);
    input_volume = volumeOf(mesh, options.threads);
    side_volumes[0] = volumeOf(crop.kept, options.threads);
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

    const Mesh output = assemble(pieces, mesh, cut_options.cap_part);
    io::WriteReport written;
    if (write) {
        written = io::writeMesh(output, options.output, *write);
        for (const std::string& d : written.dropped) warn(std::string(io::formatName(*write->format)) + " cannot hold " + d + ": dropped");
        printWarnings(written.warnings);
    }
    printWarnings(warnings);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("crop");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? io::Json{{"path", options.output}, {"format", io::formatName(written.format)}, {"encoding", written.encoding}}
                          : io::Json(nullptr);
    out["keep"] = subtract ? "difference" : options.keep;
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
        planes_json.push_back(io::Json{{"plane", io::Json::array({planes[i].n.x + 0.0, planes[i].n.y + 0.0, planes[i].n.z + 0.0, planes[i].d + 0.0})},
                                       {"loops", c.loops},
                                       {"cap_area", c.area},
                                       {"cap_triangles", c.triangles}});
    }
    out["planes"] = std::move(planes_json);
    out["pieces"] = std::move(pieces_json);
    if (options.details) {
        io::Json parts = io::Json::array();
        std::vector<size_t> count(output.parts.size(), 0);
        for (uint32_t p : output.triangle_parts) ++count[p];
        for (size_t p = 0; p < output.parts.size(); ++p) parts.push_back(io::Json{{"name", output.parts[p].name}, {"triangles", count[p]}});
        out["parts"] = std::move(parts);
    }
    out["dropped"] = written.dropped;
    out["warnings"] = warnings;
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerCrop(CLI::App& app, Action& action) {
    auto options = std::make_shared<CropCommandOptions>();
    CLI::App* cmd = app.add_subcommand("crop", "Cut a closed mesh by planes, a box or a convex mesh, with closed caps; or subtract a convex");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "output mesh file, or - for stdout (needs --output-format)");
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    cmd->add_option("--plane", options->planes, "nx,ny,nz,d: keep the side where nx*x + ny*y + nz*z + d <= 0 (repeatable)");
    cmd->add_option("--box", options->box, "x0,y0,z0,x1,y1,z1: keep what is inside the box (six planes)");
    cmd->add_option("--keep", options->keep, "below: inside every plane; above: the rest, one piece per plane; both")
        ->check(CLI::IsMember({"below", "above", "both"}))
        ->capture_default_str();
    cmd->add_option("--with", options->with, "a convex mesh: keep what is inside it (its hull's planes)");
    cmd->add_option("--subtract", options->subtract, "a convex mesh: remove it; the rest as closed pieces, one per plane it cuts by");
    cmd->add_flag("--allow-open", options->allow_open, "cut a surface that is not closed, without caps (default: exit 4)");
    cmd->add_option("--cap-uv", options->cap_uv, "cap texture coordinates: plane coordinates divided by this length (mesh units)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_flag("--json", options->details, "also report the output's parts (name and triangles)");
    cmd->add_option("--quantize", options->quantize,
                    "round every plane to integer normals in [-K, K] on one grid (1 to 5: corners can then never be closer than the tolerance)")
        ->check(CLI::Range(1, 5));
    addWeldToleranceOption(*cmd, options->weld_rel);
    addThreadsOption(*cmd, options->threads, "threads for the cut, the checks, the volumes and writing");
    cmd->footer(helpFooter("solidkit crop statue.glb -o base.glb --plane 0,0,1,-0.1"));
    cmd->callback([options, &action] { action = [options] { return runCrop(*options); }; });
}

}  // namespace solidkit::cli
