// Closed surface from the generalized winding number by marching tetrahedra.
//
// 1. Grid: points at lo + (i, j, k) · cell over the triangles' box padded by
//    two cells; the cell grows (×1.01 steps over the cube root of the excess)
//    while the grid has more points than allowed.
// 2. Field: |w| - 1/2 (a hair above it: a point on a triangle is outside) at every point (w from WindingNumber, one z-layer per
//    parallel chunk, written by index); inside is >= 0, the outer layer is
//    forced outside. Input triangles farther than two cells from the
//    surface this gives (open sheets, parts thinner than a cell; all of a
//    soup's) get a shell: the field becomes the larger of that and 2 cells -
//    the distance to them.
// 3. Cells: each cube's six Kuhn tetrahedra (0 → e_a → e_a + e_b → 1 for the
//    six orders a, b, c of the axes); the sign pattern of a tetrahedron's
//    corners gives 0, 1 or 2 triangles on its edges, oriented so that the
//    inside corners lie behind them (decided once per pattern on the
//    tetrahedron's integer corners: exact). A crossing vertex is named by its
//    grid edge (lower point, direction), so neighbours share it.
// 4. Vertices: the named edges sorted, each placed on its edge by bisection of
//    the field (or linear interpolation), in parallel by index.
// 5. Components under one cell³ of enclosed volume are dropped (in a shell:
//    the small voids where loose triangles' shells cross).
#include "core/decompose/remesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "core/query/winding.h"

