// solidkit info: counts, bounds, attributes and topology facts of a mesh.
#include <algorithm>
#include <memory>

#include "command.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"

namespace solidkit::cli {
namespace {

struct InfoOptions {
    InputOptions input;
    double weld_rel = kDefaultRelTol;
};

io::Json topologyJson(const TopologySummary& s) {
    return io::Json{{"closed", s.edges.closed},
                    {"consistently_oriented", s.edges.consistently_oriented},
                    {"edges", s.edges.edges},
                    {"boundary_edges", s.edges.boundary_edges},
                    {"nonmanifold_edges", s.edges.nonmanifold_edges},
                    {"misoriented_edges", s.edges.misoriented_edges},
                    {"degenerate_triangles", s.edges.degenerate_triangles},
                    {"components", s.components}};
}

int runInfo(const InfoOptions& options) {
    const io::ReadResult read = readInput(options.input);
    const Mesh& mesh = read.mesh;
    const io::ReadReport& report = read.report;
    const Aabb box = bounds(mesh);
    const double tol = absoluteTolerance(box, options.weld_rel);
    // note: info has no --threads; like the reader, the weld takes every core
    // (the same weld on any count).
    const Weld weld = weldPositions(mesh.positions, tol, 0);

    const TopologySummary whole = summarizeTriangles(mesh, weld, tol, mesh.triangles);

    io::Json out;
    out["solidkit"] = header("info");
    out["input"] = inputJson(options.input, report);
    out["vertices"] = mesh.positions.size();
    out["file_vertices"] = report.file_vertices;
    out["triangles"] = mesh.triangles.size();
    out["polygons"] = report.polygons;
    out["polygons_triangulated"] = report.polygons_triangulated;
    out["nonconvex_polygons"] = report.nonconvex_polygons;
    out["bad_polygons"] = report.bad_polygons;
    out["seam_vertices"] = report.seam_vertices;
    out["positions_unique"] = whole.positions_unique;
    std::vector<char> used(mesh.positions.size(), 0);
    for (const Triangle& t : mesh.triangles)
        for (uint32_t v : t) used[v] = 1;
    out["unreferenced_vertices"] = static_cast<size_t>(std::count(used.begin(), used.end(), 0));
    out["bounds"] = io::toJson(box);
    out["attributes"] = io::Json{{"uvs", mesh.hasUvs()},
                                 {"normals", mesh.hasNormals()},
                                 {"skin", mesh.hasSkin()},
                                 {"joints", mesh.joint_names.size()},
                                 {"parts", mesh.parts.size()}};
    out["weld"] = io::Json{{"tolerance_rel", options.weld_rel}, {"tolerance", tol}, {"merged_vertices", weld.merged}};
    const io::Json topology = topologyJson(whole);
    for (auto it = topology.begin(); it != topology.end(); ++it) out[it.key()] = it.value();

    io::Json parts = io::Json::array();
    if (mesh.hasParts()) {
        const std::vector<std::vector<uint32_t>> members = trianglesByPart(mesh);
        for (size_t p = 0; p < mesh.parts.size(); ++p) {
            Aabb part_box;
            for (uint32_t t : members[p])
                for (uint32_t v : mesh.triangles[t]) part_box.grow(mesh.positions[v]);
            io::Json part{{"name", mesh.parts[p].name}, {"triangles", members[p].size()}, {"bounds", io::toJson(part_box)}};
            const io::Json facts = topologyJson(summarizeTopology(mesh, weld, tol, members[p]));
            for (auto it = facts.begin(); it != facts.end(); ++it) part[it.key()] = it.value();
            parts.push_back(std::move(part));
        }
    }
    out["parts"] = std::move(parts);
    out["warnings"] = report.warnings;
    printWarnings(report.warnings);
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerInfo(CLI::App& app, Action& action) {
    auto options = std::make_shared<InfoOptions>();
    CLI::App* cmd = app.add_subcommand("info", "Counts, bounds, attributes and topology of a mesh, as JSON");
    addInputOptions(*cmd, options->input);
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->footer(helpFooter("solidkit info bunny.ply | jq '.closed, .boundary_edges'"));
    cmd->callback([options, &action] { action = [options] { return runInfo(*options); }; });
}

}  // namespace solidkit::cli
