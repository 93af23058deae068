// Binned SAH construction (Wald 2007), iteratively with an explicit stack, and
// its spatial-split variant (Stich et al. 2009).
#include "core/spatial/bvh.h"

#include "core/base/error.h"
#include "core/base/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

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

// A primitive's box as the build keeps it: in float, rounded outward as a
// node's box is (FloatBox), half the memory of the build's largest array.
// Rounding outward commutes with the union (it is monotone), so every node's
// box is the one the double boxes give.
inline void expand(Aabb& a, const FloatBox& b) {
    for (int k = 0; k < 3; ++k) {
        a.lo[k] = std::min(a.lo[k], static_cast<double>(b.lo[k]));
        a.hi[k] = std::max(a.hi[k], static_cast<double>(b.hi[k]));
    }
}

struct Bin {
    Aabb box;
    uint32_t count = 0;
};

struct Task {
    uint32_t node, begin, end;
    Aabb box, cbox;  // of the primitives' boxes, and of their centroids
};

// The cheapest split found so far: between bin `bin` - 1 and bin `bin` of
// `axis`, and (where asked for) the two sides' boxes; cost is Σ side area × side count (axis -1:
// none found).
struct Split {
    double cost = kInf;
    int axis = -1;
    uint32_t bin = 0;
    Aabb left, right;
};

// The binned SAH sweep over one axis' `bins` bins, shared by both builds:
// bin k's box is box(k); a split between bin k - 1 and bin k has on its left
// Σ enter(j) for j < k and on its right Σ leave(j) for j >= k (one count per
// bin for an object split; for a spatial one, the references that start and
// that end in the bin). Splits with an empty side are skipped; one strictly
// cheaper than `best` replaces it. `right_box` and `right_count` are scratch
// of `bins` entries. With KeepBoxes the best split's two boxes are kept too.
template <bool KeepBoxes, class BoxOf, class Enter, class Leave>
void sweepBins(int axis, uint32_t bins, BoxOf box, Enter enter, Leave leave, std::vector<Aabb>& right_box,
               std::vector<uint32_t>& right_count, Split& best) {
    Aabb acc;
    uint32_t n = 0;
    for (uint32_t k = bins; k-- > 1;) {
        expand(acc, box(k));
        n += leave(k);
        right_box[k] = acc, right_count[k] = n;
    }
    acc = Aabb{};
    n = 0;
    for (uint32_t k = 1; k < bins; ++k) {  // split between bin k - 1 and bin k
        expand(acc, box(k - 1));
        n += enter(k - 1);
        if (n == 0 || right_count[k] == 0) continue;
        const double cost = halfArea(acc) * n + halfArea(right_box[k]) * right_count[k];
        if (!(cost < best.cost)) continue;
        best.cost = cost, best.axis = axis, best.bin = k;
        if constexpr (KeepBoxes) best.left = acc, best.right = right_box[k];
    }
}

// The bin of centroid coordinate c on an axis whose centroids start at lo, at
// `scale` bins per unit.
inline uint32_t binOf(double c, double lo, double scale, uint32_t bins) {
    return std::min(static_cast<uint32_t>((c - lo) * scale), bins - 1);
}

}  // namespace

namespace {

using NodeVector = std::vector<BvhNode>;

// Splits nodes of one hierarchy. The primitives' order, boxes and centroids are
// shared arrays permuted in place; tasks own disjoint ranges of them, so
// builders may run on different subtrees at once. Each builder has its own bins.
template <class Box>
class BinnedBuilder {
public:
    BinnedBuilder(std::vector<uint32_t>& order, std::vector<Box>& box_of, std::vector<Vec3>& centroid, const BvhOptions& options)
        : order_(order), box_of_(box_of), centroid_(centroid), options_(options), bins_(std::max<uint32_t>(2, options.bins)),
          bin_(3 * bins_), right_box_(bins_), right_count_(bins_) {}

