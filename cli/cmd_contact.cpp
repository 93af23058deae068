// solidkit contact: separation, distance, penetration and the contact
// manifold of convex parts (docs/contact.md): A against B at one pose or many,
// or every pair of A's parts.
#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "query_output.h"
#include "core/base/parallel.h"
#include "core/base/tolerance.h"
#include "core/contact/all_pairs.h"
#include "core/contact/contact.h"
#include "core/decompose/score.h"
#include "io/records.h"

namespace solidkit::cli {
namespace {

struct ContactCommandOptions {
    InputOptions a, b;
    std::string pose_a, pose_b;
    std::string poses, poses_format;
    bool all_pairs = false;
    double margin = 0;
    double rel_tol = kDefaultRelTol;
    std::string output = "-";
    int threads = 0;
};

// One input's convex parts: each part's hull, as a contact shape.
struct Parts {
    std::vector<ConvexShape> shapes;
    std::vector<std::string> names;
    io::Json input;
};

// Decisions: a part that is not convex is replaced by its hull, with a
// warning (a physics engine would do the same with it); a flat part (its
// points span fewer than three dimensions) is a flat polygon, a segment or a
// point (convexShapeOf), with a warning, in its place among the parts.
Parts readParts(const InputOptions& input, const std::string& label, int threads) {
    setErrorSubject(input.path);
    io::ReadResult read = readInput(input, threads);
    printWarnings(read.report.warnings);
    const double tol = absoluteTolerance(bounds(read.mesh));
    PartHulls hulls = hullsOfParts(read.mesh, tol);
    if (hulls.hulls.empty() && hulls.flat.empty()) throw Error(Errc::Geometry, "no parts with triangles; give meshes or hull sets");
    if (hulls.nonconvex > 0)
        warn(input.path + ": " + std::to_string(hulls.nonconvex) + " of " + std::to_string(hulls.hulls.size() + hulls.flat.size()) +
             " parts of " + label + " are not convex; their convex hulls are used");
    if (!hulls.flat.empty())
        warn(input.path + ": " + std::to_string(hulls.flat.size()) + " parts of " + label +
             " are flat (their points span fewer than three dimensions); they are taken as polygons, segments or points");
    Parts out;
    size_t next_flat = 0;
    for (size_t h = 0; h <= hulls.hulls.size(); ++h) {
        for (; next_flat < hulls.flat.size() && hulls.flat_after[next_flat] == h; ++next_flat) {
            out.shapes.push_back(convexShapeOf(hulls.flat_points[next_flat]));
            out.names.push_back(hulls.flat[next_flat]);
        }
        if (h == hulls.hulls.size()) break;
        out.shapes.push_back(makeConvexShape(std::move(hulls.hulls[h])));
        out.names.push_back(hulls.names[h]);
    }
    out.input = inputJson(input, read.report);
    out.input["parts"] = out.shapes.size();
    out.input["nonconvex_parts"] = hulls.nonconvex;
    out.input["flat_parts"] = hulls.flat;
    return out;
}

// --pose-a / --pose-b: a pose record (records.h) with commas or blanks
// between its numbers; an invalid one is a usage error.
AffineMap parsePoseOption(const std::string& text, const std::string& option) {
    if (text.empty()) return {};
    std::string spaced = text;
    std::replace(spaced.begin(), spaced.end(), ',', ' ');
    std::vector<AffineMap> poses;
    try {
        poses = io::parsePoses(spaced, io::RecordFormat::Text, option);
    } catch (const Error& e) {
        throw Error(Errc::Usage, e.what());
    }
    if (poses.size() != 1)
        throw Error(Errc::Usage, option + " " + text +
                                     ": not one pose; give tx,ty,tz,qx,qy,qz,qw or the 16 numbers of a 4x4 matrix row by row");
    return poses[0];
}

const char* stateName(Contact::State s) {
    switch (s) {
        case Contact::State::Apart: return "apart";
        case Contact::State::Touching: return "touching";
        case Contact::State::Overlapping: return "overlapping";
    }
    return "";
}

const char* manifoldName(ContactManifold::Kind k) {
    switch (k) {
        case ContactManifold::Kind::Point: return "point";
        case ContactManifold::Kind::Segment: return "segment";
        case ContactManifold::Kind::Polygon: return "polygon";
    }
    return "";
}

io::Json witnessJson(const SatAxis& axis) {
    if (axis.kind != SatAxis::Kind::Edges && axis.face == UINT32_MAX) return nullptr;  // no axis (points that meet)
    if (axis.kind == SatAxis::Kind::Edges)
        return io::Json{{"kind", "edges"},
                        {"edge_a", {io::toJson(axis.segment_a[0]), io::toJson(axis.segment_a[1])}},
                        {"edge_b", {io::toJson(axis.segment_b[0]), io::toJson(axis.segment_b[1])}}};
    return io::Json{{"kind", axis.kind == SatAxis::Kind::FaceOfA ? "face_of_a" : "face_of_b"},
                    {"face", axis.face},
                    {"plane", {axis.plane.n.x, axis.plane.n.y, axis.plane.n.z, axis.plane.d}}};
}

io::Json contactJson(const Contact& c, size_t i, size_t j, const Parts& a, const Parts& b) {
    io::Json points = io::Json::array();
    for (const Vec3& p : c.manifold.points) points.push_back(io::toJson(p));
    io::Json out{{"a", i},
                 {"b", j},
                 {"a_name", a.names[i]},
                 {"b_name", b.names[j]},
                 {"state", stateName(c.state)},
                 {"separated", c.state == Contact::State::Apart},
                 {"distance", c.distance},
                 {"depth", c.depth},
                 {"normal", io::toJson(c.normal)},
                 {"point_a", io::toJson(c.point_a)},
                 {"point_b", io::toJson(c.point_b)},
                 {"witness", witnessJson(c.axis)},
                 {"manifold", {{"kind", manifoldName(c.manifold.kind)}, {"points", std::move(points)},
                               {"separations", c.manifold.separations}}},
                 {"tolerance", c.tolerance}};
    if (c.gjk_exhausted) out["gjk_exhausted"] = true;
    return out;
}

// Every pair of A's parts with B's at one pose of each, and the summary of
// them all: the state of the nearest pair (overlapping before touching
// before apart), the least distance, the greatest depth.
io::Json pairsJson(const Parts& a, const AffineMap& pose_a, const Parts& b, const AffineMap& pose_b,
                   const ContactOptions& options, size_t& exhausted) {
    io::Json pairs = io::Json::array();
    Contact::State state = Contact::State::Apart;
    double distance = std::numeric_limits<double>::infinity(), depth = 0;
    for (size_t i = 0; i < a.shapes.size(); ++i)
        for (size_t j = 0; j < b.shapes.size(); ++j) {
            const Contact c = contact(a.shapes[i], pose_a, b.shapes[j], pose_b, options);
            exhausted += c.gjk_exhausted ? 1 : 0;
            if (static_cast<int>(c.state) > static_cast<int>(state)) state = c.state;
            distance = std::min(distance, c.distance);
            depth = std::max(depth, c.depth);
            pairs.push_back(contactJson(c, i, j, a, b));
        }
    return io::Json{{"state", stateName(state)}, {"distance", distance}, {"depth", depth}, {"pairs", std::move(pairs)}};
}

void warnExhausted(size_t exhausted) {
    if (exhausted > 0)
        warn(std::to_string(exhausted) + " queries reached GJK's iteration limit (" +
             std::to_string(kGjkMaxIterations) + "); their distances are upper bounds (\"gjk_exhausted\": true)");
}

int runPair(const ContactCommandOptions& options, const ContactOptions& contact_options) {
    const AffineMap pose_a = parsePoseOption(options.pose_a, "--pose-a");
    const AffineMap pose_b = parsePoseOption(options.pose_b, "--pose-b");
    const Parts a = readParts(options.a, "A", options.threads);
    const Parts b = readParts(options.b, "B", options.threads);
    size_t exhausted = 0;
    io::Json out;
    out["solidkit"] = header("contact");
    out["a"] = a.input;
    out["b"] = b.input;
    out["rel_tol"] = contact_options.rel_tol;
    io::Json result = pairsJson(a, pose_a, b, pose_b, contact_options, exhausted);
    for (auto& item : result.items()) out[item.key()] = std::move(item.value());
    warnExhausted(exhausted);
    writeOutput(options.output, io::dumpJson(out));
    return kExitOk;
}

// --poses: one NDJSON line per pose of B, in input order, on all cores.
int runPoses(const ContactCommandOptions& options, const ContactOptions& contact_options) {
    if (options.poses == "-" && (options.a.path == "-" || options.b.path == "-"))
        throw Error(Errc::Usage, "-: the poses and a mesh cannot both come from stdin; give one of them as a file");
    const AffineMap pose_a = parsePoseOption(options.pose_a, "--pose-a");
    const Parts a = readParts(options.a, "A", options.threads);
    const Parts b = readParts(options.b, "B", options.threads);
    const io::RecordFormat format = resolveRecordFormat(options.poses, options.poses_format);
    const std::vector<AffineMap> poses = io::parsePoses(io::readFileBytes(options.poses), format, options.poses);
    std::vector<std::string> lines(poses.size());
    std::vector<size_t> exhausted(poses.size(), 0);
    parallelChunks(poses.size(), 64, options.threads, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) {
            io::Json line{{"pose", k}};
            io::Json result = pairsJson(a, pose_a, b, poses[k], contact_options, exhausted[k]);
            for (auto& item : result.items()) line[item.key()] = std::move(item.value());
            lines[k] = io::dumpJsonLine(line);
        }
    });
    std::string all;
    for (const std::string& l : lines) all += l;
    size_t total = 0;
    for (size_t e : exhausted) total += e;
    warnExhausted(total);
    writeOutput(options.output, all);
    return kExitOk;
}

