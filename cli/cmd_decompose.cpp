// solidkit decompose: approximate convex decomposition of a closed mesh into
// collision hulls (docs/decompose.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "command.h"
#include "convex_output.h"
#include "progress.h"
#include "solid_input.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/convex/hull.h"
#include "core/decompose/bones.h"
#include "core/decompose/decompose.h"
#include "core/decompose/remesh.h"
#include "core/decompose/score.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "io/file_guard.h"

namespace solidkit::cli {
namespace {

struct DecomposeCommandOptions {
    InputOptions input;
    std::string output;         // empty: report only
    std::string output_format;  // empty: from the output's extension
    bool ascii = false;
    double concavity = 0.05;              // CoACD's normalised unit
    std::optional<double> concavity_abs;  // mesh units
    size_t max_hulls = 0;
    std::optional<size_t> max_vertices_per_hull;
    std::string preset;
    double weld_rel = kDefaultRelTol;
    std::string preprocess = "auto";  // auto | on | off
    int threads = 0;
    bool details = false;
    bool by_bones = false;    // one hull per skin joint (runDecomposeByBones)
    double min_weight = 0;    // --by-bones: a vertex's dominant joint's share of its weight, at least
};


// The hull's corners and faces fanned, as one part of the output.
void appendHull(Mesh& out, const ConvexPolyhedron& c, const std::string& name) {
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    const uint32_t part = static_cast<uint32_t>(out.parts.size());
    out.positions.insert(out.positions.end(), c.vertices().begin(), c.vertices().end());
    for (const Triangle& t : triangulateFaces(c.boundary)) {
        out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
        out.triangle_parts.push_back(part);
    }
    out.parts.push_back(Part{name});
}

std::string hullName(size_t i) {
    char name[32];
    std::snprintf(name, sizeof name, "hull_%03zu", i);
    return name;
}

// The per-hull limits --preset and --max-vertices-per-hull ask for (the
// smaller vertex limit where both give one).
HullBudget requestedHullBudget(const DecomposeCommandOptions& options) {
    HullBudget budget;
    if (!options.preset.empty()) {
        // note: CLI11 has already checked the name against the presets' list.
        budget = *engineBudget(options.preset);
    }
    if (options.max_vertices_per_hull) {
        if (*options.max_vertices_per_hull < 4)
            throw Error(Errc::Usage, "--max-vertices-per-hull " + std::to_string(*options.max_vertices_per_hull) +
                                         ": a hull has at least 4 vertices; give 4 or more");
        budget.max_vertices = budget.max_vertices == 0 ? *options.max_vertices_per_hull
                                                       : std::min(budget.max_vertices, *options.max_vertices_per_hull);
    }
    return budget;
}

// ---------------------------------------------------------------------------
// --by-bones: one hull per skin joint (core/decompose/bones.h; docs/decompose.md,
// "--by-bones").
//
// Decisions: glTF/GLB output hangs each hull on its joint's node, in the
// joint's bind space (WriteOptions::part_joints), so a viewer shows the hulls
// in place at rest and an engine attaches each to its bone; every other format
// gets the hulls in model space (the input's positions as read, every node
// transform applied), one part per joint. The report's volumes, corners and
// planes are in bind space whatever the format. Verified on what is written:
// every bound vertex is tested against its joint's written hull.

int runDecomposeByBones(const DecomposeCommandOptions& options) {
    const HullBudget budget = requestedHullBudget(options);
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) write = meshWriteOptions(options.output, options.output_format, options.ascii, options.threads);
    const bool on_joints = write && (*write->format == io::Format::Gltf || *write->format == io::Format::Glb);

    const Clock::time_point start = Clock::now();
    io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    if (write) io::refuseInputOverwrite(options.output);
    const Mesh& mesh = read.mesh;
    if (!mesh.hasSkin() || mesh.skeleton.size() != mesh.joint_names.size() || mesh.skeleton.empty())
        throw Error(Errc::Geometry, "no skin: --by-bones needs a skinned glTF (a mesh with JOINTS_0 and WEIGHTS_0 and "
                                    "the node's skin); decompose it without --by-bones");
    const double read_s = since(start);

    BonesOptions bones_options;
    bones_options.min_weight = options.min_weight;
    bones_options.hull_budget = budget;
    bones_options.float32_corners = on_joints;  // glTF stores float32; corners pushed out past their rounding
    bones_options.threads = options.threads;
    const Clock::time_point t_bones = Clock::now();
    const BoneDecomposition bones = decomposeByBones(mesh, bones_options);
    const double bones_s = since(t_bones);