    // Sets task's node (in `nodes`) to a leaf, or splits it: appends its two
    // children (adjacent) to `nodes` and returns true with their tasks.
    bool step(const Task& task, NodeVector& nodes, Task& left, Task& right) {
        const Aabb& box = task.box;
        const Aabb& cbox = task.cbox;
        nodes[task.node].setBox(box);
        const uint32_t count = task.end - task.begin;
        auto makeLeaf = [&] {
            nodes[task.node].start = task.begin;
            nodes[task.node].count = count;
            return false;
        };
        if (count == 1) return makeLeaf();
        // Bin the centroids on all three axes in one pass, then sweep each axis.
        const Vec3 extent = cbox.extent();
        Vec3 scale;
        for (int axis = 0; axis < 3; ++axis) scale[axis] = extent[axis] > 0 ? bins_ / extent[axis] : 0;
        auto bin = [&](double c, int axis) { return binOf(c, cbox.lo[axis], scale[axis], bins_); };
        std::fill(bin_.begin(), bin_.end(), Bin{});
        const double axis_lo[3] = {cbox.lo.x, cbox.lo.y, cbox.lo.z}, axis_scale[3] = {scale.x, scale.y, scale.z};
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const double c[3] = {centroid_[i].x, centroid_[i].y, centroid_[i].z};
            for (int axis = 0; axis < 3; ++axis) {
                Bin& b = bin_[axis * bins_ + binOf(c[axis], axis_lo[axis], axis_scale[axis], bins_)];
                expand(b.box, box_of_[i]);
                ++b.count;
            }
        }
        Split best;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(extent[axis] > 0)) continue;
            const Bin* axis_bins = bin_.data() + axis * bins_;
            auto count_of = [&](uint32_t k) { return axis_bins[k].count; };
            sweepBins<false>(axis, bins_, [&](uint32_t k) -> const Aabb& { return axis_bins[k].box; }, count_of, count_of,
                             right_box_, right_count_, best);
        }
        const double area = halfArea(box);
        const double split_cost = options_.traversal_cost + (area > 0 ? best.cost / area : 0);
        if (best.axis < 0 || (count <= options_.max_leaf && split_cost >= count)) return makeLeaf();
        const int best_axis = best.axis;
        const uint32_t best_bin = best.bin;
        // Partition in place (order, boxes and centroids together), growing the
        // children's boxes on the way.
        left = Task{0, task.begin, 0, {}, {}};
        right = Task{0, 0, task.end, {}, {}};
        uint32_t lo = task.begin, hi = task.end;
        while (lo < hi) {
            if (bin(centroid_[lo][best_axis], best_axis) < best_bin) {
                expand(left.box, box_of_[lo]), left.cbox.grow(centroid_[lo]);
                ++lo;
            } else {
                --hi;
                std::swap(order_[lo], order_[hi]);
                std::swap(box_of_[lo], box_of_[hi]);
                std::swap(centroid_[lo], centroid_[hi]);
                expand(right.box, box_of_[hi]), right.cbox.grow(centroid_[hi]);
            }
        }
        left.end = right.begin = lo;
        const auto first = static_cast<uint32_t>(nodes.size());
        nodes.emplace_back();
        nodes.emplace_back();
        nodes[task.node].start = first;
        nodes[task.node].count = 0;
        left.node = first, right.node = first + 1;
        return true;
    }

    // The whole subtree of `task`, depth first, into `nodes`.
    void subtree(const Task& task, NodeVector& nodes) {
        std::vector<Task> stack{task};
        while (!stack.empty()) {
            const Task t = stack.back();
            stack.pop_back();
            Task l, r;
            if (step(t, nodes, l, r)) stack.push_back(r), stack.push_back(l);
        }
    }

private:
    std::vector<uint32_t>& order_;
    std::vector<Box>& box_of_;
    std::vector<Vec3>& centroid_;
    const BvhOptions& options_;
    uint32_t bins_;
    std::vector<Bin> bin_;
    std::vector<Aabb> right_box_;
    std::vector<uint32_t> right_count_;
};

// Subtrees the top of the tree is cut into before they are built in parallel:
// a constant, so that the tree is the same for any number of threads.
constexpr size_t kSubtrees = 16;
constexpr uint32_t kParallelMin = 4096;  // smaller nodes are not worth a task of their own

inline void store(Aabb& out, const Aabb& b) { out = b; }
inline void store(FloatBox& out, const Aabb& b) { out = FloatBox::around(b); }