// --all-pairs: every pair of A's parts whose boxes, grown by the margin,
// meet (the core's tree over the boxes), answered in parallel; the pairs
// that overlap, touch or lie within the margin are reported.
int runAllPairs(const ContactCommandOptions& options, const ContactOptions& contact_options) {
    if (!options.b.path.empty())
        throw Error(Errc::Usage, "--all-pairs: takes one input, A, and answers every pair of its parts; give B "
                                 "without --all-pairs, or leave " + options.b.path + " out");
    if (!options.poses.empty() || !options.pose_b.empty())
        throw Error(Errc::Usage, "--all-pairs: the parts of A keep their places; give --poses and --pose-b only for A against B");
    const AffineMap pose = parsePoseOption(options.pose_a, "--pose-a");
    const Parts a = readParts(options.a, "A", options.threads);
    const size_t n = a.shapes.size();

    const AllPairs found = allPairs(a.shapes, pose, options.margin, contact_options, options.threads);
    size_t overlapping = 0, touching = 0, within = 0;
    double max_depth = 0;
    io::Json pairs = io::Json::array();
    for (const PartContact& p : found.near) {
        const Contact& c = p.contact;
        overlapping += c.state == Contact::State::Overlapping ? 1 : 0;
        touching += c.state == Contact::State::Touching ? 1 : 0;
        within += c.state == Contact::State::Apart ? 1 : 0;
        max_depth = std::max(max_depth, c.depth);
        pairs.push_back(contactJson(c, p.a, p.b, a, a));
    }
    io::Json out;
    out["solidkit"] = header("contact");
    out["a"] = a.input;
    out["rel_tol"] = contact_options.rel_tol;
    out["margin"] = options.margin;
    out["parts"] = n;
    out["candidate_pairs"] = found.candidates;
    out["overlapping"] = overlapping;
    out["touching"] = touching;
    out["within_margin"] = within;
    out["max_depth"] = max_depth;
    out["pairs"] = std::move(pairs);
    warnExhausted(found.gjk_exhausted);
    writeOutput(options.output, io::dumpJson(out));
    return kExitOk;
}

