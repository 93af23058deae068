// Hulls from bones: each vertex to its dominant joint, one hull per joint in
// its bind space (bones.h has the contract and the decisions; the talk
// Interaction With 3D Geometry, slide 32).
#include "core/decompose/bones.h"

#include <cassert>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/convex/hull.h"

namespace solidkit {

std::optional<DominantJoint> dominantJoint(const std::array<uint16_t, 4>& joints, const std::array<double, 4>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    if (!(total > 0)) return std::nullopt;
    std::optional<DominantJoint> best;
    for (size_t a = 0; a < 4; ++a) {
        // A joint's weight over every slot that names it.
        double w = 0;
        for (size_t b = 0; b < 4; ++b)
            if (joints[b] == joints[a]) w += weights[b];
        if (!(w > 0)) continue;
        const double share = w / total;
        if (!best || share > best->share || (share == best->share && joints[a] < best->joint)) best = DominantJoint{joints[a], share};
    }
    return best;
}

BoneDecomposition decomposeByBones(const Mesh& mesh, const BonesOptions& options) {
    assert(mesh.hasSkin() && mesh.skeleton.size() == mesh.joint_names.size());
    const size_t joint_count = mesh.skeleton.size();
    std::vector<std::vector<Vec3>> points(joint_count);
    BoneDecomposition out;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const std::optional<DominantJoint> d = dominantJoint(mesh.joints[v], mesh.weights[v]);
        // note: >= so that --min-weight 1 keeps the vertices bound to one joint alone.
        if (!d || d->joint >= joint_count || !(d->share >= options.min_weight)) {
            ++out.unbound_vertices;
            continue;
        }
        points[d->joint].push_back(mesh.skeleton[d->joint].bind_from_positions.apply(mesh.positions[v]));
    }
    if (out.unbound_vertices == mesh.positions.size())
        throw Error(Errc::Geometry, "no vertex is bound to a joint at weight " + std::to_string(options.min_weight) +
                                        " or more; lower --min-weight");

    out.joints.resize(joint_count);
    SimplifyOptions simplify;
    simplify.float32_corners = options.float32_corners;
    const bool budgeted = options.hull_budget.max_vertices != 0 || options.hull_budget.max_planes != 0 ||
                          options.hull_budget.max_faces_per_vertex != 0;
    parallelChunks(joint_count, 1, options.threads, [&](size_t begin, size_t end) {
        for (size_t j = begin; j < end; ++j) {
            BoneHull& b = out.joints[j];
            b.joint = static_cast<uint32_t>(j);
            b.vertices = points[j].size();
            if (b.vertices < 4) {
                b.skipped = std::to_string(b.vertices) + " vertices, fewer than four";
                continue;
            }
            ConvexHull full;
            try {
                full = convexHull(points[j]);
            } catch (const Error& e) {
                // note: a flat joint is an outcome to report, not a failure of the command.
                if (e.code() != Errc::Geometry) throw;
                b.skipped = std::string("no volume: ") + e.what();
                continue;
            }
            Aabb box;
            for (const Vec3& x : points[j]) box.grow(x);
            const double thickness = 2 * volume(full.polyhedron) / area(full.polyhedron);
            if (!(thickness >= options.min_thickness_rel * box.diagonal())) {
                b.skipped = "no volume: a slab " + std::to_string(thickness) + " thick, below " +
                            std::to_string(options.min_thickness_rel) + " of its diagonal " + std::to_string(box.diagonal());
                continue;
            }
            if (budgeted || options.float32_corners) {
                SimplifiedHull s = simplifyHull(full, SimplifyMode::Outer, options.hull_budget, simplify);
                b.simplified = budgeted && !s.unchanged;
                b.hull = std::move(s.polyhedron);
            } else {
                b.hull = std::move(full.polyhedron);
            }
        }
    });
    return out;
}

}  // namespace solidkit