// buildBvh over n primitives whose boxes box(i) gives (an Aabb), kept as Box
// (FloatBox or Aabb) while the tree is built.
template <class Box, class BoxOf>
Bvh buildWithBoxes(uint32_t n, BoxOf box, const BvhOptions& options) {
    Bvh bvh;
    bvh.order.resize(n);
    // The primitives' boxes and centroids, permuted along with `order` so that
    // every pass over a node reads memory in sequence.
    std::vector<Box> box_of(n);
    std::vector<Vec3> centroid(n);
    for (uint32_t i = 0; i < n; ++i) {
        const Aabb b = box(i);
        bvh.order[i] = i, centroid[i] = centre(b);
        store(box_of[i], b);
    }
    Task root{0, 0, n, {}, {}};
    for (uint32_t i = 0; i < n; ++i) expand(root.box, box_of[i]), root.cbox.grow(centroid[i]);
    bvh.nodes.reserve(2 * n / std::max<uint32_t>(1, options.max_leaf) + 1);
    bvh.nodes.emplace_back();

    // 1. The top, serially: split the largest open node (the first of equals)
    //    until there are kSubtrees or none is large.
    BinnedBuilder<Box> top(bvh.order, box_of, centroid, options);
    std::vector<Task> open{root};
    for (;;) {
        size_t largest = 0;
        for (size_t i = 1; i < open.size(); ++i)
            if (open[i].end - open[i].begin > open[largest].end - open[largest].begin) largest = i;
        if (open.size() >= kSubtrees || open[largest].end - open[largest].begin < kParallelMin) break;
        const Task t = open[largest];
        open.erase(open.begin() + static_cast<std::ptrdiff_t>(largest));
        Task l, r;
        if (top.step(t, bvh.nodes, l, r)) {
            open.insert(open.begin() + static_cast<std::ptrdiff_t>(largest), {l, r});
        } else if (open.empty()) {
            return bvh;  // the root is a leaf
        }
    }
    // 2. Each open node's subtree into a node array of its own, in parallel
    //    (their primitive ranges are disjoint).
    std::vector<NodeVector> local(open.size());
    parallelChunks(open.size(), 1, options.threads, [&](size_t begin, size_t end) {
        BinnedBuilder<Box> builder(bvh.order, box_of, centroid, options);
        for (size_t i = begin; i < end; ++i) {
            Task t = open[i];
            t.node = 0;
            // At most 2n - 1 nodes for n primitives: reserved, never grown
            // (pages of it that no node reaches are never touched).
            local[i].reserve(2 * size_t{t.end - t.begin} - 1);
            local[i].emplace_back();
            builder.subtree(t, local[i]);
        }
    });
    // 3. Stitch them in, in the order of `open`: a subtree's root replaces its
    //    placeholder, the rest is appended with its child indices moved. The
    //    builder's boxes and centroids go first, and the nodes are allocated
    //    once at their size: the peak of the build is then the subtrees and
    //    their copy, not also the doubling of a growing array.
    std::vector<Box>().swap(box_of);
    std::vector<Vec3>().swap(centroid);
    size_t total = bvh.nodes.size();
    for (const NodeVector& sub : local) total += sub.size() - 1;
    bvh.nodes.reserve(total);
    for (size_t i = 0; i < open.size(); ++i) {
        const NodeVector& sub = local[i];
        const auto offset = static_cast<uint32_t>(bvh.nodes.size()) - 1;  // local index k >= 1 lands at offset + k
        auto moved = [&](BvhNode node) {
            if (!node.leaf()) node.start += offset;
            return node;
        };
        bvh.nodes[open[i].node] = moved(sub[0]);
        for (size_t k = 1; k < sub.size(); ++k) bvh.nodes.push_back(moved(sub[k]));
        NodeVector().swap(local[i]);
    }
    return bvh;
}