namespace solidkit {
namespace {

// A corner of the unit cube as bits: x = 1, y = 2, z = 4.
using Corner = uint8_t;

// A tetrahedron's edge by its two cube corners, the lower a subset of the
// higher (every edge of a Kuhn tetrahedron is: its corners lie on a monotone
// path from 0 to 7).
struct CubeEdge {
    Corner lo, hi;
};

struct TetTriangles {
    uint8_t count = 0;
    std::array<std::array<CubeEdge, 3>, 2> triangles{};
};

// The six tetrahedra's corners, and per tetrahedron and sign pattern (bit i:
// corner i inside) the triangles on its edges.
struct KuhnTable {
    std::array<std::array<Corner, 4>, 6> tets{};
    std::array<std::array<TetTriangles, 16>, 6> cases{};
};

std::array<long, 3> doubled(Corner c) { return {(c & 1) ? 2L : 0L, (c & 2) ? 2L : 0L, (c & 4) ? 2L : 0L}; }

CubeEdge edgeOf(Corner a, Corner b) { return (a & b) == a ? CubeEdge{a, b} : CubeEdge{b, a}; }

// Doubled coordinates of an edge's midpoint: integers, so orientation is exact.
std::array<long, 3> midpoint2(CubeEdge e) {
    const auto a = doubled(e.lo), b = doubled(e.hi);
    return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
}

// The triangle (x, y, z) turned, if needed, so that `inside` (a doubled
// corner) is behind it: (y - x) × (z - x) · (inside - x) < 0.
std::array<CubeEdge, 3> facingAway(std::array<CubeEdge, 3> t, Corner inside) {
    const auto x = midpoint2(t[0]), y = midpoint2(t[1]), z = midpoint2(t[2]);
    const auto in = doubled(inside);
    const long u[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]}, v[3] = {z[0] - x[0], z[1] - x[1], z[2] - x[2]};
    const long n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const long side = n[0] * (in[0] - x[0]) + n[1] * (in[1] - x[1]) + n[2] * (in[2] - x[2]);
    if (side > 0) std::swap(t[1], t[2]);
    return t;
}

KuhnTable buildKuhnTable() {
    KuhnTable table;
    std::array<int, 3> order{0, 1, 2};
    size_t n = 0;
    do {
        const Corner a = static_cast<Corner>(1 << order[0]), b = static_cast<Corner>(1 << order[1]);
        table.tets[n++] = {0, a, static_cast<Corner>(a | b), 7};
    } while (std::next_permutation(order.begin(), order.end()));
    for (size_t t = 0; t < 6; ++t) {
        const auto& c = table.tets[t];
        for (int mask = 1; mask < 15; ++mask) {
            std::vector<int> in, out;
            for (int i = 0; i < 4; ++i) (mask >> i & 1 ? in : out).push_back(i);
            TetTriangles& r = table.cases[t][static_cast<size_t>(mask)];
            if (in.size() == 1 || in.size() == 3) {
                // One corner alone on its side: the triangle across its three edges.
                const bool lone_in = in.size() == 1;
                const int lone = lone_in ? in[0] : out[0];
                const std::vector<int>& rest = lone_in ? out : in;
                std::array<CubeEdge, 3> tri{edgeOf(c[lone], c[rest[0]]), edgeOf(c[lone], c[rest[1]]), edgeOf(c[lone], c[rest[2]])};
                r.count = 1;
                r.triangles[0] = facingAway(tri, c[in[0]]);
            } else {
                // Two and two: the parallelogram of the four crossing edges
                // (i k, i l, j l, j k in turn), in two triangles.
                const int i = in[0], j = in[1], k = out[0], l = out[1];
                const CubeEdge ik = edgeOf(c[i], c[k]), il = edgeOf(c[i], c[l]), jl = edgeOf(c[j], c[l]), jk = edgeOf(c[j], c[k]);
                r.count = 2;
                r.triangles[0] = facingAway({ik, il, jl}, c[i]);
                r.triangles[1] = facingAway({ik, jl, jk}, c[i]);
            }
        }
    }
    return table;
}

const KuhnTable& kuhnTable() {
    static const KuhnTable table = buildKuhnTable();
    return table;
}

struct Grid {
    Vec3 lo;
    double cell = 0;
    size_t nx = 0, ny = 0, nz = 0;
    size_t points() const { return nx * ny * nz; }
    size_t index(size_t i, size_t j, size_t k) const { return (k * ny + j) * nx + i; }
    Vec3 at(size_t i, size_t j, size_t k) const {
        return lo + Vec3{static_cast<double>(i) * cell, static_cast<double>(j) * cell, static_cast<double>(k) * cell};
    }
};

constexpr size_t kPadCells = 2;

Grid makeGrid(const Aabb& box, double cell, size_t max_points, bool& capped) {
    capped = false;
    const Vec3 e = box.extent();
    Grid g;
    for (;;) {
        auto count = [&](double extent) { return static_cast<size_t>(std::ceil(extent / cell)) + 1 + 2 * kPadCells; };
        g.nx = count(e.x), g.ny = count(e.y), g.nz = count(e.z);
        const double total = static_cast<double>(g.nx) * static_cast<double>(g.ny) * static_cast<double>(g.nz);
        if (total <= static_cast<double>(max_points)) break;
        capped = true;
        cell *= std::max(1.01, std::cbrt(total / static_cast<double>(max_points)));
    }
    g.cell = cell;
    // Centred on the box, so that the padding is the same on both sides.
    const Vec3 span{static_cast<double>(g.nx - 1) * cell, static_cast<double>(g.ny - 1) * cell,
                    static_cast<double>(g.nz - 1) * cell};
    g.lo = (box.lo + box.hi) * 0.5 - span * 0.5;
    return g;
}

// The field at every grid point, by z-layer in parallel.
template <class Field>
std::vector<double> sampleField(const Grid& g, const Field& field, int threads) {
    std::vector<double> values(g.points());
    parallelChunks(g.nz, 1, threads, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k)
            for (size_t j = 0; j < g.ny; ++j)
                for (size_t i = 0; i < g.nx; ++i) values[g.index(i, j, k)] = field(g.at(i, j, k));
    });
    return values;
}

// Inside flags; the outer layer is outside whatever the field says, which
// closes the surface.
std::vector<char> insideFlags(const Grid& g, const std::vector<double>& values) {
    std::vector<char> in(values.size());
    for (size_t k = 0; k < g.nz; ++k)
        for (size_t j = 0; j < g.ny; ++j)
            for (size_t i = 0; i < g.nx; ++i) {
                const bool border = i == 0 || j == 0 || k == 0 || i + 1 == g.nx || j + 1 == g.ny || k + 1 == g.nz;
                const size_t v = g.index(i, j, k);
                in[v] = !border && values[v] >= 0;
            }
    return in;
}

// A crossing vertex's name: its grid edge as lower point × 8 + direction bits.
using EdgeKey = uint64_t;

