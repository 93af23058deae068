// Incremental convex hull with conflict lists, in QuickHull order (Barber, Dobkin
// & Huhdanpaa 1996, "The Quickhull algorithm for convex hulls"; talk slides 25-29).
//
// 1. Start from a tetrahedron of extreme points, chosen by floating-point
//    distances but accepted only when exact orient3d says it is not flat.
// 2. Give every other point to the first face it is strictly above (exact
//    orient3d > 0); points above no face are inside and are dropped.
// 3. Repeatedly take a face's farthest outside point p; the faces p sees
//    (exact orient3d > 0, grown from that face across neighbours) are removed;
//    their boundary, the horizon, is joined to p by a fan of new triangles; the
//    removed faces' points go to the first new face they are above.
// 4. Faces coplanar with p are not seen, so p never becomes a corner of a flat
//    fan: points on faces and edges, duplicates and coplanar clusters stay out.
// Exact predicates make every visibility decision consistent with every other,
// so the horizon is always one simple loop and the hull stays closed and convex
// (the failure mode slide 29 warns about cannot happen).
#include "core/hull.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/error.h"
#include "core/predicates.h"

namespace solidkit {
namespace {

constexpr uint32_t kNone = UINT32_MAX;

struct Face {
    uint32_t v[3];
    uint32_t neighbour[3];  // across edge v[i] -> v[(i + 1) % 3]
    bool alive = true;
    std::vector<uint32_t> outside;  // points strictly above this face
};

class Builder {
public:
    explicit Builder(std::span<const Vec3> points) : p_(points) {}

    HullResult run() {
        seed();
        std::vector<uint32_t> pending;
        for (uint32_t f = 0; f < faces_.size(); ++f)
            if (!faces_[f].outside.empty()) pending.push_back(f);
        while (!pending.empty()) {
            const uint32_t f = pending.back();
            pending.pop_back();
            if (!faces_[f].alive || faces_[f].outside.empty()) continue;
            for (uint32_t g : addPoint(f))
                if (!faces_[g].outside.empty()) pending.push_back(g);
        }
        HullResult r;
        std::vector<char> corner(p_.size(), 0);
        for (const Face& f : faces_)
            if (f.alive) {
                r.triangles.push_back({f.v[0], f.v[1], f.v[2]});
                for (uint32_t v : f.v) corner[v] = 1;
            }
        for (uint32_t i = 0; i < p_.size(); ++i)
            if (corner[i]) r.vertices.push_back(i);
        return r;
    }

private:
    int orient(const Face& f, uint32_t q) const { return orient3d(p_[f.v[0]], p_[f.v[1]], p_[f.v[2]], p_[q]); }

    // Floating-point height of q above f, only to rank candidates.
    double height(const Face& f, uint32_t q) const {
        const Vec3 a = p_[f.v[0]];
        return dot(cross(p_[f.v[1]] - a, p_[f.v[2]] - a), p_[q] - a);
    }

