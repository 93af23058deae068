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

// a grows to hold b; an empty b (lo = +inf, hi = -inf) changes nothing.
inline void expand(Aabb& a, const Aabb& b) {
    a.lo = min(a.lo, b.lo);
    a.hi = max(a.hi, b.hi);
}

Vec3 centre(const Aabb& b) { return (b.lo + b.hi) * 0.5; }

struct Bin {
    Aabb box;
    uint32_t count = 0;
};

struct Task {
    uint32_t node, begin, end;
    Aabb box, cbox;  // of the primitives' boxes, and of their centroids
};

}  // namespace

Bvh buildBvh(std::span<const Aabb> boxes, const BvhOptions& options) {
    Bvh bvh;
    const auto n = static_cast<uint32_t>(boxes.size());
    if (n == 0) return bvh;
    bvh.order.resize(n);
    // The primitives' boxes and centroids, permuted along with `order` so that
    // every pass over a node reads memory in sequence.
    std::vector<Aabb> box_of(boxes.begin(), boxes.end());
    std::vector<Vec3> centroid(n);
    for (uint32_t i = 0; i < n; ++i) bvh.order[i] = i, centroid[i] = centre(boxes[i]);
    const uint32_t bins = std::max<uint32_t>(2, options.bins);
    std::vector<Bin> bin(3 * bins);
    std::vector<Aabb> right_box(bins);
    std::vector<uint32_t> right_count(bins);

    Task root{0, 0, n, {}, {}};
    for (uint32_t i = 0; i < n; ++i) expand(root.box, box_of[i]), root.cbox.grow(centroid[i]);
    bvh.nodes.reserve(2 * n / std::max<uint32_t>(1, options.max_leaf) + 1);
    bvh.nodes.emplace_back();
    std::vector<Task> stack{root};
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        const Aabb& box = task.box;
        const Aabb& cbox = task.cbox;
        bvh.nodes[task.node].setBox(box);
        const uint32_t count = task.end - task.begin;
        auto makeLeaf = [&] {
            bvh.nodes[task.node].start = task.begin;
            bvh.nodes[task.node].count = count;
        };
        if (count == 1) {
            makeLeaf();
            continue;
        }
        // Bin the centroids on all three axes in one pass, then sweep each axis.
        const Vec3 extent = cbox.extent();
        Vec3 scale;
        for (int axis = 0; axis < 3; ++axis) scale[axis] = extent[axis] > 0 ? bins / extent[axis] : 0;
        auto binOf = [&](double c, int axis) {
            return std::min(static_cast<uint32_t>((c - cbox.lo[axis]) * scale[axis]), bins - 1);
        };
        std::fill(bin.begin(), bin.end(), Bin{});
        for (uint32_t i = task.begin; i < task.end; ++i)
            for (int axis = 0; axis < 3; ++axis) {
                Bin& b = bin[axis * bins + binOf(centroid[i][axis], axis)];
                expand(b.box, box_of[i]);
                ++b.count;
            }
        double best_cost = kInf;
        int best_axis = -1;
        uint32_t best_bin = 0;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > 0)) continue;
            const Bin* axis_bins = bin.data() + axis * bins;
            Aabb acc;
            uint32_t acc_count = 0;
            for (uint32_t b = bins; b-- > 1;) {
                expand(acc, axis_bins[b].box);
                acc_count += axis_bins[b].count;
                right_box[b] = acc, right_count[b] = acc_count;
            }
            acc = Aabb{};
            acc_count = 0;
            for (uint32_t b = 1; b < bins; ++b) {  // split between bin b - 1 and bin b
                expand(acc, axis_bins[b - 1].box);
                acc_count += axis_bins[b - 1].count;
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
        // Partition in place (order, boxes and centroids together), growing the
        // children's boxes on the way.
        Task left{0, task.begin, 0, {}, {}}, right{0, 0, task.end, {}, {}};
        uint32_t lo = task.begin, hi = task.end;
        while (lo < hi) {
            if (binOf(centroid[lo][best_axis], best_axis) < best_bin) {
                expand(left.box, box_of[lo]), left.cbox.grow(centroid[lo]);
                ++lo;
            } else {
                --hi;
                std::swap(bvh.order[lo], bvh.order[hi]);
                std::swap(box_of[lo], box_of[hi]);
                std::swap(centroid[lo], centroid[hi]);
                expand(right.box, box_of[hi]), right.cbox.grow(centroid[hi]);
            }
        }
        left.end = right.begin = lo;
        // The two children sit next to each other: start and start + 1.
        const auto first = static_cast<uint32_t>(bvh.nodes.size());
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        bvh.nodes[task.node].start = first;
        bvh.nodes[task.node].count = 0;
        left.node = first, right.node = first + 1;
        stack.push_back(right);
        stack.push_back(left);
    }
    return bvh;
}

}  // namespace solidkit
