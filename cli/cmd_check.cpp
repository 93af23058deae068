// solidkit check: is this mesh a solid? Every defect counted and located, a
// verdict per property, and exit 1 when a required one fails, so that the
// command is a CI step by itself. --fix writes what can be repaired without
// guessing.
#include <algorithm>
#include <memory>
#include <sstream>

#include "command.h"
#include "progress.h"
#include "core/check/repair.h"
#include "core/check/solid_check.h"
#include "core/base/tolerance.h"

namespace solidkit::cli {
namespace {

struct CheckCommandOptions {
    InputOptions input;
    double weld_rel = kDefaultRelTol;
    std::string require = "solid";
    size_t max_examples = 10;
    bool skip_self_intersections = false;
    int threads = 0;
    std::string fix;            // empty: no repaired mesh
    std::string output_format;  // of --fix; empty: from its extension
};

// The properties --require names, in report order. "solid" is the first five.
constexpr const char* kProperties[] = {"closed", "manifold", "oriented", "outward", "self_intersection_free",
                                       "no_degenerate_triangles", "no_duplicate_triangles", "no_t_junctions", "solid"};

bool holds(const SolidCheck& c, std::string_view property) {
    if (property == "closed") return c.closed();
    if (property == "manifold") return c.manifold();
    if (property == "oriented") return c.oriented();
    if (property == "outward") return c.outward();
    if (property == "self_intersection_free") return c.self_intersections.count == 0;
    if (property == "no_degenerate_triangles") return c.degenerate_triangles.count == 0;
    if (property == "no_duplicate_triangles") return c.duplicate_triangles.count == 0;
    if (property == "no_t_junctions") return c.t_junctions.count == 0;
    return c.solid();  // "solid"
}

std::vector<std::string> parseRequire(const CheckCommandOptions& options) {
    std::string known;
    for (const char* p : kProperties) known += std::string(known.empty() ? "" : ", ") + p;
    std::vector<std::string> names;
    std::stringstream list(options.require);
    for (std::string name; std::getline(list, name, ',');) {
        if (name.empty()) continue;
        if (std::find_if(std::begin(kProperties), std::end(kProperties), [&](const char* p) { return name == p; }) ==
            std::end(kProperties)) {
            throw Error(Errc::Usage, "--require " + name + ": not a property; use a comma-separated list of " + known);
        }
        if (options.skip_self_intersections && (name == "solid" || name == "self_intersection_free"))
            throw Error(Errc::Usage, "--require " + name + ": needs the self-intersection pass; leave out --no-self-intersections");
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    if (names.empty()) throw Error(Errc::Usage, "--require: no property given; use a comma-separated list of " + known);
    return names;
}

io::Json point(const Mesh& m, uint32_t v) { return io::toJson(m.positions[v]); }

template <class Example, class Describe>
io::Json findingJson(const Finding<Example>& f, Describe describe) {
    io::Json examples = io::Json::array();
    for (const Example& e : f.examples) examples.push_back(describe(e));
    return io::Json{{"count", f.count}, {"examples", std::move(examples)}};
}

io::Json reportJson(const Mesh& mesh, const SolidCheck& c) {
    auto edge = [&](const EdgeRef& e) {
        return io::Json{{"vertices", {e[0], e[1]}}, {"positions", {point(mesh, e[0]), point(mesh, e[1])}}};
    };
    auto triangle = [&](uint32_t t) {
        const Triangle& tr = mesh.triangles[t];
        return io::Json{{"triangle", t}, {"positions", {point(mesh, tr[0]), point(mesh, tr[1]), point(mesh, tr[2])}}};
    };
    io::Json checks;
    checks["boundary_edges"] = findingJson(c.boundary_edges, edge);
    checks["boundary_edges"]["holes"] = c.holes;
    checks["nonmanifold_edges"] = findingJson(c.nonmanifold_edges, edge);
    checks["nonmanifold_vertices"] =
        findingJson(c.nonmanifold_vertices, [&](uint32_t v) { return io::Json{{"vertex", v}, {"position", point(mesh, v)}}; });
    checks["misoriented_edges"] = findingJson(c.misoriented_edges, edge);
    checks["inward_components"] = findingJson(c.inward_components, [&](uint32_t k) {
        return io::Json{{"component", k}, {"volume", c.components[k].volume}};
    });
    checks["degenerate_triangles"] = findingJson(c.degenerate_triangles, triangle);
    checks["duplicate_triangles"] = findingJson(c.duplicate_triangles, [&](const TrianglePair& p) {
        return io::Json{{"triangles", {p[0], p[1]}}};
    });
    checks["t_junctions"] = findingJson(c.t_junctions, [&](const TJunction& t) {
        return io::Json{{"vertex", t[0]}, {"position", point(mesh, t[0])}, {"edge", {t[1], t[2]}}};
    });
    checks["self_intersections"] = findingJson(c.self_intersections, [&](const TrianglePair& p) {
        return io::Json{{"triangles", {p[0], p[1]}}};
    });
    checks["self_intersections"]["checked"] = c.self_intersections_checked;
    checks["coincident_vertices"] = io::Json{{"welded", c.welded_vertices}, {"edges_closed", c.edges_closed_by_weld}};
    return checks;
}

io::Json componentsJson(const SolidCheck& c, size_t max_examples) {
    io::Json list = io::Json::array();
    for (size_t k = 0; k < c.components.size() && k < max_examples; ++k) {
        const ComponentCheck& p = c.components[k];
        io::Json item{{"triangles", p.triangles}, {"vertices", p.vertices}, {"edges", p.edges},
                      {"closed", p.closed},       {"oriented", p.oriented}, {"volume", p.volume},
                      {"euler", p.euler}};
        item["genus"] = p.genus >= 0 ? io::Json(p.genus) : io::Json(nullptr);
        list.push_back(std::move(item));
    }
    const auto closed = static_cast<size_t>(std::count_if(c.components.begin(), c.components.end(), [](const ComponentCheck& p) { return p.closed; }));
    return io::Json{{"count", c.components.size()}, {"closed", closed}, {"examples", std::move(list)}};
}

io::Json verdictsJson(const SolidCheck& c, bool self_checked) {
    io::Json v;
    for (const char* p : kProperties) {
        const bool needs_pass = std::string_view(p) == "solid" || std::string_view(p) == "self_intersection_free";
        v[p] = needs_pass && !self_checked ? io::Json(nullptr) : io::Json(holds(c, p));
    }
    return v;
}

int runCheck(const CheckCommandOptions& options) {
    const std::vector<std::string> required = parseRequire(options);
    std::optional<io::WriteOptions> write;
    if (!options.fix.empty()) {
        write = meshWriteOptions(options.fix, options.output_format, false, options.threads);  // binary: check has no --ascii
        if (options.fix == "-") throw Error(Errc::Usage, "--fix -: the report is on stdout; write the repaired mesh to a file");
    }
    const io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    const Mesh& mesh = read.mesh;
    const double tol = absoluteTolerance(bounds(mesh), options.weld_rel);
    SolidCheckOptions check_options;
    check_options.weld_tolerance = tol;
    check_options.max_examples = options.max_examples;
    check_options.self_intersections = !options.skip_self_intersections;
    check_options.threads = options.threads;
    ProgressBar bar("check");
    if (bar.enabled())
        check_options.progress = [&bar](std::string_view pass, double done) { bar.update(pass, done, ""); };
    const SolidCheck c = checkSolid(mesh, check_options);
    bar.clear();

    bool passed = true;
    for (const std::string& p : required) passed = passed && holds(c, p);

    io::Json out;
    out["solidkit"] = header("check");
    out["input"] = inputJson(options.input, read.report);
    out["vertices"] = mesh.positions.size();
    out["triangles"] = mesh.triangles.size();
    out["weld"] = io::Json{{"tolerance_rel", options.weld_rel}, {"tolerance", tol}};
    out["checks"] = reportJson(mesh, c);
    out["components"] = componentsJson(c, options.max_examples);
    out["verdicts"] = verdictsJson(c, c.self_intersections_checked);
    out["solid"] = out["verdicts"]["solid"];
    out["required"] = required;
    out["passed"] = passed;

    if (write) {
        // A mesh with nothing to repair is written as it was read, attributes
        // and all (self-intersections are not repaired, so they do not count).
        const bool clean = c.closed() && c.manifold() && c.oriented() && c.outward() &&
                           c.degenerate_triangles.count == 0 && c.duplicate_triangles.count == 0;
        io::Json fix;
        fix["output"] = options.fix;
        if (clean) {
            const io::WriteReport w = io::writeMesh(mesh, options.fix, *write);
            printWarnings(w.warnings);
            fix["changed"] = false;
        } else {
            const RepairResult repaired = repairMesh(mesh, tol);
            const io::WriteReport w = io::writeMesh(repaired.mesh, options.fix, *write);
            printWarnings(w.warnings);
            const RepairReport& r = repaired.report;
            fix["changed"] = true;
            fix["vertices_welded"] = r.vertices_welded;
            fix["degenerate_dropped"] = r.degenerate_dropped;
            fix["duplicates_dropped"] = r.duplicates_dropped;
            fix["triangles_flipped"] = r.triangles_flipped;
            fix["components_reversed"] = r.components_reversed;
            fix["nonorientable_pieces"] = r.nonorientable_pieces;
            fix["attributes_dropped"] = mesh.hasUvs() || mesh.hasNormals() || mesh.hasSkin() || mesh.hasParts();
            SolidCheckOptions again = check_options;
            again.weld_tolerance = absoluteTolerance(bounds(repaired.mesh), options.weld_rel);
            const SolidCheck after = checkSolid(repaired.mesh, again);
            fix["verdicts"] = verdictsJson(after, after.self_intersections_checked);
        }
        out["fix"] = std::move(fix);
    }
    out["warnings"] = read.report.warnings;
    printJson(out);
    return passed ? kExitOk : kExitCheckFailed;
}

}  // namespace

void registerCheck(CLI::App& app, Action& action) {
    auto options = std::make_shared<CheckCommandOptions>();
    CLI::App* cmd = app.add_subcommand("check", "Is this mesh a solid? Every defect counted and located; exit 1 when a required property fails");
    addInputOptions(*cmd, options->input);
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->add_option("--require", options->require,
                    "comma-separated properties that must hold: closed, manifold, oriented, outward, "
                    "self_intersection_free, no_degenerate_triangles, no_duplicate_triangles, no_t_junctions, "
                    "solid (the first five)")
        ->capture_default_str();
    cmd->add_option("--max-examples", options->max_examples, "examples listed per finding (and components listed)")
        ->capture_default_str();
    cmd->add_flag("--no-self-intersections", options->skip_self_intersections,
                  "skip the self-intersection pass (the slowest); then solid and self_intersection_free are null");
    addThreadsOption(*cmd, options->threads, "threads for the weld, the self-intersection pass and writing --fix");
    cmd->add_option("--fix", options->fix,
                    "write a repaired mesh: vertices welded, degenerate and duplicate triangles dropped, pieces "
                    "oriented consistently and closed ones outward (a mesh that needs none of it is written unchanged)");
    cmd->add_option("--output-format", options->output_format, "format of --fix (default: from its extension)")
        ->check(CLI::IsMember(formatNames()));
    cmd->footer(helpFooter("solidkit check asset.glb --require closed,manifold || exit 1"));
    cmd->callback([options, &action] { action = [options] { return runCheck(*options); }; });
}

}  // namespace solidkit::cli
