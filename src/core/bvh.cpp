// Binned SAH construction (Wald 2007), iteratively with an explicit stack, and
// the robust slab test of Ize (2013).
#include "core/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double halfArea(const Aabb& b) {
    if (b.empty()) return 0;
    const Vec3 e = b.hi - b.lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

Aabb merged(Aabb a, const Aabb& b) {
    if (!b.empty()) a.grow(b.lo), a.grow(b.hi);
    return a;
}

Vec3 centre(const Aabb& b) { return (b.lo + b.hi) * 0.5; }

struct Bin {
    Aabb box;
    uint32_t count = 0;
};

struct Task {
    uint32_t node, begin, end;
};

}  // namespace

Bvh buildBvh(std::span<const Aabb> boxes, const BvhOptions& options) {
    Bvh bvh;
    const auto n = static_cast<uint32_t>(boxes.size());
    if (n == 0) return bvh;
    bvh.order.resize(n);
    std::vector<Vec3> centroid(n);
    for (uint32_t i = 0; i < n; ++i) bvh.order[i] = i, centroid[i] = centre(boxes[i]);
    const uint32_t bins = std::max<uint32_t>(2, options.bins);
    std::vector<Bin> bin(bins);
    std::vector<Aabb> right_box(bins);
    std::vector<uint32_t> right_count(bins);

    bvh.nodes.reserve(2 * n / std::max<uint32_t>(1, options.max_leaf) + 1);
    bvh.nodes.emplace_back();
    std::vector<Task> stack{{0, 0, n}};
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        Aabb box, cbox;
        for (uint32_t i = task.begin; i < task.end; ++i) {
            box = merged(box, boxes[bvh.order[i]]);
            cbox.grow(centroid[bvh.order[i]]);
        }
        bvh.nodes[task.node].box = box;
        const uint32_t count = task.end - task.begin;
        auto makeLeaf = [&] {
            bvh.nodes[task.node].start = task.begin;
            bvh.nodes[task.node].count = count;
        };
        if (count == 1) {
            makeLeaf();
            continue;
        }
        // The best binned split over the three axes.
        double best_cost = kInf;
        int best_axis = -1;
        uint32_t best_bin = 0;
        const Vec3 extent = cbox.extent();
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > 0)) continue;
            const double scale = bins / extent[axis];
            auto binOf = [&](uint32_t p) {
                const auto b = static_cast<uint32_t>((centroid[p][axis] - cbox.lo[axis]) * scale);
                return std::min(b, bins - 1);
            };
            std::fill(bin.begin(), bin.end(), Bin{});
            for (uint32_t i = task.begin; i < task.end; ++i) {
                Bin& b = bin[binOf(bvh.order[i])];
                b.box = merged(b.box, boxes[bvh.order[i]]);
                ++b.count;
            }
            Aabb acc;
            uint32_t acc_count = 0;
            for (uint32_t b = bins; b-- > 1;) {
                acc = merged(acc, bin[b].box);
                acc_count += bin[b].count;
                right_box[b] = acc, right_count[b] = acc_count;
            }
            acc = Aabb{};
            acc_count = 0;
            for (uint32_t b = 1; b < bins; ++b) {  // split between bin b - 1 and bin b
                acc = merged(acc, bin[b - 1].box);
                acc_count += bin[b - 1].count;
                if (acc_count == 0 || right_count[b] == 0) continue;
                const double cost = halfArea(acc) * acc_count + halfArea(right_box[b]) * right_count[b];
                if (cost < best_cost) best_cost = cost, best_axis = axis, best_bin = b;
            }
        }
        const double area = halfArea(box);
        const double split_cost = options.traversal_cost + (area > 0 ? best_cost / area : 0);
        if (best_axis < 0 || (count <= options.max_leaf && split_cost >= count)) {
            makeLeaf();  // coincident centroids, or splitting does not pay
            continue;
        }
        const double scale = bins / extent[best_axis];
        const auto mid_it = std::partition(bvh.order.begin() + task.begin, bvh.order.begin() + task.end, [&](uint32_t p) {
            const auto b = std::min(static_cast<uint32_t>((centroid[p][best_axis] - cbox.lo[best_axis]) * scale), bins - 1);
            return b < best_bin;
        });
        const auto mid = static_cast<uint32_t>(mid_it - bvh.order.begin());
        // The two children sit next to each other: start and start + 1.
        const auto first = static_cast<uint32_t>(bvh.nodes.size());
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        bvh.nodes[task.node].start = first;
        bvh.nodes[task.node].count = 0;
        stack.push_back({first + 1, mid, task.end});
        stack.push_back({first, task.begin, mid});
    }
    return bvh;
}

bool rayBox(const Aabb& box, Vec3 origin, Vec3 inverse, double& t0, double& t1) {
    constexpr double kGamma3 = 3 * 0x1p-53 / (1 - 3 * 0x1p-53);
    for (int k = 0; k < 3; ++k) {
        double near = (box.lo[k] - origin[k]) * inverse[k];
        double far = (box.hi[k] - origin[k]) * inverse[k];
        if (near > far) std::swap(near, far);
        far *= 1 + 2 * kGamma3;
        // NaN (0 · inf, a ray in the slab's plane) leaves the interval as it is.
        if (near > t0) t0 = near;
        if (far < t1) t1 = far;
        if (!(t0 <= t1)) return false;
    }
    return true;
}

}  // namespace solidkit