    // The hulls as written: bind space on joints (glTF), else model space.
    std::vector<ConvexPolyhedron> written_hulls(bones.joints.size());
    Mesh output;
    for (const BoneHull& b : bones.joints) {
        if (!b.hull) continue;
        const SkinJoint& joint = mesh.skeleton[b.joint];
        ConvexPolyhedron h = *b.hull;
        if (!on_joints) {
            const std::optional<AffineMap> to_model = inverse(joint.bind_from_positions);
            if (!to_model)
                throw Error(Errc::Geometry, "joint " + mesh.joint_names[b.joint] +
                                                ": its inverse bind matrix is singular; no model-space hull; write glTF");
            std::vector<Vec3> corners;
            for (const Vec3& x : h.vertices()) corners.push_back(to_model->apply(x));
            SimplifyOptions f32;
            f32.float32_corners = write && io::storesFloat32(*write->format, *write);
            h = f32.float32_corners ? simplifyHull(convexHull(corners), SimplifyMode::Outer, {}, f32).polyhedron
                                    : convexHull(corners).polyhedron;
        }
        appendHull(output, h, mesh.joint_names[b.joint]);
        written_hulls[b.joint] = std::move(h);
    }
    if (output.parts.empty())
        throw Error(Errc::Geometry, "no joint has four or more bound vertices spanning a volume; lower --min-weight");
    io::WriteReport written;
    if (write) {
        if (on_joints) {
            output.joint_names = mesh.joint_names;
            output.skeleton = mesh.skeleton;
            for (const BoneHull& b : bones.joints)
                if (b.hull) write->part_joints.push_back(b.joint);
        }
        write->colour_parts = true;
        written = io::writeMesh(output, options.output, *write);
        for (const std::string& dropped : written.dropped)
            warn(std::string(io::formatName(*write->format)) + " cannot hold " + dropped + ": dropped");
        printWarnings(written.warnings);
    }

    // Every bound vertex against its joint's hull as written, in the space it
    // was written in, within the input's tolerance there.
    const double tol = absoluteTolerance(bounds(mesh), options.weld_rel);
    size_t outside = 0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const std::optional<DominantJoint> d = dominantJoint(mesh.joints[v], mesh.weights[v]);
        if (!d || d->joint >= bones.joints.size() || !(d->share >= options.min_weight) || !bones.joints[d->joint].hull)
            continue;
        const Vec3 p = on_joints ? mesh.skeleton[d->joint].bind_from_positions.apply(mesh.positions[v]) : mesh.positions[v];
        outside += !contains(written_hulls[d->joint], p, tol);
    }
    if (options.output == "-") return kExitOk;

    io::Json joints = io::Json::array(), skipped = io::Json::array();
    size_t total_vertices = 0;
    for (const BoneHull& b : bones.joints) {
        const std::string& name = mesh.joint_names[b.joint];
        if (!b.hull) {
            skipped.push_back(io::Json{{"name", name}, {"vertices", b.vertices}, {"reason", b.skipped}});
            continue;
        }
        const std::optional<uint32_t> parent = mesh.skeleton[b.joint].parent;
        total_vertices += b.hull->vertices().size();
        io::Json j{{"name", name},
                   {"parent", parent ? io::Json(mesh.joint_names[*parent]) : io::Json(nullptr)},
                   {"vertices", b.vertices},
                   {"hull_vertices", b.hull->vertices().size()},
                   {"planes", b.hull->faceCount()},
                   {"volume", volume(*b.hull)},
                   {"simplified", b.simplified}};
        if (options.details) addHullDetails(j, *b.hull);
        joints.push_back(std::move(j));
    }
    io::Json out;
    out["solidkit"] = header("decompose");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? io::Json{{"path", options.output}, {"format", io::formatName(written.format)},
                                     {"encoding", written.encoding}, {"space", on_joints ? "bind" : "model"}}
                          : io::Json(nullptr);
    out["by_bones"] = true;
    out["min_weight"] = options.min_weight;
    out["joint_count"] = bones.joints.size();
    out["hull_count"] = joints.size();
    out["total_vertices"] = total_vertices;
    out["unbound_vertices"] = bones.unbound_vertices;
    out["vertices_outside"] = outside;
    out["joints"] = std::move(joints);
    out["skipped"] = std::move(skipped);
    out["seconds"] = io::Json{{"read", read_s}, {"bones", bones_s}, {"total", since(start)}};
    out["dropped"] = written.dropped;
    out["warnings"] = io::Json::array();
    printJson(out);
    return kExitOk;
}
// --------------------------------------------------------------------------- (end of --by-bones)

