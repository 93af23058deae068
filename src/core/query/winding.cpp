// Winding number by the triangle tree with per-node far-field expansions (to
// second order, after Barill et al. 2018) attached by node index, exact solid
// angles near the point; point-to-surface distance by the same tree's nearest
// query (Ericson's closest point on a triangle).
#include "core/query/winding.h"

#include "core/spatial/distance.h"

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

// The hierarchy's tree: leaves of up to 8 triangles, a node visit costed as
// 3 triangle tests. Every node carries a 128-byte expansion, so the binary
// default (leaves of about 2) held 1.1 nodes a triangle.
BvhOptions windingTreeOptions() {
    BvhOptions options;
    options.traversal_cost = 3.0;
    options.max_leaf = 8;
    return options;
}

}  // namespace

WindingNumber::WindingNumber(std::span<const Vec3> positions, std::span<const Triangle> triangles, const WindingOptions& options)
    : tree_(positions, triangles, windingTreeOptions()), beta_(options.beta) {
    float_corners_ = cornersAreFloats(positions, triangles);
    const std::vector<uint32_t>& order = tree_.bvh().order;
    if (float_corners_) {
        float_tri_.reserve(order.size());
        for (uint32_t t : order) {
            FloatPacked& f = float_tri_.emplace_back();
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) f.p[3 * k + a] = static_cast<float>(positions[triangles[t][k]][a]);
        }
    } else {
        tri_.reserve(order.size());
        for (uint32_t t : order) tri_.push_back({positions[triangles[t][0]], positions[triangles[t][1]], positions[triangles[t][2]]});
    }
    dipole_.resize(tree_.nodeCount());
    std::vector<double> area(tree_.nodeCount(), 0);
    tree_.bottomUp([&](uint32_t i) {
        const BvhNode& n = tree_.node(i);
        Dipole& d = dipole_[i];
        if (n.leaf()) {
            Vec3 weighted, unweighted;
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed p = corners(k);
                const Vec3 an = cross(p.b - p.a, p.c - p.a) * 0.5;
                const double a = length(an);
                d.normal += an;
                weighted += (p.a + p.b + p.c) * (a / 3);
                unweighted += (p.a + p.b + p.c) / 3.0;
                area[i] += a;
            }
            d.centre = area[i] > 0 ? weighted / area[i] : unweighted / static_cast<double>(n.count);
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed p = corners(k);
                addOuter(d.moment, cross(p.b - p.a, p.c - p.a) * 0.5, (p.a + p.b + p.c) / 3.0 - d.centre);
            }
            d.radius = 0;
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed p = corners(k);
                for (Vec3 c : {p.a, p.b, p.c}) d.radius = std::max(d.radius, length(c - d.centre));
            }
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
    });
}

double WindingNumber::at(Vec3 q) const {
    double sum = 0;  // of solid angles
    tree_.descend([&](uint32_t i) {
        const BvhNode& n = tree_.node(i);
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
            return false;
        }
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const Packed p = corners(k);
                sum += solidAngle(p.a - q, p.b - q, p.c - q);
            }
            return false;
        }
        return true;
    });
    return sum / (4 * std::numbers::pi);
}

double WindingNumber::distance(Vec3 q, double limit) const {
    if (tree_.empty()) return kInf;
    const double bound = limit == kInf ? kInf : limit * limit * (1 + 1e-12) + 1e-300;
    const TriangleTree::Nearest near =
        tree_.nearest(q, bound, [&](uint32_t k) {
            const Packed p = corners(k);
            return pointTriangleDistanceSquared(q, p.a, p.b, p.c);
        });
    if (near.slot != TriangleTree::kNoSlot) return std::sqrt(near.squared);
    return limit == kInf ? kInf : std::nextafter(limit, kInf);
}

}  // namespace solidkit