    void seed() {
        const size_t n = p_.size();
        if (n < 4) throw Error(Errc::Geometry, "a 3D hull needs at least four points, got " + std::to_string(n));
        uint32_t a = 0;
        for (uint32_t i = 1; i < n; ++i)
            if (p_[i].x < p_[a].x || (p_[i].x == p_[a].x && (p_[i].y < p_[a].y || (p_[i].y == p_[a].y && p_[i].z < p_[a].z)))) a = i;
        uint32_t b = a;
        double best = -1;
        for (uint32_t i = 0; i < n; ++i) {
            const double d = lengthSquared(p_[i] - p_[a]);
            if (d > best) best = d, b = i;
        }
        if (p_[b] == p_[a]) throw Error(Errc::Geometry, "all points are coincident; a hull needs points spanning 3D");
        // c: not on the line ab (exactly), the farthest such in floating point.
        uint32_t c = kNone;
        best = -1;
        for (uint32_t i = 0; i < n; ++i) {
            if (!offLine(a, b, i)) continue;
            const double d = lengthSquared(cross(p_[b] - p_[a], p_[i] - p_[a]));
            if (d > best) best = d, c = i;
        }
        if (c == kNone) throw Error(Errc::Geometry, "all points are collinear; a hull needs points spanning 3D");
        uint32_t d = kNone;
        best = -1;
        for (uint32_t i = 0; i < n; ++i) {
            if (orient3d(p_[a], p_[b], p_[c], p_[i]) == 0) continue;
            const double h = std::fabs(dot(cross(p_[b] - p_[a], p_[c] - p_[a]), p_[i] - p_[a]));
            if (h > best) best = h, d = i;
        }
        if (d == kNone) throw Error(Errc::Geometry, "all points are coplanar; a hull needs points spanning 3D");
        if (orient3d(p_[a], p_[b], p_[c], p_[d]) > 0) std::swap(b, c);  // d below (a, b, c): faces point outward
        // Faces of the tetrahedron, each counter-clockwise from outside.
        faces_.resize(4);
        const uint32_t tri[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
        for (int f = 0; f < 4; ++f)
            for (int k = 0; k < 3; ++k) faces_[f].v[k] = tri[f][k];
        linkAll({0, 1, 2, 3});
        std::vector<uint32_t> all;
        all.reserve(n);
        for (uint32_t i = 0; i < n; ++i)
            if (i != a && i != b && i != c && i != d) all.push_back(i);
        assign(all, {0, 1, 2, 3});
    }

    bool offLine(uint32_t a, uint32_t b, uint32_t q) const {
        const Vec3 pa = p_[a], pb = p_[b], pq = p_[q];
        return orient2d(pa.x, pa.y, pb.x, pb.y, pq.x, pq.y) != 0 || orient2d(pa.y, pa.z, pb.y, pb.z, pq.y, pq.z) != 0 ||
               orient2d(pa.x, pa.z, pb.x, pb.z, pq.x, pq.z) != 0;
    }

    // Sets the neighbours among `ids` by matching each directed edge with its reverse.
    void linkAll(const std::vector<uint32_t>& ids) {
        std::unordered_map<uint64_t, std::pair<uint32_t, int>> edges;
        for (uint32_t f : ids)
            for (int k = 0; k < 3; ++k)
                edges[(uint64_t{faces_[f].v[k]} << 32) | faces_[f].v[(k + 1) % 3]] = {f, k};
        for (uint32_t f : ids)
            for (int k = 0; k < 3; ++k) {
                const auto it = edges.find((uint64_t{faces_[f].v[(k + 1) % 3]} << 32) | faces_[f].v[k]);
                faces_[f].neighbour[k] = it->second.first;
            }
    }

    void assign(const std::vector<uint32_t>& candidates, const std::vector<uint32_t>& targets) {
        for (uint32_t q : candidates)
            for (uint32_t f : targets)
                if (orient(faces_[f], q) > 0) {
                    faces_[f].outside.push_back(q);
                    break;
                }
    }

    // Adds the farthest outside point of face `start`; returns the new faces.
    std::vector<uint32_t> addPoint(uint32_t start) {
        Face& s = faces_[start];
        uint32_t q = s.outside[0];
        double best = height(s, q);
        for (uint32_t c : s.outside) {
            const double h = height(s, c);
            if (h > best || (h == best && c < q)) best = h, q = c;
        }
        // Visible faces: grown from `start` across neighbours that q is strictly above.
        std::vector<uint32_t> visible{start};
        std::vector<char>& seen = mark_;
        seen.resize(faces_.size(), 0);
        seen[start] = 1;
        for (size_t i = 0; i < visible.size(); ++i)
            for (uint32_t g : faces_[visible[i]].neighbour)
                if (!seen[g]) {
                    seen[g] = 1;
                    if (orient(faces_[g], q) > 0) visible.push_back(g);
                    else seen[g] = 2;  // seen and not visible
                }
        // Horizon edges (a -> b as they run in the visible face) and the face beyond.
        struct Edge {
            uint32_t a, b, beyond;
        };
        std::vector<Edge> horizon;
        for (uint32_t f : visible)
            for (int k = 0; k < 3; ++k) {
                const uint32_t g = faces_[f].neighbour[k];
                if (seen[g] == 2) horizon.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3], g});
            }
        std::vector<uint32_t> orphans;
        for (uint32_t f : visible) {
            faces_[f].alive = false;
            for (uint32_t c : faces_[f].outside)
                if (c != q) orphans.push_back(c);
            faces_[f].outside.clear();
            faces_[f].outside.shrink_to_fit();
        }
        for (uint32_t f : visible) seen[f] = 0;
        for (const Edge& e : horizon) seen[e.beyond] = 0;

        // The fan: one face (a, b, q) per horizon edge, linked to the face beyond
        // and to its two fan neighbours.
        std::vector<uint32_t> created;
        std::unordered_map<uint32_t, uint32_t> starting_at;  // horizon vertex a -> new face (a, b, q)
        for (const Edge& e : horizon) {
            Face f;
            f.v[0] = e.a, f.v[1] = e.b, f.v[2] = q;
            f.neighbour[0] = e.beyond;
            faces_.push_back(std::move(f));
            const auto id = static_cast<uint32_t>(faces_.size() - 1);
            created.push_back(id);
            starting_at[e.a] = id;
            Face& beyond = faces_[e.beyond];
            for (int k = 0; k < 3; ++k)
                if (beyond.v[k] == e.b && beyond.v[(k + 1) % 3] == e.a) beyond.neighbour[k] = id;
        }
        for (uint32_t id : created) {
            Face& f = faces_[id];
            const uint32_t next = starting_at.at(f.v[1]);  // (b, c, q): shares edge b-q
            f.neighbour[1] = next;
            faces_[next].neighbour[2] = id;                 // its edge q -> b
        }
        mark_.resize(faces_.size(), 0);
        assign(orphans, created);
        return created;
    }

    std::span<const Vec3> p_;
    std::vector<Face> faces_;
    std::vector<char> mark_;
};

}  // namespace

HullResult convexHull(std::span<const Vec3> points) {
    for (const Vec3& p : points)
        if (!isFinite(p)) throw Error(Errc::Geometry, "a point is not finite; the hull needs finite coordinates");
    return Builder(points).run();
}

}  // namespace solidkit