// The boxes are kept in float while the tree is built when every one is
// within float's range, in double otherwise (coordinates beyond 3.4e38,
// which float would saturate, and the surface area heuristic with them).
template <class BoxOf>
Bvh buildBinned(size_t count, BoxOf box, const BvhOptions& options) {
    if (count >= UINT32_MAX)
        throw Error(Errc::Geometry, std::to_string(count) + " primitives: more than a tree's 32-bit indices hold; split the input");
    const auto n = static_cast<uint32_t>(count);
    if (n == 0) return {};
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    bool in_float = true;
    for (uint32_t i = 0; i < n && in_float; ++i) {
        const Aabb b = box(i);
        for (int k = 0; k < 3; ++k) in_float = in_float && std::abs(b.lo[k]) <= kFloatMax && std::abs(b.hi[k]) <= kFloatMax;
    }
    return in_float ? buildWithBoxes<FloatBox>(n, box, options) : buildWithBoxes<Aabb>(n, box, options);
}

}  // namespace

Bvh buildBvh(std::span<const Aabb> boxes, const BvhOptions& options) {
    return buildBinned(boxes.size(), [&](uint32_t i) { return boxes[i]; }, options);
}

Bvh buildBvh(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles, const BvhOptions& options) {
    return buildBinned(triangles.size(), [&](uint32_t i) {
        Aabb b;
        for (uint32_t v : triangles[i]) b.grow(positions[v]);
        return b;
    }, options);
}

namespace {

struct Ref {
    Aabb box;  // of the piece of the triangle this reference stands for
    uint32_t tri;
};

// A bound of triangle (a, b, c) ∩ `box` for a box that differs from the
// triangle's own bound on `axis` only: the triangle clipped to the slab
// box.lo[axis] <= x[axis] <= box.hi[axis] (Sutherland-Hodgman against those two
// planes), bounded, intersected with `box`, and widened by 1e-12 of the
// triangle's size so that the pieces of a triangle always cover it despite
// rounding. Empty when nothing is left.
Aabb clippedBox(Vec3 a, Vec3 b, Vec3 c, const Aabb& box, int axis) {
    Vec3 buf[2][5] = {{a, b, c}};
    int n = 3, cur = 0;
    for (int side = 0; side < 2 && n > 0; ++side) {
        const double plane = side == 0 ? box.lo[axis] : box.hi[axis];
        const Vec3* poly = buf[cur];
        Vec3* out = buf[1 - cur];
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const Vec3 p = poly[i], q = poly[(i + 1) % n];
            const bool ip = side == 0 ? p[axis] >= plane : p[axis] <= plane;
            const bool iq = side == 0 ? q[axis] >= plane : q[axis] <= plane;
            if (ip) out[m++] = p;
            if (ip != iq) {
                Vec3 x = p + (q - p) * ((plane - p[axis]) / (q[axis] - p[axis]));
                x[axis] = plane;
                out[m++] = x;
            }
        }
        n = m;
        cur = 1 - cur;
    }
    Aabb out;
    for (int i = 0; i < n; ++i) out.grow(buf[cur][i]);
    if (out.empty()) return out;
    Aabb whole;
    whole.grow(a), whole.grow(b), whole.grow(c);
    const Vec3 e = whole.extent();
    const double pad = 1e-12 * std::max({e.x, e.y, e.z});
    const Vec3 p3{pad, pad, pad};
    out.lo = max(out.lo, box.lo) - p3;
    out.hi = min(out.hi, box.hi) + p3;
    if (!(out.lo.x <= out.hi.x && out.lo.y <= out.hi.y && out.lo.z <= out.hi.z)) return Aabb{};
    return out;
}

Aabb overlap(const Aabb& a, const Aabb& b) {
    Aabb o;
    o.lo = max(a.lo, b.lo);
    o.hi = min(a.hi, b.hi);
    return o;
}

struct SpatialTask {
    uint32_t node;
    std::vector<Ref> refs;
};

// The SBVH's builder: one node at a time, depth first, each node's references
// (pieces of triangles) owned by its task.
class SpatialBuilder {
public:
    SpatialBuilder(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles, const BvhOptions& options)
        : positions_(positions), triangles_(triangles), options_(options), bins_(std::max<uint32_t>(2, options.bins)),
          bin_(bins_), right_box_(bins_), right_count_(bins_), sbox_(bins_), enter_(bins_), leave_(bins_) {}