int runDecompose(const DecomposeCommandOptions& options) {
    if (options.by_bones) return runDecomposeByBones(options);
    const HullBudget budget = requestedHullBudget(options);
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) {
        write = meshWriteOptions(options.output, options.output_format, options.ascii, options.threads);
        write->colour_parts = true;  // glTF: a colour per hull, so a viewer shows them apart
    }

    const Clock::time_point start = Clock::now();
    io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    // Refused now rather than after the work: the one write path refuses it too.
    if (write) io::refuseInputOverwrite(options.output);
    Mesh& mesh = read.mesh;
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, "no triangles: a decomposition splits a solid; give a closed mesh, not a point cloud");
    const Aabb box = bounds(mesh);
    const double tol = absoluteTolerance(box, options.weld_rel);

    // --preprocess (docs/decompose.md, "Preprocessing"): the input as it is
    // when it is a closed, consistently oriented surface (judged after the
    // weld as `check` judges it; the weld's positions are then made exact, each
    // vertex moved onto its representative, so that the cuts, which work on
    // exact points, see the surface closed too; exactly equal positions are
    // tried first), otherwise (or always, with `on`) the closed surface that
    // the winding number says it encloses, rebuilt on a grid.
    const double unit = concavityUnit(box);
    const double concavity_threshold = options.concavity_abs ? *options.concavity_abs / unit : options.concavity;
    std::vector<std::string> warnings;
    // --preprocess (docs/decompose.md, "Preprocessing"): cli/solid_input.h.
    // Decision: the rebuild's cell is kPreprocessCellFraction of the concavity
    // threshold in mesh units, so that the rebuild moves the surface by well
    // under what the decomposition tolerates (measured in docs/decompose.md).
    SolidInputOptions solid_options;
    solid_options.preprocess = options.preprocess;
    solid_options.cell = kPreprocessCellFraction * concavity_threshold * unit;
    solid_options.threshold = concavity_threshold * unit;
    solid_options.weld_tolerance = tol;
    solid_options.threads = options.threads;
    solid_options.purpose = "a decomposition splits a solid";
    solid_options.verb = "decomposed";
    SolidInput prepared = solidInput(mesh, solid_options, warnings);
    const Mesh& solid = prepared.solid;
    io::Json& preprocess = prepared.preprocess;
    const double preprocess_s = preprocess["seconds"].get<double>();
    const double read_s = since(start);

    DecomposeOptions decompose_options;
    decompose_options.concavity = concavity_threshold;
    decompose_options.unit = unit;
    decompose_options.max_hulls = options.max_hulls;
    decompose_options.hull_budget = budget;
    decompose_options.threads = options.threads;
    ProgressBar bar("decompose");
    decompose_options.progress = [&bar](const DecomposeProgress& p) {
        static constexpr const char* kStage[] = {"split", "merge", "measure"};
        const char* what = p.stage == DecomposeProgress::Stage::Split ? " pieces" : p.stage == DecomposeProgress::Stage::Merge ? " pairs" : " hulls";
        bar.update(kStage[static_cast<int>(p.stage)], p.total == 0 ? 1.0 : static_cast<double>(p.done) / static_cast<double>(p.total),
                   std::to_string(p.done) + "/" + std::to_string(p.total) + what);
    };
    const Clock::time_point t_decompose = Clock::now();
    Decomposition d = decompose(solid, decompose_options);
    const double decompose_s = since(t_decompose);
    bar.clear();
    if (d.depth_limited > 0)
        warnings.push_back(std::to_string(d.depth_limited) + " pieces are still above the concavity after " +
                           std::to_string(decompose_options.max_depth) + " cuts along their branch; they are kept as they are");

    // What is written: for formats that store float32, each hull's corners
    // rounded and pushed outward past the rounding (simplify-hull's outer
    // rule), so that a written hull still holds its part.
    const bool float32_output = write && io::storesFloat32(*write->format, *write);
    if (float32_output) {
        SimplifyOptions f32;
        f32.float32_corners = true;
        for (DecomposedHull& h : d.hulls) h.hull = simplifyHull(convexHull(h.hull.vertices()), SimplifyMode::Outer, {}, f32).polyhedron;
    }

    // Verified on what the user receives: the fraction of the input's surface
    // samples that some written hull holds (within the weld tolerance).
    ConcavityOptions sampling;
    sampling.unit = unit;
    // note: score's definition (surfaceCover), so that the two report the same.
    std::vector<ConvexPolyhedron> written_hulls;
    for (const DecomposedHull& h : d.hulls) written_hulls.push_back(h.hull);
    const double coverage = surfaceCover(solid, written_hulls, tol, sampling, options.threads).coverage;

    Mesh output;
    for (size_t i = 0; i < d.hulls.size(); ++i) appendHull(output, d.hulls[i].hull, hullName(i));
    io::WriteReport written;
    if (write) {
        written = io::writeMesh(output, options.output, *write);
        for (const std::string& dropped : written.dropped)
            warn(std::string(io::formatName(*write->format)) + " cannot hold " + dropped + ": dropped");
        printWarnings(written.warnings);
    }
    printWarnings(warnings);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json hulls = io::Json::array();
    double worst = 0, outside = 0;
    size_t total_vertices = 0;
    for (size_t i = 0; i < d.hulls.size(); ++i) {
        const DecomposedHull& h = d.hulls[i];
        const double v = volume(h.hull);
        worst = std::max(worst, h.concavity.value());
        outside += v - h.part_volume;
        total_vertices += h.hull.vertices().size();
        io::Json j{{"name", hullName(i)},
                   {"vertices", h.hull.vertices().size()},
                   {"planes", h.hull.faceCount()},
                   {"volume", v},
                   {"concavity", h.concavity.value() / unit},
                   {"pieces", h.pieces.size()},
                   {"simplified", h.simplified}};
        if (options.details) addHullDetails(j, h.hull);
        hulls.push_back(std::move(j));
    }
    io::Json out;
    out["solidkit"] = header("decompose");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? io::Json{{"path", options.output}, {"format", io::formatName(written.format)}, {"encoding", written.encoding}}
                          : io::Json(nullptr);
    out["unit"] = unit;
    out["concavity_threshold"] = decompose_options.concavity;
    out["input_volume"] = d.input_volume;
    out["hull_count"] = d.hulls.size();
    out["concavity"] = worst / unit;
    out["coverage"] = coverage;
    out["volume_outside"] = outside;
    out["total_vertices"] = total_vertices;
    out["splits"] = d.splits;
    out["merges"] = d.merges;
    out["refined"] = d.refined;
    out["inside_others"] = d.inside_others;
    out["hulls"] = std::move(hulls);
    out["preprocess"] = std::move(preprocess);
    out["seconds"] = io::Json{{"read", read_s - preprocess_s}, {"preprocess", preprocess_s}, {"decompose", decompose_s},
                              {"split", d.seconds.split}, {"merge", d.seconds.merge}, {"measure", d.seconds.finish},
                              {"total", since(start)}};
    out["dropped"] = written.dropped;
    out["warnings"] = warnings;
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerDecompose(CLI::App& app, Action& action) {
    auto options = std::make_shared<DecomposeCommandOptions>();
    CLI::App* cmd = app.add_subcommand("decompose", "Approximate convex decomposition of a closed mesh into collision hulls");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "hulls mesh file (one part per hull), or - for stdout (needs --output-format)");
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    cmd->add_option("--concavity", options->concavity,
                    "stop splitting a piece once its concavity is at most this, in CoACD's unit (half the longest "
                    "bounding-box side)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--concavity-abs", options->concavity_abs, "the same in mesh units (overrides --concavity)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-hulls", options->max_hulls, "merge down to at most this many hulls (0: no limit)")
        ->capture_default_str();
    cmd->add_option("--max-vertices-per-hull", options->max_vertices_per_hull,
                    "at most this many corners per hull (>= 4): simplify-hull's outer hull, which still holds its part");
    cmd->add_option("--preset", options->preset, "an engine's per-hull limits: physx (255 vertices, 255 polygons), physx-gpu "
                                                 "(64, 64, 32 faces per vertex), jolt (256 vertices)")
        ->check(CLI::IsMember({"physx", "physx-gpu", "jolt"}));
    cmd->add_flag("--json", options->details, "also report each hull's corners and planes");
    cmd->add_option("--preprocess", options->preprocess,
                    "auto: rebuild a closed surface from the winding number when the input is not closed, manifold and "
                    "consistently oriented (a warning says why), else use it as it is; on: always rebuild; off: refuse "
                    "such input (exit 4)")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    addWeldToleranceOption(*cmd, options->weld_rel);
    addThreadsOption(*cmd, options->threads, "threads for scoring cut planes and merges and for writing");
    // --by-bones (runDecomposeByBones): the split's options do not apply.
    CLI::Option* by_bones = cmd->add_flag("--by-bones", options->by_bones,
                                          "one hull per skin joint of a skinned glTF, in the joint's bind space, "
                                          "written on a node per joint");
    by_bones->excludes("--concavity")->excludes("--concavity-abs")->excludes("--max-hulls");
    cmd->add_option("--min-weight", options->min_weight,
                    "--by-bones: a vertex counts for its dominant joint when that joint holds at least this share "
                    "of its weight (0: every weighted vertex)")
        ->check(CLI::Range(0.0, 1.0))
        ->needs(by_bones)
        ->capture_default_str();
    cmd->footer(helpFooter("solidkit decompose chair.obj -o chair_hulls.glb --preset physx-gpu"));
    cmd->callback([options, &action] { action = [options] { return runDecompose(*options); }; });
}

}  // namespace solidkit::cli