int runContact(const ContactCommandOptions& options) {
    ContactOptions contact_options;
    contact_options.rel_tol = options.rel_tol;
    if (options.all_pairs) return runAllPairs(options, contact_options);
    if (options.b.path.empty())
        throw Error(Errc::Usage, "B: missing; give A and B, or --all-pairs for every pair of A's parts");
    if (options.a.path == "-" && options.b.path == "-")
        throw Error(Errc::Usage, "A and B: both are stdin; give at most one of them as -");
    if (!options.poses.empty()) {
        if (!options.pose_b.empty())
            throw Error(Errc::Usage, "--poses and --pose-b: both place B; give one of them");
        return runPoses(options, contact_options);
    }
    return runPair(options, contact_options);
}

}  // namespace

void registerContact(CLI::App& app, Action& action) {
    auto options = std::make_shared<ContactCommandOptions>();
    CLI::App* cmd = app.add_subcommand(
        "contact", "Separation, distance, penetration and contact manifold of convex parts (SAT and GJK)");
    cmd->add_option("A", options->a.path,
                    "the first shape: a mesh or a set of convex parts (OBJ o/g, glTF nodes, decompose's output), or -")
        ->required();
    cmd->add_option("B", options->b.path, "the second shape, as A (not with --all-pairs)");
    cmd->add_option("--format", options->a.format, "A's format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    cmd->add_option("--format-b", options->b.format, "B's format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    cmd->add_option("--pose-a", options->pose_a,
                    "A's pose: tx,ty,tz,qx,qy,qz,qw (a translation and a unit quaternion, w last) or the 16 numbers of "
                    "a 4x4 matrix row by row (default: as in the file)");
    cmd->add_option("--pose-b", options->pose_b, "B's pose, as --pose-a");
    addRecordOptions(*cmd, "poses", "tx ty tz qx qy qz qw, or 16 numbers of a matrix", options->poses, options->poses_format);
    cmd->get_option("--poses")->required(false)->description(
        "many poses of B, one per record (text, ndjson, f32 or f64): one NDJSON line per pose, in input order");
    cmd->add_flag("--all-pairs", options->all_pairs,
                  "every pair of A's parts: which overlap, touch or lie within --margin (a broad phase over their boxes)");
    cmd->add_option("--margin", options->margin, "--all-pairs: also report pairs apart by at most this (mesh units)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--rel-tol", options->rel_tol,
                    "touching tolerance, relative to the larger of a pair's bounding-box diagonals")
        ->check(CLI::Range(0.0, 1e-3))
        ->capture_default_str();
    cmd->add_option("-o,--output", options->output, "where the report goes (default: stdout)");
    addThreadsOption(*cmd, options->threads, "threads for --poses and --all-pairs");
    cmd->footer(helpFooter("solidkit contact hull_a.obj hull_b.obj --pose-b 1.5,0,0,0,0,0,1"));
    cmd->callback([options, &action] { action = [options] { return runContact(*options); }; });
}

}  // namespace solidkit::cli