    Bvh build() {
        std::vector<Ref> root = rootRefs();
        Aabb root_box;
        for (const Ref& r : root) expand(root_box, r.box);
        min_overlap_ = options_.spatial_alpha * halfArea(root_box);
        budget_ = static_cast<long long>(options_.max_duplication * static_cast<double>(triangles_.size()));
        bvh_.nodes.emplace_back();
        std::vector<SpatialTask> stack;
        stack.push_back({0, std::move(root)});
        while (!stack.empty()) {
            SpatialTask task = std::move(stack.back());
            stack.pop_back();
            std::vector<Ref> left, right;
            if (!split(task, left, right)) continue;
            const auto first = static_cast<uint32_t>(bvh_.nodes.size());
            bvh_.nodes.emplace_back();
            bvh_.nodes.emplace_back();
            bvh_.nodes[task.node].start = first;
            bvh_.nodes[task.node].count = 0;
            stack.push_back({first + 1, std::move(right)});
            stack.push_back({first, std::move(left)});
        }
        return std::move(bvh_);
    }

private:
    Vec3 corner(uint32_t t, int k) const { return positions_[triangles_[t][static_cast<size_t>(k)]]; }
    Aabb clipped(const Ref& r, const Aabb& slab, int axis) const {
        return clippedBox(corner(r.tri, 0), corner(r.tri, 1), corner(r.tri, 2), slab, axis);
    }

    // One reference per triangle, its whole box.
    std::vector<Ref> rootRefs() const {
        std::vector<Ref> root(triangles_.size());
        for (size_t t = 0; t < triangles_.size(); ++t) {
            for (uint32_t v : triangles_[t]) root[t].box.grow(positions_[v]);
            root[t].tri = static_cast<uint32_t>(t);
        }
        return root;
    }

    // Sets the task's node box; makes it a leaf (false) or splits its
    // references into left and right (true).
    bool split(SpatialTask& task, std::vector<Ref>& left, std::vector<Ref>& right) {
        std::vector<Ref>& refs = task.refs;
        Aabb box, cbox;
        for (const Ref& r : refs) expand(box, r.box), cbox.grow(centre(r.box));
        bvh_.nodes[task.node].setBox(box);
        const auto count = static_cast<uint32_t>(refs.size());
        auto makeLeaf = [&] {
            bvh_.nodes[task.node].start = static_cast<uint32_t>(bvh_.order.size());
            bvh_.nodes[task.node].count = count;
            for (const Ref& r : refs) bvh_.order.push_back(r.tri);
            return false;
        };
        if (count == 1) return makeLeaf();
        const Split object = objectSplit(refs, cbox);
        Split spatial;
        if (budget_ > 0 && (object.axis < 0 || halfArea(overlap(object.left, object.right)) > min_overlap_))
            spatial = spatialSplit(refs, box);
        const double area = halfArea(box);
        const double best = std::min(object.cost, spatial.cost);
        const double split_cost = options_.traversal_cost + (area > 0 ? best / area : 0);
        if ((object.axis < 0 && spatial.axis < 0) || (count <= options_.max_leaf && split_cost >= count)) return makeLeaf();
        if (spatial.axis >= 0 && spatial.cost < object.cost) partitionSpatial(refs, spatial.axis, planeOf(box, spatial), left, right);
        if (left.empty() || right.empty()) {  // the object split (also when a spatial one came out one-sided)
            left.clear(), right.clear();
            if (object.axis < 0) return makeLeaf();
            partitionObject(refs, cbox, object, left, right);
        }
        refs.clear();
        refs.shrink_to_fit();
        return true;
    }

    // The best object split (binned centroids), with its children's boxes.
    Split objectSplit(const std::vector<Ref>& refs, const Aabb& cbox) {
        const Vec3 cext = cbox.extent();
        Split best;
        for (int axis = 0; axis < 3; ++axis) {
            if (!(cext[axis] > 0)) continue;
            const double scale = bins_ / cext[axis];
            std::fill(bin_.begin(), bin_.end(), Bin{});
            for (const Ref& r : refs) {
                Bin& x = bin_[binOf(centre(r.box)[axis], cbox.lo[axis], scale, bins_)];
                expand(x.box, r.box);
                ++x.count;
            }
            auto count_of = [&](uint32_t k) { return bin_[k].count; };
            sweepBins<true>(axis, bins_, [&](uint32_t k) -> const Aabb& { return bin_[k].box; }, count_of, count_of, right_box_,
                            right_count_, best);
        }
        return best;
    }