std::vector<std::array<EdgeKey, 3>> extractTriangles(const Grid& g, const std::vector<char>& in, int threads) {
    const KuhnTable& table = kuhnTable();
    const size_t cubes_z = g.nz - 1;
    std::vector<std::vector<std::array<EdgeKey, 3>>> by_layer(cubes_z);
    const size_t step[8] = {0,
                            1,
                            g.nx,
                            g.nx + 1,
                            g.nx * g.ny,
                            g.nx * g.ny + 1,
                            g.nx * g.ny + g.nx,
                            g.nx * g.ny + g.nx + 1};
    parallelChunks(cubes_z, 1, threads, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) {
            auto& out = by_layer[k];
            for (size_t j = 0; j + 1 < g.ny; ++j)
                for (size_t i = 0; i + 1 < g.nx; ++i) {
                    const size_t base = g.index(i, j, k);
                    uint8_t corners = 0;
                    for (int c = 0; c < 8; ++c) corners |= static_cast<uint8_t>((in[base + step[c]] ? 1 : 0) << c);
                    if (corners == 0 || corners == 0xff) continue;
                    for (size_t t = 0; t < 6; ++t) {
                        const auto& tet = table.tets[t];
                        int mask = 0;
                        for (int c = 0; c < 4; ++c) mask |= (corners >> tet[c] & 1) << c;
                        const TetTriangles& r = table.cases[t][static_cast<size_t>(mask)];
                        for (uint8_t n = 0; n < r.count; ++n) {
                            std::array<EdgeKey, 3> tri;
                            for (int c = 0; c < 3; ++c) {
                                const CubeEdge e = r.triangles[n][c];
                                tri[c] = static_cast<EdgeKey>(base + step[e.lo]) * 8 + static_cast<EdgeKey>(e.hi ^ e.lo);
                            }
                            out.push_back(tri);
                        }
                    }
                }
        }
    });
    std::vector<std::array<EdgeKey, 3>> all;
    for (auto& layer : by_layer) all.insert(all.end(), layer.begin(), layer.end());
    return all;
}

Vec3 direction(uint8_t bits) { return {static_cast<double>(bits & 1), static_cast<double>(bits >> 1 & 1), static_cast<double>(bits >> 2 & 1)}; }

// The grid point of a point index.
Vec3 pointAt(const Grid& g, size_t v) {
    const size_t i = v % g.nx, j = v / g.nx % g.ny, k = v / (g.nx * g.ny);
    return g.at(i, j, k);
}

struct Surface {
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;
};

template <class Field>
Surface extractSurface(const Grid& g, const std::vector<double>& values, const Field& field, const RemeshOptions& options) {
    const std::vector<char> in = insideFlags(g, values);
    const std::vector<std::array<EdgeKey, 3>> keyed = extractTriangles(g, in, options.threads);
    std::vector<EdgeKey> keys;
    keys.reserve(keyed.size() * 3);
    for (const auto& t : keyed) keys.insert(keys.end(), t.begin(), t.end());
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

    Surface s;
    s.positions.resize(keys.size());
    parallelChunks(keys.size(), 256, options.threads, [&](size_t begin, size_t end) {
        for (size_t n = begin; n < end; ++n) {
            const size_t v = static_cast<size_t>(keys[n] / 8);
            const Vec3 d = direction(static_cast<uint8_t>(keys[n] % 8));
            size_t w = v;
            if (d.x > 0) w += 1;
            if (d.y > 0) w += g.nx;
            if (d.z > 0) w += g.nx * g.ny;
            // Bracket [t_in, t_out] along a → b, the inside end first.
            const Vec3 a = pointAt(g, v), b = a + d * g.cell;
            const bool a_in = in[v] != 0;
            double t_in = a_in ? 0 : 1, t_out = a_in ? 1 : 0, t;
            if (options.refine_steps <= 0) {
                const double fa = values[v], fb = values[w];
                t = fa / (fa - fb);
                if (!(t >= 0 && t <= 1)) t = 0.5;  // a border point forced outside
            } else {
                for (int s_i = 0; s_i < options.refine_steps; ++s_i) {
                    const double mid = 0.5 * (t_in + t_out);
                    (field(a + (b - a) * mid) >= 0 ? t_in : t_out) = mid;
                }
                t = 0.5 * (t_in + t_out);
            }
            // note: kept off the grid points, so that no two crossing
            // vertices coincide (they are on different edges) and no
            // triangle collapses.
            t = std::clamp(t, 1.0 / 1024, 1 - 1.0 / 1024);
            s.positions[n] = a + (b - a) * t;
        }
    });
    s.triangles.resize(keyed.size());
    parallelChunks(keyed.size(), 4096, options.threads, [&](size_t begin, size_t end) {
        for (size_t n = begin; n < end; ++n)
            for (int c = 0; c < 3; ++c)
                s.triangles[n][c] =
                    static_cast<uint32_t>(std::lower_bound(keys.begin(), keys.end(), keyed[n][c]) - keys.begin());
    });
    return s;
}

