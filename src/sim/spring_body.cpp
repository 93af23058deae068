// Soft bodies made from a mesh: on its own edges, or on a lattice that
// carries it.
#include "sim/spring_body.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "core/base/error.h"
#include "core/mesh/edge_index.h"
#include "core/mesh/topology.h"
#include "core/query/winding.h"

namespace solidkit::sim {

MeshBody meshBody(const Mesh& mesh, bool bending, const SpringOptions& options) {
    const Weld weld = weldPositions(mesh.positions, options.weld_tolerance);
    MeshBody out;
    out.point_of.assign(mesh.positions.size(), UINT32_MAX);
    std::vector<uint32_t> vertex_of;  // per point, its representative vertex
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const uint32_t r = weld.representative[v];
        if (out.point_of[r] == UINT32_MAX) {
            out.point_of[r] = static_cast<uint32_t>(vertex_of.size());
            vertex_of.push_back(r);
        }
        out.point_of[v] = out.point_of[r];
    }
    SoftBody& b = out.body;
    const size_t n = vertex_of.size();
    for (uint32_t v : vertex_of) b.positions.push_back(mesh.positions[v]);
    b.velocities.assign(n, Vec3{});
    b.pinned.assign(n, false);
    std::vector<double> area(n, 0.0);
    double total = 0;
    for (const Triangle& t : mesh.triangles) {
        const double a =
            0.5 * length(cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
        for (uint32_t c : t) area[out.point_of[c]] += a / 3;
        total += a;
    }
    if (!(total > 0))
        throw Error(Errc::Geometry, "its triangles have no area; a soft body on its edges needs a surface to lump its mass on");
    const double mean = total / static_cast<double>(n);
    for (double& a : area)
        if (!(a > 0)) a = mean;
    double sum = 0;
    for (double a : area) sum += a;
    for (double a : area) b.masses.push_back(options.mass * a / sum);

    std::vector<Triangle> welded(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int c = 0; c < 3; ++c) welded[t][c] = out.point_of[mesh.triangles[t][c]];
    std::vector<uint32_t> identity(n);
    for (size_t i = 0; i < n; ++i) identity[i] = static_cast<uint32_t>(i);
    const EdgeIndex edges(welded, identity);
    auto spring = [&](uint32_t a, uint32_t c) {
        b.springs.push_back({a, c, length(b.positions[a] - b.positions[c]), options.stiffness, options.damping});
    };
    for (const IndexedEdge& e : edges.edges()) spring(e.lo, e.hi);
    if (bending) {
        std::vector<std::pair<uint32_t, uint32_t>> across;
        for (size_t e = 0; e < edges.edges().size(); ++e) {
            const std::span<const EdgeUse> uses = edges.uses(e);
            if (uses.size() != 2) continue;
            auto opposite = [&](const EdgeUse& u) { return welded[u.triangle][3 - u.lo_corner - u.hi_corner]; };
            const uint32_t p = opposite(uses[0]), q = opposite(uses[1]);
            if (p != q && edges.find(p, q) == SIZE_MAX) across.emplace_back(std::min(p, q), std::max(p, q));
        }
        std::sort(across.begin(), across.end());
        across.erase(std::unique(across.begin(), across.end()), across.end());
        for (const auto& [p, q] : across) spring(p, q);
        out.bending = across.size();
    }
    return out;
}

namespace {

// The most grid points a lattice may have (about 256 along each side): its
// tables are per grid point and its inside test per cell.
constexpr uint64_t kMaxGridPoints = uint64_t{1} << 24;

}  // namespace

LatticeBody latticeBody(const Mesh& mesh, int points, const SpringOptions& options) {
    if (points < 2)
        throw Error(Errc::Usage, "a lattice of " + std::to_string(points) +
                                     " points along its longest side has no cell; give 2 or more");
    const Aabb box = bounds(mesh);
    if (box.empty()) throw Error(Errc::Geometry, "has no vertices; a lattice needs a mesh to fill");
    const Vec3 extent = box.extent();
    const double longest = std::max({extent.x, extent.y, extent.z});
    if (!(longest > 0)) throw Error(Errc::Geometry, "its vertices are all at one point; a lattice needs a box with extent");

    LatticeBody out;
    out.spacing = longest / (points - 1);
    const double h = out.spacing;
    uint64_t grid_points = 1;
    for (int k = 0; k < 3; ++k) {
        // The longest side gets points - 1 cells exactly; the others as many
        // as cover them (a hair under a whole cell is one cell).
        const double span = extent[k] == longest ? points - 1 : std::ceil(extent[k] / h - 1e-9);
        out.cells[size_t(k)] = static_cast<uint32_t>(std::max(1.0, span));
        grid_points *= out.cells[size_t(k)] + uint64_t{1};
        out.origin[k] = box.lo[k] - (out.cells[size_t(k)] * h - extent[k]) / 2;
    }
    if (grid_points > kMaxGridPoints)
        throw Error(Errc::Usage, "a lattice of " + std::to_string(points) + " points along the longest side has " +
                                     std::to_string(grid_points) + " grid points, over the " +
                                     std::to_string(kMaxGridPoints) + " it may have; give fewer");
    const uint32_t cx = out.cells[0], cy = out.cells[1], cz = out.cells[2];
    const uint32_t px = cx + 1, py = cy + 1;
    auto cellIndex = [&](uint32_t i, uint32_t j, uint32_t k) { return i + cx * (j + cy * size_t{k}); };
    auto gridIndex = [&](uint32_t i, uint32_t j, uint32_t k) { return i + px * (j + py * size_t{k}); };
    // The cell holding p: floor of its lattice coordinates, clamped into the
    // lattice (a vertex on the far side belongs to the last cell).
    auto cellOf = [&](Vec3 p) {
        std::array<uint32_t, 3> c{};
        for (int k = 0; k < 3; ++k) {
            const double t = std::floor((p[k] - out.origin[k]) / h);
            c[size_t(k)] = static_cast<uint32_t>(std::clamp(t, 0.0, double(out.cells[size_t(k)] - 1)));
        }
        return c;
    };

    const size_t cell_count = size_t{cx} * cy * cz;
    std::vector<char> keep(cell_count, 0);
    if (!mesh.triangles.empty()) {
        const WindingNumber winding(mesh.positions, mesh.triangles);
        for (uint32_t k = 0; k < cz; ++k)
            for (uint32_t j = 0; j < cy; ++j)
                for (uint32_t i = 0; i < cx; ++i) {
                    const Vec3 centre = out.origin + Vec3{i + 0.5, j + 0.5, k + 0.5} * h;
                    keep[cellIndex(i, j, k)] = std::fabs(winding.at(centre)) > 0.5 ? 1 : 0;
                }
    }
    // Each vertex's cell: the one holding it, or, for a vertex on the face
    // (edge, corner) between cells, the first of those cells that is inside
    // (so that a solid's surface vertices do not keep the cells outside it);
    // that cell is kept.
    std::vector<std::array<uint32_t, 3>> cell_of(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const Vec3 p = mesh.positions[v];
        std::array<uint32_t, 3> c = cellOf(p);
        std::array<bool, 3> between{};
        for (int k = 0; k < 3; ++k) between[size_t(k)] = c[size_t(k)] > 0 && (p[k] - out.origin[k]) / h == c[size_t(k)];
        // The other cells at the vertex: one lower along each axis it lies
        // between cells on (pick's bits name those axes).
        for (int pick = 1; pick < 8 && !keep[cellIndex(c[0], c[1], c[2])]; ++pick) {
            std::array<uint32_t, 3> other = c;
            bool exists = true;
            for (size_t k = 0; k < 3; ++k) {
                if (!((pick >> k) & 1)) continue;
                if (!between[k]) {
                    exists = false;
                    break;
                }
                other[k] -= 1;
            }
            if (exists && keep[cellIndex(other[0], other[1], other[2])]) c = other;
        }
        cell_of[v] = c;
        keep[cellIndex(c[0], c[1], c[2])] = 1;
    }

    // The kept cells' corners, numbered in grid order.
    std::vector<uint32_t> id(grid_points, UINT32_MAX);
    auto corner = [&](uint32_t i, uint32_t j, uint32_t k, int c) {
        return gridIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
    };
    for (uint32_t k = 0; k < cz; ++k)
        for (uint32_t j = 0; j < cy; ++j)
            for (uint32_t i = 0; i < cx; ++i)
                if (keep[cellIndex(i, j, k)]) {
                    ++out.kept_cells;
                    for (int c = 0; c < 8; ++c) id[corner(i, j, k, c)] = 0;
                }
    SoftBody& b = out.body;
    for (size_t g = 0; g < id.size(); ++g) {
        if (id[g] == UINT32_MAX) continue;
        id[g] = static_cast<uint32_t>(b.positions.size());
        const uint32_t i = static_cast<uint32_t>(g % px), j = static_cast<uint32_t>(g / px % py),
                       k = static_cast<uint32_t>(g / (size_t{px} * py));
        b.positions.push_back(out.origin + Vec3{double(i), double(j), double(k)} * h);
    }
    const size_t n = b.positions.size();
    b.velocities.assign(n, Vec3{});
    b.pinned.assign(n, false);
    b.masses.assign(n, 0.0);

    // Per kept cell: an eighth of its volume to each corner, and its 28
    // corner pairs: 12 edges (corners one bit apart), 12 face diagonals (two
    // bits), 4 body diagonals (three).
    std::vector<std::tuple<uint32_t, uint32_t, int>> pairs;
    pairs.reserve(out.kept_cells * 28);
    for (uint32_t k = 0; k < cz; ++k)
        for (uint32_t j = 0; j < cy; ++j)
            for (uint32_t i = 0; i < cx; ++i) {
                if (!keep[cellIndex(i, j, k)]) continue;
                for (int c = 0; c < 8; ++c) b.masses[id[corner(i, j, k, c)]] += 1.0 / 8;
                for (int c = 0; c < 8; ++c)
                    for (int d = c + 1; d < 8; ++d) {
                        const uint32_t p = id[corner(i, j, k, c)], q = id[corner(i, j, k, d)];
                        pairs.emplace_back(std::min(p, q), std::max(p, q), std::popcount(unsigned(c ^ d)));
                    }
            }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    for (const auto& [p, q, bits] : pairs) {
        b.springs.push_back({p, q, length(b.positions[p] - b.positions[q]), options.stiffness, options.damping});
        (bits == 1 ? out.edge_springs : bits == 2 ? out.face_springs : out.body_springs) += 1;
    }
    const double cells = static_cast<double>(out.kept_cells);
    for (double& m : b.masses) m *= options.mass / cells;

    out.carrier.resize(mesh.positions.size());
    out.weights.resize(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const Vec3 p = mesh.positions[v];
        const std::array<uint32_t, 3>& cell = cell_of[v];
        std::array<double, 3> t{};
        for (int k = 0; k < 3; ++k) t[size_t(k)] = std::clamp((p[k] - out.origin[k]) / h - cell[size_t(k)], 0.0, 1.0);
        for (int c = 0; c < 8; ++c) {
            out.carrier[v][size_t(c)] = id[corner(cell[0], cell[1], cell[2], c)];
            double w = 1;
            for (int k = 0; k < 3; ++k) w *= (c >> k) & 1 ? t[size_t(k)] : 1 - t[size_t(k)];
            out.weights[v][size_t(c)] = w;
        }
    }
    return out;
}

std::vector<Vec3> carriedPositions(const LatticeBody& lattice, std::span<const Vec3> points) {
    std::vector<Vec3> out(lattice.carrier.size());
    for (size_t v = 0; v < out.size(); ++v)
        for (size_t c = 0; c < 8; ++c) out[v] += points[lattice.carrier[v][c]] * lattice.weights[v][c];
    return out;
}

}  // namespace solidkit::sim
