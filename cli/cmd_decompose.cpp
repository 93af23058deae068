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
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/convex/hull.h"
#include "core/decompose/bones.h"
#include "core/decompose/decompose.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "io/file_guard.h"
#include "ops/decompose.h"
#include "ops/hull.h"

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

// The per-hull limits --preset and --max-vertices-per-hull ask for (the
// smaller vertex limit where both give one).
HullBudget requestedHullBudget(const DecomposeCommandOptions& options) {
    return ops::hullBudgetFor(options.preset, options.max_vertices_per_hull, "max_vertices_per_hull", ops::Caller::Cli);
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
        if (options.details) ops::addHullDetails(j, *b.hull);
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
    ops::DecomposeRequest request;
    request.concavity = options.concavity;
    request.concavity_abs = options.concavity_abs;
    request.max_hulls = options.max_hulls;
    request.max_vertices_per_hull = options.max_vertices_per_hull;
    request.preset = options.preset;
    request.weld_rel = options.weld_rel;
    request.preprocess = options.preprocess;
    request.details = options.details;
    request.threads = options.threads;
    ops::decomposeBudget(request);  // usage errors before the input is read
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) {
        write = meshWriteOptions(options.output, options.output_format, options.ascii, options.threads);
        write->colour_parts = true;  // glTF: a colour per hull, so a viewer shows them apart
        request.float32_output = io::storesFloat32(*write->format, *write);
    }

    const Clock::time_point start = Clock::now();
    io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    // Refused now rather than after the work: the one write path refuses it too.
    if (write) io::refuseInputOverwrite(options.output);
    const double read_s = since(start);

    ProgressBar bar("decompose");
    request.progress = [&bar](const DecomposeProgress& p) {
        static constexpr const char* kStage[] = {"split", "merge", "measure"};
        const char* what = p.stage == DecomposeProgress::Stage::Split ? " pieces" : p.stage == DecomposeProgress::Stage::Merge ? " pairs" : " hulls";
        bar.update(kStage[static_cast<int>(p.stage)], p.total == 0 ? 1.0 : static_cast<double>(p.done) / static_cast<double>(p.total),
                   std::to_string(p.done) + "/" + std::to_string(p.total) + what);
    };
    const ops::DecomposeResult result = ops::decomposeMesh(read.mesh, request);
    bar.clear();

    Mesh output;
    for (size_t i = 0; i < result.hulls.size(); ++i) appendHull(output, result.hulls[i], result.names[i]);
    io::WriteReport written;
    if (write) {
        written = io::writeMesh(output, options.output, *write);
        for (const std::string& dropped : written.dropped)
            warn(std::string(io::formatName(*write->format)) + " cannot hold " + dropped + ": dropped");
        printWarnings(written.warnings);
    }
    printWarnings(result.warnings);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("decompose");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? io::Json{{"path", options.output}, {"format", io::formatName(written.format)}, {"encoding", written.encoding}}
                          : io::Json(nullptr);
    ops::appendFields(out, result.report);
    io::Json& seconds = out["seconds"];
    seconds = io::Json{{"read", read_s}, {"preprocess", seconds["preprocess"]}, {"decompose", seconds["decompose"]},
                       {"split", seconds["split"]}, {"merge", seconds["merge"]}, {"measure", seconds["measure"]},
                       {"total", since(start)}};
    out["dropped"] = written.dropped;
    out["warnings"] = result.warnings;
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
