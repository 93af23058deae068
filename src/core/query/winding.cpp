// Winding number by a BVH with per-node far-field expansions (to second order,
// after Barill et al. 2018), exact solid angles near the point; point-to-surface
// distance by the same hierarchy (Ericson's closest point on a triangle).
#include "core/query/winding.h"

#include "core/spatial/distance.h"
#include "core/base/small_stack.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Solid angle of triangle (a, b, c) seen from the origin, signed: positive when
// the origin is on the side the counter-clockwise normal points away from
// (behind the triangle: "inside" for an outward surface). Van Oosterom and
// Strackee (1983): tan(Ω/2) = a·(b × c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|).
double solidAngle(Vec3 a, Vec3 b, Vec3 c) {
    const double la = length(a), lb = length(b), lc = length(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    return 2 * std::atan2(num, den);
}

// m += a ⊗ b (m[i][j] += a_i b_j).
void addOuter(Mat3& m, Vec3 a, Vec3 b) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] += a[i] * b[j];
}

double boxSquaredDistance(const Aabb& box, Vec3 p) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = std::max({box.lo[k] - p[k], 0.0, p[k] - box.hi[k]});
        s += d * d;
    }
    return s;
}

}  // namespace

WindingNumber::WindingNumber(std::span<const Vec3> positions, std::span<const Triangle> triangles, const WindingOptions& options)
    : beta_(options.beta) {
    std::vector<Aabb> boxes(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t)
        for (uint32_t v : triangles[t]) boxes[t].grow(positions[v]);
    bvh_ = buildBvh(boxes);
    tri_.reserve(triangles.size());
    for (uint32_t t : bvh_.order) tri_.push_back({positions[triangles[t][0]], positions[triangles[t][1]], positions[triangles[t][2]]});
    // Dipoles bottom up: children always come after their parent.
    dipole_.resize(bvh_.nodes.size());
    std::vector<double> area(bvh_.nodes.size(), 0);
    for (size_t i = bvh_.nodes.size(); i-- > 0;) {
        const BvhNode& n = bvh_.nodes[i];
        Dipole& d = dipole_[i];
        if (n.leaf()) {
            Vec3 weighted, unweighted;
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed& p = tri_[k];
                const Vec3 an = cross(p.b - p.a, p.c - p.a) * 0.5;
                const double a = length(an);
                d.normal += an;
                weighted += (p.a + p.b + p.c) * (a / 3);
                unweighted += (p.a + p.b + p.c) / 3.0;
                area[i] += a;
            }
            d.centre = area[i] > 0 ? weighted / area[i] : unweighted / static_cast<double>(n.count);
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed& p = tri_[k];
                addOuter(d.moment, cross(p.b - p.a, p.c - p.a) * 0.5, (p.a + p.b + p.c) / 3.0 - d.centre);
            }
            d.radius = 0;
            for (uint32_t k = n.start; k < n.start + n.count; ++k)
                for (Vec3 c : {tri_[k].a, tri_[k].b, tri_[k].c}) d.radius = std::max(d.radius, length(c - d.centre));
        } else {
            const Dipole& l = dipole_[n.start];
            const Dipole& r = dipole_[n.start + 1];
            const double al = area[n.start], ar = area[n.start + 1];
            area[i] = al + ar;
            d.normal = l.normal + r.normal;
            d.centre = area[i] > 0 ? (l.centre * al + r.centre * ar) / area[i] : (l.centre + r.centre) * 0.5;
            d.radius = std::max(l.radius + length(l.centre - d.centre), r.radius + length(r.centre - d.centre));
            // Moments move to the new centre: Σ a n (c - p) = M_child + N_child ⊗ (p_child - p).
            d.moment = l.moment;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) d.moment[a][b] += r.moment[a][b];
            addOuter(d.moment, l.normal, l.centre - d.centre);
            addOuter(d.moment, r.normal, r.centre - d.centre);
        }
    }
}

double WindingNumber::at(Vec3 q) const {
    if (bvh_.nodes.empty()) return 0;
    double sum = 0;  // of solid angles
    SmallStack<uint32_t, 64> stack;
    stack.push(0);
    for (uint32_t i; stack.pop(i);) {
        const BvhNode& n = bvh_.nodes[i];
        const Dipole& d = dipole_[i];
        const Vec3 r = d.centre - q;
        const double dist = length(r);
        // Leaves (at most a few triangles) are always summed exactly: as cheap as
        // their expansion, and exact.
        if (!n.leaf() && dist > beta_ * d.radius) {
            // The patch's solid angle ∫ (y - q)·n / |y - q|³ dA, expanded about the
            // centre: f(r)·N + J(r) : M, f(r) = r / |r|³, J = I / |r|³ - 3 r rᵀ / |r|⁵.
            const double inv3 = 1 / (dist * dist * dist), inv5 = inv3 / (dist * dist);
            const Mat3& m = d.moment;
            double rmr = 0;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) rmr += r[a] * m[a][b] * r[b];
            sum += dot(r, d.normal) * inv3 + (m[0][0] + m[1][1] + m[2][2]) * inv3 - 3 * rmr * inv5;
        } else if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) sum += solidAngle(tri_[k].a - q, tri_[k].b - q, tri_[k].c - q);
        } else {
            stack.push(n.start + 1);
            stack.push(n.start);
        }
    }
    return sum / (4 * std::numbers::pi);
}

double WindingNumber::distance(Vec3 q, double limit) const {
    if (bvh_.nodes.empty()) return kInf;
    double best = limit == kInf ? kInf : limit * limit * (1 + 1e-12) + 1e-300;
    bool found = false;
    struct Near {  // a node and the squared distance to its box (trivial: the stack's slots stay uninitialised)
        double d;
        uint32_t node;
    };
    SmallStack<Near, 64> stack;
    stack.push({boxSquaredDistance(bvh_.nodes[0].box(), q), 0});
    for (Near top; stack.pop(top);) {
        const double bd = top.d;
        const uint32_t i = top.node;
        if (bd > best) continue;
        const BvhNode& n = bvh_.nodes[i];
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const double s = pointTriangleDistanceSquared(q, tri_[k].a, tri_[k].b, tri_[k].c);
                if (s <= best) best = s, found = true;
            }
            continue;
        }
        const double dl = boxSquaredDistance(bvh_.nodes[n.start].box(), q), dr = boxSquaredDistance(bvh_.nodes[n.start + 1].box(), q);
        // The nearer child is popped first.
        if (dl <= dr) {
            stack.push({dr, n.start + 1});
            stack.push({dl, n.start});
        } else {
            stack.push({dl, n.start});
            stack.push({dr, n.start + 1});
        }
    }
    return found ? std::sqrt(best) : (limit == kInf ? kInf : std::nextafter(limit, kInf));
}

}  // namespace solidkit