    // The best spatial split: along the node's longest axis only, a third of
    // the clipping for nearly all of the benefit (the longest axis cuts the
    // largest areas). Each reference is clipped into every bin it spans.
    Split spatialSplit(const std::vector<Ref>& refs, const Aabb& box) {
        Split best;
        const Vec3 ext = box.extent();
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        if (!(ext[axis] > 0)) return best;
        const double width = ext[axis] / bins_;
        auto bin = [&](double x) { return std::min(static_cast<uint32_t>(std::max(0.0, (x - box.lo[axis]) / width)), bins_ - 1); };
        std::fill(sbox_.begin(), sbox_.end(), Aabb{});
        std::fill(enter_.begin(), enter_.end(), 0);
        std::fill(leave_.begin(), leave_.end(), 0);
        for (const Ref& r : refs) {
            const uint32_t first = bin(r.box.lo[axis]), last = bin(r.box.hi[axis]);
            ++enter_[first], ++leave_[last];
            for (uint32_t k = first; k <= last; ++k) {
                Aabb slab = r.box;
                slab.lo[axis] = std::max(r.box.lo[axis], box.lo[axis] + width * k);
                slab.hi[axis] = std::min(r.box.hi[axis], k + 1 == bins_ ? box.hi[axis] : box.lo[axis] + width * (k + 1));
                expand(sbox_[k], first == last ? r.box : clipped(r, slab, axis));
            }
        }
        sweepBins<false>(
            axis, bins_, [&](uint32_t k) -> const Aabb& { return sbox_[k]; }, [&](uint32_t k) { return enter_[k]; },
            [&](uint32_t k) { return leave_[k]; }, right_box_, right_count_, best);
        return best;
    }

    double planeOf(const Aabb& box, const Split& spatial) const {
        return box.lo[spatial.axis] + box.extent()[spatial.axis] / bins_ * spatial.bin;
    }

    // References wholly on one side go there; one that straddles the plane is
    // clipped into a piece on each side (counted against the budget).
    void partitionSpatial(const std::vector<Ref>& refs, int axis, double plane, std::vector<Ref>& left, std::vector<Ref>& right) {
        for (const Ref& r : refs) {
            if (r.box.hi[axis] <= plane) {
                left.push_back(r);
            } else if (r.box.lo[axis] >= plane) {
                right.push_back(r);
            } else {
                Aabb l = r.box, h = r.box;
                l.hi[axis] = plane;
                h.lo[axis] = plane;
                const Aabb lb = clipped(r, l, axis), hb = clipped(r, h, axis);
                if (!lb.empty()) left.push_back({lb, r.tri});
                if (!hb.empty()) right.push_back({hb, r.tri});
                if (!lb.empty() && !hb.empty()) --budget_;
            }
        }
    }

    void partitionObject(const std::vector<Ref>& refs, const Aabb& cbox, const Split& object, std::vector<Ref>& left,
                         std::vector<Ref>& right) const {
        const int axis = object.axis;
        const double scale = bins_ / cbox.extent()[axis];
        for (const Ref& r : refs) (binOf(centre(r.box)[axis], cbox.lo[axis], scale, bins_) < object.bin ? left : right).push_back(r);
    }

    std::span<const Vec3> positions_;
    std::span<const std::array<uint32_t, 3>> triangles_;
    const BvhOptions& options_;
    uint32_t bins_;
    std::vector<Bin> bin_;
    std::vector<Aabb> right_box_;
    std::vector<uint32_t> right_count_;
    std::vector<Aabb> sbox_;
    std::vector<uint32_t> enter_, leave_;
    double min_overlap_ = 0;
    long long budget_ = 0;
    Bvh bvh_;
};

}  // namespace

Bvh buildSpatialBvh(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles,
                    const BvhOptions& options) {
    if (triangles.empty()) return {};
    if (triangles.size() >= UINT32_MAX)
        throw Error(Errc::Geometry, std::to_string(triangles.size()) + " triangles: more than a tree's 32-bit indices hold; split the mesh");
    return SpatialBuilder(positions, triangles, options).build();
}

}  // namespace solidkit
