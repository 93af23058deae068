#include "ops/common.h"

#include <vector>

namespace solidkit::ops {

std::string option(Caller caller, std::string_view snake_name) {
    std::string name(snake_name);
    if (caller == Caller::Python) return name;
    for (char& c : name)
        if (c == '_') c = '-';
    return "--" + name;
}

std::string flagSet(Caller caller, std::string_view snake_name) {
    return caller == Caller::Python ? std::string(snake_name) + "=True" : option(caller, snake_name);
}

SurfaceFaults surfaceFaults(const EdgeFacts& e, size_t flipped) {
    SurfaceFaults out;
    out.counts = std::to_string(e.boundary_edges) + " boundary edges, " + std::to_string(e.nonmanifold_edges) +
                 " non-manifold edges, " + std::to_string(flipped) + " flipped triangles";
    std::vector<std::string> fixes;
    if (e.boundary_edges > 0) fixes.push_back("close the holes");
    if (e.nonmanifold_edges > 0)
        fixes.push_back("separate the surfaces that meet at the non-manifold edges (each edge of a solid has two triangles)");
    if (flipped > 0) {
        fixes.push_back("fix the winding of the flipped triangles (solidkit check --fix does)");
    } else if (!e.consistently_oriented && e.nonmanifold_edges == 0) {
        // Misoriented edges that no flipped triangle explains: a surface that cannot be oriented.
        out.counts += ", " + std::to_string(e.misoriented_edges) + " edges used twice in one direction";
        fixes.push_back("make the surface orientable (it is one-sided)");
    }
    if (fixes.empty()) fixes.push_back("close it (solidkit check says where)");
    for (size_t i = 0; i < fixes.size(); ++i) out.fixes += (i == 0 ? "" : i + 1 == fixes.size() ? " and " : ", ") + fixes[i];
    return out;
}

void appendFields(io::Json& to, const io::Json& from) {
    for (auto it = from.begin(); it != from.end(); ++it) to[it.key()] = it.value();
}

io::Json planeJson(const Plane& p) { return io::Json::array({p.n.x + 0.0, p.n.y + 0.0, p.n.z + 0.0, p.d + 0.0}); }

}  // namespace solidkit::ops
