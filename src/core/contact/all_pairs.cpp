// Every pair of a set of convex parts: the broad phase over their boxes and
// contact() on the pairs it leaves.
#include "core/contact/all_pairs.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "core/base/parallel.h"
#include "core/spatial/triangle_tree.h"

namespace solidkit {

AllPairs allPairs(std::span<const ConvexShape> parts, const AffineMap& pose, double margin,
                  const ContactOptions& options, int threads) {
    const size_t n = parts.size();
    std::vector<Aabb> boxes(n);
    for (size_t i = 0; i < n; ++i) {
        for (const Vec3& p : parts[i].corners()) boxes[i].grow(pose.apply(p));
        const double grow = margin / 2 + contactTolerance(parts[i], pose, parts[i], pose, options.rel_tol);
        boxes[i].lo -= Vec3{grow, grow, grow};
        boxes[i].hi += Vec3{grow, grow, grow};
    }
    // The tree's leaves hold boxes whose union may meet where the two boxes
    // do not: each pair it proposes is tested box against box.
    std::vector<std::pair<uint32_t, uint32_t>> candidates;
    if (n > 1) {
        BvhOptions tree_options;
        tree_options.threads = threads;  // the build's threads too: on one thread, one
        // A set of parts is small for the tree (a decomposition has hundreds
        // or thousands): 8 candidate planes per axis build it in half the
        // time of the default 32 and propose about as many pairs (10,622
        // against 10,705 on 1146 pieces).
        tree_options.bins = 8;
        const TriangleTree tree(boxes, tree_options);
        tree.selfPairs([&](uint32_t si, uint32_t sj) {
            uint32_t i = tree.primitive(si), j = tree.primitive(sj);
            if (i > j) std::swap(i, j);
            const Aabb &bi = boxes[i], &bj = boxes[j];
            if (bi.lo.x <= bj.hi.x && bj.lo.x <= bi.hi.x && bi.lo.y <= bj.hi.y && bj.lo.y <= bi.hi.y &&
                bi.lo.z <= bj.hi.z && bj.lo.z <= bi.hi.z)
                candidates.push_back({i, j});
        });
    }
    std::sort(candidates.begin(), candidates.end());

    // Each part posed once, for all its pairs.
    std::vector<PosedShape> placed(n);
    parallelChunks(n, 64, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) placed[i] = posed(parts[i], pose);
    });
    // A pair that a support point proves farther apart than the margin plus
    // its tolerance (contactWithin) is not near, and gets no full contact;
    // every other pair does.
    std::vector<std::optional<Contact>> results(candidates.size());
    parallelChunks(candidates.size(), 16, threads, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) {
            const PosedShape &a = placed[candidates[k].first], &b = placed[candidates[k].second];
            const double tol = contactTolerance(*a.shape, a.pose, *b.shape, b.pose, options.rel_tol);
            results[k] = contactWithin(a, b, margin + tol, options);
        }
    });
    AllPairs out;
    out.candidates = candidates.size();
    out.near.reserve(static_cast<size_t>(std::count_if(results.begin(), results.end(), [](const auto& r) { return r.has_value(); })));
    for (size_t k = 0; k < candidates.size(); ++k) {
        if (!results[k]) continue;
        Contact& c = *results[k];
        out.gjk_exhausted += c.gjk_exhausted ? 1 : 0;
        if (c.state == Contact::State::Apart && c.distance > margin) continue;
        out.near.push_back({candidates[k].first, candidates[k].second, std::move(c)});
    }
    return out;
}

}  // namespace solidkit
