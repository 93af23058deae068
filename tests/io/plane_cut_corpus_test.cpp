// Plane cuts of real meshes: on every corpus mesh that corpus.json (trimesh,
// TetGen -d) marks closed, consistently oriented and free of
// self-intersections, 50 seeded planes each (random; through three vertices;
// along an edge; containing a face; axis-aligned planes exactly through
// vertices, edges and faces), the signed volumes of the two sides add up to
// the input's to 1e-9 relative, and each non-empty side passes the solid check
// `solidkit check --require solid` runs (checkSolid at the weld tolerance of
// the default 1e-9 of its bounding-box diagonal: closed, manifold, oriented,
// outward and, on the planes given the pass, free of self-intersections),
// also where a plane runs exactly along a valley edge or through a saddle
// vertex (the cut pushes those points off it; the count is the property
// vertices_moved).
// The box crop (cropByPlanes, six planes) is held to the same: kept plus every
// removed piece is the input's volume, and every piece passes the check.
//
// Which meshes come from corpus.json's facts, never from solidkit's own
// verdicts; the one with self_intersecting null (not decided: spot_loop4,
// 1.5M triangles) is left to the benchmark.
//
// Cap on the work: the self-intersection pass costs most (a tree over the
// output and a pair query: 10-300 ms per corpus mesh in Release, against
// 0.1-40 ms for the rest of the check), and 50 planes of every mesh with it
// would take about 35 s in Release. So it runs on both sides of the first
// kSelfIntersectionPlanes planes of each mesh (the kinds cycle: one plane of
// each kind) and on every plane of meshes of at most kFullCheckTriangles
// triangles; every plane gets every other solid check (closed, manifold,
// oriented, outward) and the volume sum. The box crops get the same checks
// without the pass. Measured in Release on the 2-core development machine:
// about 9 s of CPU for the 20 tests (more wall time when the machine is shared). In
// Debug builds (the sanitizer pass) the pass runs on 2 planes per mesh and the
// rest of the check on every third plane (kCheckStride): 37 s of CPU under
// ASan + UBSan, against 78 s with the Release cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "core/check/solid_surface.h"
#include "core/mesh/topology.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kSeed = 20261215;
constexpr int kPlanesPerMesh = 50;
constexpr double kVolumeRelTol = 1e-9;
#ifdef NDEBUG
constexpr int kSelfIntersectionPlanes = 7;  // one plane of each kind
constexpr int kCheckStride = 1;             // the rest of the solid check on every plane
#else
// Debug builds (the sanitizer pass, scripts/test --sanitize) run about 10x
// slower: fewer planes get the check there; every plane is still cut and summed.
constexpr int kSelfIntersectionPlanes = 2;
constexpr int kCheckStride = 3;  // coprime with the seven kinds: every kind is checked
#endif
constexpr size_t kFullCheckTriangles = 1000;  // smaller meshes get the whole check on every plane

// Plane kinds, cycled in this order (plane i is of kind i % 7).
//
// What is exact and what is not: a plane is n·x + d = 0 in doubles, and the
// cut decides each vertex's side exactly for those doubles. The axis-aligned
// kinds (n = ±e_k, d = ∓c with c a vertex coordinate) put vertices exactly on
// the plane: n·x + d = x_k - c is exactly 0 for every vertex whose k-th
// coordinate is c, so "on the plane" really happens, for whole edges and faces
// where the mesh has them (boxes, CAD parts). The other kinds are computed in
// floating point (a normalised cross product, d = -n·a), so the vertices they
// were made from lie within rounding of the plane, on either side or exactly
// on it as the exact sign decides: near-degenerate cuts, not exact ones.
enum class Kind { Random, ThreeVertices, VertexAxis, Edge, EdgeAxis, Face, FaceAxis };
constexpr Kind kKinds[] = {Kind::Random, Kind::ThreeVertices, Kind::VertexAxis, Kind::Edge,
                           Kind::EdgeAxis, Kind::Face,          Kind::FaceAxis};

const char* kindName(Kind k) {
    switch (k) {
        case Kind::Random: return "random through the bounding box";
        case Kind::ThreeVertices: return "through three vertices (inexact)";
        case Kind::VertexAxis: return "axis-aligned through a vertex (exact)";
        case Kind::Edge: return "containing an edge (inexact)";
        case Kind::EdgeAxis: return "axis-aligned containing an edge (exact)";
        case Kind::Face: return "the plane of a triangle (inexact)";
        case Kind::FaceAxis: return "axis-aligned containing a triangle (exact)";
    }
    return "?";
}