// Drops components enclosing less than `min_volume`; vertices renumbered in order.
void dropSmallComponents(Surface& s, double min_volume, RemeshResult& result) {
    Weld identity;
    identity.representative.resize(s.positions.size());
    for (size_t i = 0; i < identity.representative.size(); ++i) identity.representative[i] = static_cast<uint32_t>(i);
    const Components comps = connectedComponents(s.triangles, identity);
    std::vector<std::vector<Triangle>> members(comps.count);
    for (size_t t = 0; t < s.triangles.size(); ++t) members[comps.triangle_component[t]].push_back(s.triangles[t]);
    std::vector<char> keep(comps.count);
    for (size_t c = 0; c < comps.count; ++c) {
        const double v = signedVolume(s.positions, members[c]);
        keep[c] = std::fabs(v) >= min_volume;
        if (keep[c]) {
            ++result.components;
            result.volume += v;
        } else {
            ++result.dropped_components;
        }
    }
    std::vector<uint32_t> renumber(s.positions.size(), std::numeric_limits<uint32_t>::max());
    Mesh& out = result.mesh;
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        if (!keep[comps.triangle_component[t]]) continue;
        Triangle tri;
        for (int c = 0; c < 3; ++c) {
            uint32_t& r = renumber[s.triangles[t][c]];
            if (r == std::numeric_limits<uint32_t>::max()) {
                r = static_cast<uint32_t>(out.positions.size());
                out.positions.push_back(s.positions[s.triangles[t][c]]);
            }
            tri[c] = r;
        }
        out.triangles.push_back(tri);
    }
}

}  // namespace

