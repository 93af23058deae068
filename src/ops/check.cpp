#include "ops/check.h"

#include <algorithm>
#include <sstream>

namespace solidkit::ops {
namespace {

io::Json point(const Mesh& m, uint32_t v) { return io::toJson(m.positions[v]); }

template <class Example, class Describe>
io::Json findingJson(const Finding<Example>& f, Describe describe) {
    io::Json examples = io::Json::array();
    for (const Example& e : f.examples) examples.push_back(describe(e));
    return io::Json{{"count", f.count}, {"examples", std::move(examples)}};
}

io::Json findingsJson(const Mesh& mesh, const SolidCheck& c) {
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
    const auto closed = static_cast<size_t>(
        std::count_if(c.components.begin(), c.components.end(), [](const ComponentCheck& p) { return p.closed; }));
    return io::Json{{"count", c.components.size()}, {"closed", closed}, {"examples", std::move(list)}};
}

}  // namespace

std::vector<std::string> requiredProperties(const CheckRequest& request) {
    const std::string name_of_option = option(request.caller, "require");
    std::string known;
    for (const char* p : kCheckProperties) known += std::string(known.empty() ? "" : ", ") + p;
    std::vector<std::string> names;
    std::stringstream list(request.require);
    for (std::string name; std::getline(list, name, ',');) {
        if (name.empty()) continue;
        if (std::find_if(std::begin(kCheckProperties), std::end(kCheckProperties), [&](const char* p) { return name == p; }) ==
            std::end(kCheckProperties)) {
            throw Error(Errc::Usage, name_of_option + " " + name + ": not a property; use a comma-separated list of " + known);
        }
        if (!request.self_intersections && (name == "solid" || name == "self_intersection_free"))
            throw Error(Errc::Usage, name_of_option + " " + name + ": needs the self-intersection pass; " +
                                         (request.caller == Caller::Cli ? "leave out --no-self-intersections"
                                                                        : "leave self_intersections=True"));
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    if (names.empty()) throw Error(Errc::Usage, name_of_option + ": no property given; use a comma-separated list of " + known);
    return names;
}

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

io::Json verdictsJson(const SolidCheck& c) {
    io::Json v;
    for (const char* p : kCheckProperties) {
        const bool needs_pass = std::string_view(p) == "solid" || std::string_view(p) == "self_intersection_free";
        v[p] = needs_pass && !c.self_intersections_checked ? io::Json(nullptr) : io::Json(holds(c, p));
    }
    return v;
}

CheckResult checkMesh(const Mesh& mesh, const CheckRequest& request) {
    const std::vector<std::string> required = requiredProperties(request);
    CheckResult result;
    result.weld_tolerance = absoluteTolerance(bounds(mesh), request.weld_rel);
    SolidCheckOptions options;
    options.weld_tolerance = result.weld_tolerance;
    options.max_examples = request.max_examples;
    options.self_intersections = request.self_intersections;
    options.threads = request.threads;
    options.progress = request.progress;
    result.check = checkSolid(mesh, options);
    const SolidCheck& c = result.check;
    result.passed = true;
    for (const std::string& p : required) result.passed = result.passed && holds(c, p);

    io::Json& out = result.report;
    out["vertices"] = mesh.positions.size();
    out["triangles"] = mesh.triangles.size();
    out["weld"] = io::Json{{"tolerance_rel", request.weld_rel}, {"tolerance", result.weld_tolerance}};
    out["checks"] = findingsJson(mesh, c);
    out["components"] = componentsJson(c, request.max_examples);
    out["verdicts"] = verdictsJson(c);
    out["solid"] = out["verdicts"]["solid"];
    out["required"] = required;
    out["passed"] = result.passed;
    return result;
}

}  // namespace solidkit::ops