struct SeededPlane {
    Plane plane;
    Kind kind;
    bool exact_fallback = false;  // an exact kind found no such edge or face: axis-aligned through a vertex instead
};

// Doubles and indices from the raw 64-bit stream (std::uniform_*_distribution
// differ between standard libraries; this sequence does not).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }
size_t below(std::mt19937_64& rng, size_t n) { return static_cast<size_t>(rng() % n); }

Vec3 randomDirection(std::mt19937_64& rng) {
    for (;;) {
        const Vec3 v{2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1};
        const double l2 = dot(v, v);
        if (l2 > 0.01 && l2 <= 1) return normalized(v);
    }
}

double coord(Vec3 p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }

Plane axisPlane(int k, double c, bool flip) {
    Vec3 n{0, 0, 0};
    (k == 0 ? n.x : k == 1 ? n.y : n.z) = 1;
    Plane p{n, -c};
    if (flip) p = {{-n.x, -n.y, -n.z}, c};
    return p;
}

// The plane through a, b, c as computed in doubles (nullopt when they are
// nearly collinear).
std::optional<Plane> planeThrough(Vec3 a, Vec3 b, Vec3 c) {
    const Vec3 n = cross(b - a, c - a);
    const double len = std::sqrt(dot(n, n));
    const double scale = std::sqrt(dot(b - a, b - a) * dot(c - a, c - a));
    if (!(len > 1e-6 * scale)) return std::nullopt;
    const Vec3 u = normalized(n);
    return Plane{u, -dot(u, a)};
}

std::vector<SeededPlane> seededPlanes(const Mesh& mesh, std::mt19937_64& rng) {
    const Aabb box = bounds(mesh);
    const auto& tris = mesh.triangles;
    auto corner = [&](size_t t, int i) { return mesh.positions[tris[t][static_cast<size_t>(i)]]; };
    auto vertex = [&] { return corner(below(rng, tris.size()), static_cast<int>(below(rng, 3))); };
    auto vertexAxis = [&](bool flip) {
        const Vec3 v = vertex();
        const int k = static_cast<int>(below(rng, 3));
        return axisPlane(k, coord(v, k), flip);
    };
    std::vector<SeededPlane> planes;
    for (int i = 0; i < kPlanesPerMesh; ++i) {
        const Kind kind = kKinds[i % 7];
        const bool flip = (rng() & 1) != 0;
        SeededPlane s{{}, kind};
        switch (kind) {
            case Kind::Random: {
                const Vec3 n = randomDirection(rng);
                const Vec3 p{box.lo.x + unit(rng) * (box.hi.x - box.lo.x), box.lo.y + unit(rng) * (box.hi.y - box.lo.y),
                             box.lo.z + unit(rng) * (box.hi.z - box.lo.z)};
                s.plane = {n, -dot(n, p)};
                break;
            }
            case Kind::ThreeVertices:
            case Kind::Face: {
                std::optional<Plane> p;
                while (!p) {
                    if (kind == Kind::Face) {
                        const size_t t = below(rng, tris.size());
                        p = planeThrough(corner(t, 0), corner(t, 1), corner(t, 2));
                    } else {
                        p = planeThrough(vertex(), vertex(), vertex());
                    }
                }
                s.plane = *p;
                break;
            }
            case Kind::VertexAxis: s.plane = vertexAxis(false); break;
            case Kind::Edge: {
                std::optional<Plane> p;
                while (!p) {
                    const size_t t = below(rng, tris.size());
                    const int e = static_cast<int>(below(rng, 3));
                    const Vec3 a = corner(t, e), b = corner(t, (e + 1) % 3);
                    const Vec3 r = randomDirection(rng);
                    p = planeThrough(a, b, a + r * std::sqrt(dot(b - a, b - a)));
                }
                s.plane = *p;
                break;
            }
            case Kind::EdgeAxis:
            case Kind::FaceAxis: {
                // Random triangles first (so the planes differ), then a scan of
                // all, for an edge whose ends (or a triangle whose corners)
                // share one coordinate exactly.
                bool found = false;
                const size_t tries = std::min<size_t>(20000, 20 * tris.size());
                for (size_t j = 0; j < tries + tris.size() && !found; ++j) {
                    const size_t t = j < tries ? below(rng, tris.size()) : j - tries;
                    const int k0 = static_cast<int>(below(rng, 3));
                    for (int kk = 0; kk < 3 && !found; ++kk) {
                        const int k = (k0 + kk) % 3;
                        const double c0 = coord(corner(t, 0), k), c1 = coord(corner(t, 1), k), c2 = coord(corner(t, 2), k);
                        const bool hit = kind == Kind::FaceAxis ? (c0 == c1 && c1 == c2) : (c0 == c1 || c1 == c2 || c2 == c0);
                        if (!hit) continue;
                        s.plane = axisPlane(k, c0 == c1 ? c0 : c2, false);
                        found = true;
                    }
                }
                if (!found) {
                    s.plane = vertexAxis(false);
                    s.exact_fallback = true;
                }
                break;
            }
        }
        if (flip) s.plane = {{-s.plane.n.x, -s.plane.n.y, -s.plane.n.z}, -s.plane.d};
        planes.push_back(s);
    }
    return planes;
}