RemeshResult rebuildClosedSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                  const RemeshOptions& options) {
    if (!(options.cell > 0) || !std::isfinite(options.cell))
        throw Error(Errc::Usage, "remesh cell " + std::to_string(options.cell) + ": not a positive length; give a cell > 0");
    RemeshResult result;
    Aabb box;
    for (const Triangle& t : triangles)
        for (uint32_t v : t) box.grow(positions[v]);
    if (box.empty()) return result;
    const Grid g = makeGrid(box, options.cell, std::max<size_t>(options.max_grid_points, 125), result.capped);
    result.cell = g.cell;
    result.grid_points = {g.nx, g.ny, g.nz};
    const double min_volume = g.cell * g.cell * g.cell;

    const WindingNumber winding(positions, triangles);
    // note: a point on a triangle has |w| = 1/2 exactly (its solid angle is
    // ±2π), so the threshold sits a hair above 1/2: a loose triangle with a
    // grid layer in its plane encloses nothing.
    auto solid = [&](Vec3 p) { return std::fabs(winding.at(p)) - (0.5 + 0x1p-30); };
    std::vector<double> values;
    std::vector<Triangle> missed;  // input triangles the winding-number solid leaves out
    if (options.shell_only) {
        missed.assign(triangles.begin(), triangles.end());
    } else {
        values = sampleField(g, solid, options.threads);
        Surface s = extractSurface(g, values, solid, options);
        dropSmallComponents(s, min_volume, result);
        if (result.mesh.triangles.empty()) {
            missed.assign(triangles.begin(), triangles.end());
        } else {
            // Decision: a triangle is missed when a point of the barycentric
            // lattice of step at most one cell over it (at most 64 steps a side)
            // is farther than two cells from the rebuilt surface (a closed
            // part's surface is within a tetrahedron's diameter, √3 cells, of
            // it) and not inside the winding-number solid on both sides of
            // the triangle: an open sheet, or a part thinner than a cell. A
            // point with the solid on both sides is the solid's already: the
            // walls of closed bodies that cross one another lie inside their
            // union and get no shell, which would stand out of the union by
            // two cells where they meet its surface.
            const SurfaceDistance near(result.mesh.positions, result.mesh.triangles);
            std::vector<char> is_missed(triangles.size());
            parallelChunks(triangles.size(), 64, options.threads, [&](size_t begin, size_t end) {
                for (size_t t = begin; t < end; ++t) {
                    const Vec3 a = positions[triangles[t][0]], b = positions[triangles[t][1]], c = positions[triangles[t][2]];
                    const double longest = std::max({length(b - a), length(c - b), length(a - c)});
                    const int n = static_cast<int>(std::clamp(std::ceil(longest / g.cell), 1.0, 64.0));
                    // Inside is judged half a cell off the triangle on both
                    // sides: on it, w takes half its own triangle's jump.
                    const Vec3 normal = cross(b - a, c - a);
                    const double norm = length(normal);
                    const Vec3 off = norm > 0 ? normal * (0.5 * g.cell / norm) : Vec3{};
                    for (int i = 0; i <= n && !is_missed[t]; ++i)
                        for (int j = 0; i + j <= n; ++j) {
                            const Vec3 p = a + (b - a) * (static_cast<double>(i) / n) + (c - a) * (static_cast<double>(j) / n);
                            if (!near.within(p, 2 * g.cell) && !(solid(p + off) >= 0 && solid(p - off) >= 0)) {
                                is_missed[t] = 1;
                                break;
                            }
                        }
                }
            });
            for (size_t t = 0; t < triangles.size(); ++t)
                if (is_missed[t]) missed.push_back(triangles[t]);
            if (missed.empty()) return result;
        }
    }

    // The missed triangles (all of them for a soup, or when nothing is
    // enclosed) get a shell: the solid is the winding-number solid and the
    // points within two cells of them.
    const bool capped = result.capped;
    result = RemeshResult{};
    result.cell = g.cell;
    result.grid_points = {g.nx, g.ny, g.nz};
    result.capped = capped;
    result.shell = true;
    result.shell_triangles = missed.size();
    // Decision: two cells, so that the shell of a tilted triangle is at least
    // two grid points thick everywhere and stays one piece on the grid (at one
    // cell, tests/corpus/soup.stl fell into 190 specks beside its 152 pieces).
    const double h = 2 * g.cell;
    result.shell_half_width = h;
    const WindingNumber sheets(positions, missed);
    const bool with_solid = !values.empty();
    auto shell = [&](Vec3 p) { return h - sheets.distance(p, 2 * h); };
    auto both = [&](Vec3 p) { return with_solid ? std::max(solid(p), shell(p)) : shell(p); };
    std::vector<double> shell_values = sampleField(g, shell, options.threads);
    if (with_solid)
        for (size_t i = 0; i < shell_values.size(); ++i) shell_values[i] = std::max(shell_values[i], values[i]);
    Surface s = extractSurface(g, shell_values, both, options);
    dropSmallComponents(s, min_volume, result);
    return result;
}

SurfaceGap surfaceGap(std::span<const Vec3> a_positions, std::span<const Triangle> a_triangles,
                      std::span<const Vec3> b_positions, std::span<const Triangle> b_triangles,
                      const ConcavityOptions& sampling, int threads) {
    SurfaceGap gap;
    auto farthest = [&](std::span<const Vec3> from_p, std::span<const Triangle> from_t, std::span<const Vec3> to_p,
                        std::span<const Triangle> to_t, uint64_t seed) {
        const std::vector<Vec3> samples = sampleSurface(from_p, from_t, sampleCount(surfaceArea(from_p, from_t), sampling), seed);
        if (samples.empty() || to_t.empty()) return samples.empty() ? 0.0 : std::numeric_limits<double>::infinity();
        const SurfaceDistance to(to_p, to_t);
        std::vector<double> d(samples.size());
        parallelChunks(samples.size(), 256, threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) d[i] = to(samples[i]);
        });
        return *std::max_element(d.begin(), d.end());
    };
    gap.a_to_b = farthest(a_positions, a_triangles, b_positions, b_triangles, sampling.seed);
    gap.b_to_a = farthest(b_positions, b_triangles, a_positions, a_triangles, sampling.seed + 1);
    return gap;
}

}  // namespace solidkit