std::string hex(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    return buf;
}

std::string describe(const std::string& file, int i, const SeededPlane& s) {
    std::ostringstream o;
    o << file << ", seed " << kSeed << ", plane " << i << " (" << kindName(s.kind) << (s.exact_fallback ? ", fallback" : "")
      << "): n = (" << hex(s.plane.n.x) << ", " << hex(s.plane.n.y) << ", " << hex(s.plane.n.z) << "), d = " << hex(s.plane.d);
    return o.str();
}

// What `solidkit check --require solid` runs on a mesh (cli/cmd_check.cpp).
SolidCheck checkLikeTheCommand(const Mesh& m, bool self_intersections) {
    SolidCheckOptions options;
    options.weld_tolerance = absoluteTolerance(bounds(m), kDefaultRelTol);
    options.self_intersections = self_intersections;
    return checkSolid(m, options);
}

std::string verdict(const SolidCheck& c) {
    std::ostringstream o;
    o << "closed " << c.closed() << " (" << c.boundary_edges.count << " boundary, " << c.nonmanifold_edges.count
      << " non-manifold edges), manifold " << c.manifold() << " (" << c.nonmanifold_vertices.count << " bow-tie vertices), oriented "
      << c.oriented() << " (" << c.misoriented_edges.count << " misoriented edges), outward " << c.outward() << ", self-intersections "
      << c.self_intersections.count << (c.self_intersections_checked ? "" : " (not checked)") << ", welded " << c.welded_vertices;
    return o.str();
}

double volumeOf(const Mesh& m) { return integrateVolume(m.positions, m.triangles).volume; }

// The area of the triangles with a moved corner (each counted once).
double movedArea(const Mesh& m, const std::vector<std::pair<uint32_t, Vec3>>& moved) {
    std::vector<char> is_moved(m.positions.size(), 0);
    for (const auto& [v, p] : moved) is_moved[v] = 1;
    double area = 0;
    for (const Triangle& t : m.triangles)
        if (is_moved[t[0]] || is_moved[t[1]] || is_moved[t[2]])
            area += 0.5 * std::sqrt(dot(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]),
                                        cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]])));
    return area;
}

// A side passes when it is empty (the plane missed the mesh, or cut along its
// outside) or is a solid: no allowance for sides that touch themselves on the
// plane (the cut pushes such points off it: plane_cut.h, CutOptions::snap_distance).
void expectSolidOrEmpty(const Mesh& side, const char* name, bool self_intersections, const std::string& where) {
    if (side.triangles.empty()) return;
    const SolidCheck c = checkLikeTheCommand(side, self_intersections);
    EXPECT_TRUE(c.solid()) << where << ": " << name << " is not a solid: " << verdict(c) << ", degenerate "
                           << c.degenerate_triangles.count << ", duplicate " << c.duplicate_triangles.count;
}

// corpus.json's closed, consistently oriented meshes that TetGen -d found free
// of self-intersections.
std::vector<std::string> solidCorpusMeshes() {
    std::ifstream in(test::corpusDir() / "corpus.json");
    if (!in) return {"corpus-missing"};
    const nlohmann::json facts = nlohmann::json::parse(in);
    std::vector<std::string> files;
    for (const auto& m : facts["meshes"])
        if (m["closed"] == true && m["consistently_oriented"] == true && m.contains("self_intersecting") &&
            m["self_intersecting"] == false)
            files.push_back(m["file"]);
    return files;
}

double corpusVolume(const std::string& file) {
    std::ifstream in(test::corpusDir() / "corpus.json");
    const nlohmann::json facts = nlohmann::json::parse(in);
    for (const auto& m : facts["meshes"])
        if (m["file"] == file) return m["volume"].get<double>();
    return NAN;
}

uint64_t nameHash(const std::string& s) {
    uint64_t h = 1469598103934665603ull;  // FNV-1a: the same on every platform
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

class PlaneCutCorpus : public ::testing::TestWithParam<std::string> {
  protected:
    // The mesh as `solidkit crop` cuts it (cli/cmd_crop.cpp): most corpus
    // files are closed only after a weld (STL stores three corners per
    // triangle; glTF and OBJ repeat points at UV and normal seams), as every
    // topology fact is judged (docs/conventions.md, "Tolerances"): exactly
    // equal points first, the weld at the tolerance where that is not closed;
    // every vertex is moved onto its weld representative (the cut works on
    // exact points) and the triangles, seams included, are kept as they are.
    Mesh read() {
        const fs::path path = test::corpusDir() / GetParam();
        EXPECT_TRUE(fs::exists(path)) << path << " is missing (the corpus is part of the repository)";
        Mesh mesh = io::readMesh(path.string()).mesh;
        tol_ = absoluteTolerance(bounds(mesh));
        Weld weld = weldPositions(mesh.positions, 0);
        SolidSurface surface = solidSurface(mesh.positions, mesh.triangles, weld);
        if (!surface.solid) {
            weld = weldPositions(mesh.positions, tol_);
            surface = solidSurface(mesh.positions, mesh.triangles, weld);
        }
        EXPECT_TRUE(surface.solid) << GetParam() << ": corpus.json says closed and consistently oriented";
        EXPECT_FALSE(surface.inward) << GetParam();
        for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.positions[i] = mesh.positions[weld.representative[i]];
        snap_ = cropSnapDistance(mesh, tol_, false);
        return mesh;
    }
    // The options `solidkit crop` passes for an output that stores doubles
    // (OBJ): vertices within the snap distance of a plane (the weld tolerance,
    // or a float32 step for float32 points) are moved onto it (or off it), so
    // that no cut vertex lands within rounding of one.
    CutOptions cutOptions() const {
        CutOptions options;
        options.snap_distance = snap_;
        return options;
    }
    double tol_ = 0;
    double snap_ = 0;
};

TEST_P(PlaneCutCorpus, SidesAddUpAndAreSolids) {
    const Mesh mesh = read();
    ASSERT_FALSE(mesh.triangles.empty()) << GetParam();
    const double input_volume = volumeOf(mesh);
    // The input as the reference knows it: our integral of it agrees with trimesh's.
    ASSERT_NEAR(input_volume, corpusVolume(GetParam()), 1e-8 * std::abs(input_volume)) << GetParam();
    std::mt19937_64 rng(kSeed ^ nameHash(GetParam()));
    const std::vector<SeededPlane> planes = seededPlanes(mesh, rng);
    const bool every_plane = mesh.triangles.size() <= kFullCheckTriangles;
    int exact_found = 0, cut_planes = 0, moved = 0;
    for (int i = 0; i < kPlanesPerMesh; ++i) {
        const SeededPlane& s = planes[static_cast<size_t>(i)];
        const std::string where = describe(GetParam(), i, s);
        if ((s.kind == Kind::EdgeAxis || s.kind == Kind::FaceAxis) && !s.exact_fallback) ++exact_found;
        const PlaneCut cut = cutByPlane(mesh, s.plane, cutOptions());
        moved += static_cast<int>(cut.moved.size());
        const double below_volume = volumeOf(cut.below), above_volume = volumeOf(cut.above);
        // The sides add up to the input as cut: the input with the vertices
        // the cut moved onto (or off) the plane, each by at most four snap
        // distances; what those moves changed is bounded by that distance
        // times the area of the triangles around them.
        Mesh as_cut = mesh;
        for (const auto& [v, p] : cut.moved) as_cut.positions[v] = p;
        const double cut_volume = volumeOf(as_cut);
        EXPECT_LE(std::abs(below_volume + above_volume - cut_volume), kVolumeRelTol * std::abs(input_volume))
            << where << ": below " << below_volume << " + above " << above_volume << " != input as cut " << cut_volume;
        EXPECT_LE(std::abs(cut_volume - input_volume), 4 * snap_ * movedArea(mesh, cut.moved) + kVolumeRelTol * std::abs(input_volume))
            << where << ": the moves changed the volume by " << cut_volume - input_volume;
        EXPECT_GE(cut.cap.area, 0.0) << where;
        EXPECT_EQ(cut.cap.loops == 0, cut.cap.triangles == 0) << where << ": " << cut.cap.loops << " loops, " << cut.cap.triangles << " cap triangles";
        if (!cut.below.triangles.empty() && !cut.above.triangles.empty()) ++cut_planes;
        const bool self = every_plane || i < kSelfIntersectionPlanes;
        if (!every_plane && i >= kSelfIntersectionPlanes && i % kCheckStride != 0) continue;
        expectSolidOrEmpty(cut.below, "below", self, where);
        expectSolidOrEmpty(cut.above, "above", self, where);
    }
    RecordProperty("exact_edge_or_face_planes", exact_found);
    RecordProperty("vertices_moved", moved);
    RecordProperty("planes_with_two_sides", cut_planes);
    EXPECT_GT(cut_planes, kPlanesPerMesh / 4) << GetParam() << ": most planes should cut the mesh in two";
}

// Boxes: one seeded inside the bounding box, and one whose six faces pass
// exactly through vertex coordinates (n = ±e_k, d from a vertex: exact).
TEST_P(PlaneCutCorpus, BoxCropPiecesAddUpAndAreSolids) {
    const Mesh mesh = read();
    ASSERT_FALSE(mesh.triangles.empty()) << GetParam();
    const double input_volume = volumeOf(mesh);
    std::mt19937_64 rng((kSeed + 1) ^ nameHash(GetParam()));
    const Aabb box = bounds(mesh);
    for (int b = 0; b < 2; ++b) {
        std::array<double, 3> lo{}, hi{};
        for (int k = 0; k < 3; ++k) {
            double x0, x1;
            if (b == 0) {
                const double a = coord(box.lo, k), e = coord(box.hi, k) - a;
                x0 = a + e * (0.05 + 0.4 * unit(rng));
                x1 = a + e * (0.55 + 0.4 * unit(rng));
            } else {
                const auto& t = mesh.triangles[below(rng, mesh.triangles.size())];
                const auto& u = mesh.triangles[below(rng, mesh.triangles.size())];
                x0 = coord(mesh.positions[t[0]], k);
                x1 = coord(mesh.positions[u[1]], k);
                if (x0 > x1) std::swap(x0, x1);
                if (x0 == x1) x1 = coord(box.hi, k);
            }
            lo[static_cast<size_t>(k)] = x0;
            hi[static_cast<size_t>(k)] = x1;
        }
        const std::array<Plane, 6> planes{Plane{{-1, 0, 0}, lo[0]}, Plane{{1, 0, 0}, -hi[0]}, Plane{{0, -1, 0}, lo[1]},
                                          Plane{{0, 1, 0}, -hi[1]},  Plane{{0, 0, -1}, lo[2]}, Plane{{0, 0, 1}, -hi[2]}};
        std::ostringstream o;
        o << GetParam() << ", seed " << kSeed + 1 << ", box " << b << " [" << hex(lo[0]) << ", " << hex(lo[1]) << ", " << hex(lo[2])
          << "] - [" << hex(hi[0]) << ", " << hex(hi[1]) << ", " << hex(hi[2]) << "]";
        const std::string where = o.str();
        const Crop crop = cropByPlanes(mesh, planes, cutOptions());
        double total = volumeOf(crop.kept);
        ASSERT_EQ(crop.removed.size(), crop.removed_plane.size()) << where;
        ASSERT_EQ(crop.caps.size(), planes.size()) << where;
        expectSolidOrEmpty(crop.kept, "kept", false, where);
        for (size_t k = 0; k < crop.removed.size(); ++k) {
            total += volumeOf(crop.removed[k]);
            expectSolidOrEmpty(crop.removed[k], ("removed by plane " + std::to_string(crop.removed_plane[k])).c_str(), false, where);
        }
        // What the crop's moves changed (the same cuts one by one, as
        // cropByPlanes makes them): at most four snap distances times the
        // area of the triangles around the vertices each cut moved.
        double moves = 0;
        Mesh kept = mesh;
        for (const Plane& plane : planes) {
            PlaneCut cut = cutByPlane(kept, plane, cutOptions());
            moves += 4 * snap_ * movedArea(kept, cut.moved);
            kept = std::move(cut.below);
        }
        EXPECT_LE(std::abs(total - input_volume), moves + kVolumeRelTol * std::abs(input_volume))
            << where << ": kept + removed = " << total << " != input " << input_volume << " (moves: at most " << moves << ")";
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, PlaneCutCorpus, ::testing::ValuesIn(solidCorpusMeshes()), test::paramName);

}  // namespace
}  // namespace solidkit
