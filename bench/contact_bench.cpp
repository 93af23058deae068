// solidkit_contact_bench: convex-convex query rates on one thread, for
// bench/contact.sh, and the pair set the peers (contact_peers.py) answer too.
//
//   solidkit_contact_bench --vertices V [--shapes S] [--pairs N] [--seed K] [--repeat R] --set OUT.json
//   solidkit_contact_bench --all-pairs HULLS.obj [--repeat R]
//
// Shapes: S hulls of V points on ellipsoids (a Fibonacci lattice on the unit
// sphere, its axes scaled by factors drawn from [0.6, 1.4]), so every point
// is a corner: each hull has exactly V corners. Pairs: N pairs of shapes
// drawn at random, A turned at random about its place at the origin, B turned
// at random and moved along a random direction by a centre distance drawn from
// [1, 3] (about half the pairs overlap; the count is reported). Everything
// comes from one seeded generator, so a run is repeatable.
//
// Timed, each over all N pairs, once untimed (warm-up) and then R times
// (default 5), medians reported: gjkDistance (the distance query),
// gjkIntersects (the collision query) and contact (state, depth and the
// manifold; on the first 2000 pairs only, it is much slower). The shapes are prepared (makeConvexShape) before the clock
// starts, as FCL's are. OUT.json gets the shapes' corners, the poses and
// solidkit's answers, for the peers to answer the same pairs and compare.
// --all-pairs: the parts of HULLS.obj as `solidkit contact --all-pairs`
// reads them (contact_parts.h), and allPairs() on one thread timed as above
// (the boxes, the tree, the broad and the narrow phase; not the reading, the
// hulls or the JSON), with the counts of its answer.
// Output: one JSON line on stdout. No time is asserted anywhere: the rates
// mean something only as ratios against a peer timed in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "contact_parts.h"
#include "core/contact/all_pairs.h"
#include "core/base/tolerance.h"
#include "core/contact/contact.h"
#include "core/convex/hull.h"

namespace {

using solidkit::AffineMap;
using solidkit::ConvexShape;
using solidkit::Quat;
using solidkit::Vec3;
using solidkit::bench::Clock;
using solidkit::bench::median;
using solidkit::bench::seconds;
using Json = nlohmann::ordered_json;

struct Pair {
    size_t a = 0, b = 0;
    Quat qa, qb;
    Vec3 tb;
    AffineMap pose_a, pose_b;
};

Quat randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    Quat q{normal(rng), normal(rng), normal(rng), normal(rng)};
    const double len = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return {q.x / len, q.y / len, q.z / len, q.w / len};
}

std::vector<Vec3> ellipsoidPoints(int n, Vec3 axes) {
    std::vector<Vec3> p;
    const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
        p.push_back({axes.x * r * std::cos(golden * i), axes.y * r * std::sin(golden * i), axes.z * z});
    }
    return p;
}

int usage() {
    std::fprintf(stderr,
                 "usage: solidkit_contact_bench --vertices V [--shapes S] [--pairs N] [--seed K] [--repeat R] --set OUT.json\n"
                 "       solidkit_contact_bench --all-pairs HULLS.obj [--repeat R]\n");
    return 2;
}

}  // namespace

int allPairsMain(const std::string& path, int repeat) {
    const std::vector<ConvexShape> shapes = solidkit::bench::readContactParts(path);
    solidkit::AllPairs found;
    const double s = solidkit::bench::medianTime([&] { found = solidkit::allPairs(shapes, {}, 0, {}, 1); }, repeat);
    size_t overlapping = 0, touching = 0;
    for (const solidkit::PartContact& p : found.near) {
        overlapping += p.contact.state == solidkit::Contact::State::Overlapping ? 1 : 0;
        touching += p.contact.state == solidkit::Contact::State::Touching ? 1 : 0;
    }
    const Json line{{"tool", "solidkit"},   {"query", "all_pairs_in_memory"}, {"parts", shapes.size()},
                    {"candidate_pairs", found.candidates}, {"overlapping", overlapping}, {"touching", touching},
                    {"time_s", s},          {"repeat", repeat}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
}

int main(int argc, char** argv) {
    if (argc >= 3 && std::string(argv[1]) == "--all-pairs") {
        const int repeat = argc == 5 && std::string(argv[3]) == "--repeat" ? std::atoi(argv[4]) : 5;
        return repeat < 1 ? usage() : allPairsMain(argv[2], repeat);
    }
    int vertices = 0, shape_count = 32, pair_count = 20000, repeat = 5;
    uint64_t seed = 1;
    std::string set_path;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i + 1 >= argc) return usage();
        if (arg == "--vertices") vertices = std::atoi(argv[++i]);
        else if (arg == "--shapes") shape_count = std::atoi(argv[++i]);
        else if (arg == "--pairs") pair_count = std::atoi(argv[++i]);
        else if (arg == "--seed") seed = std::strtoull(argv[++i], nullptr, 10);
        else if (arg == "--repeat") repeat = std::atoi(argv[++i]);
        else if (arg == "--set") set_path = argv[++i];
        else return usage();
    }
    if (vertices < 4 || shape_count < 1 || pair_count < 1 || repeat < 1 || set_path.empty()) return usage();

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> axis(0.6, 1.4), centres(1.0, 3.0);
    std::normal_distribution<double> normal;
    std::vector<ConvexShape> shapes;
    Json set_shapes = Json::array();
    for (int s = 0; s < shape_count; ++s) {
        const std::vector<Vec3> points = ellipsoidPoints(vertices, {axis(rng), axis(rng), axis(rng)});
        shapes.push_back(solidkit::makeConvexShape(solidkit::convexHull(points).polyhedron));
        Json corners = Json::array();
        for (const Vec3& p : shapes.back().corners()) corners.push_back({p.x, p.y, p.z});
        set_shapes.push_back(std::move(corners));
    }
    std::uniform_int_distribution<size_t> pick(0, shapes.size() - 1);
    std::vector<Pair> pairs(static_cast<size_t>(pair_count));
    for (Pair& p : pairs) {
        p.a = pick(rng);
        p.b = pick(rng);
        p.qa = randomRotation(rng);
        p.qb = randomRotation(rng);
        const Vec3 dir = solidkit::normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        p.tb = dir * centres(rng);
        p.pose_a = {solidkit::toMatrix(p.qa), {}};
        p.pose_b = {solidkit::toMatrix(p.qb), p.tb};
    }

    // One pass of a query over every pair, its answers kept (so the work is not
    // optimised away, and for the set file).
    std::vector<double> distances(pairs.size());
    std::vector<int> intersects(pairs.size());
    std::vector<int> states(pairs.size());
    auto distancePass = [&] {
        for (size_t k = 0; k < pairs.size(); ++k) {
            const Pair& p = pairs[k];
            const double tol = solidkit::contactTolerance(shapes[p.a], p.pose_a, shapes[p.b], p.pose_b);
            distances[k] = solidkit::gjkDistance(shapes[p.a], p.pose_a, shapes[p.b], p.pose_b, tol).distance;
        }
    };
    auto intersectPass = [&] {
        for (size_t k = 0; k < pairs.size(); ++k) {
            const Pair& p = pairs[k];
            const double tol = solidkit::contactTolerance(shapes[p.a], p.pose_a, shapes[p.b], p.pose_b);
            intersects[k] = solidkit::gjkIntersects(shapes[p.a], p.pose_a, shapes[p.b], p.pose_b, tol) ? 1 : 0;
        }
    };
    // The full contact (SAT over every edge pair, the manifold) is slower by
    // far: timed on the first contact_pairs pairs only.
    const size_t contact_pairs = std::min<size_t>(pairs.size(), 2000);
    std::vector<double> depths(pairs.size());
    auto contactPass = [&] {
        for (size_t k = 0; k < contact_pairs; ++k) {
            const Pair& p = pairs[k];
            const solidkit::Contact c = solidkit::contact(shapes[p.a], p.pose_a, shapes[p.b], p.pose_b);
            states[k] = static_cast<int>(c.state);
            depths[k] = c.depth;
        }
    };
    auto timed = [&](auto pass) { return solidkit::bench::medianTime(pass, repeat); };
    const double distance_s = timed(distancePass);
    const double intersect_s = timed(intersectPass);
    const double contact_s = timed(contactPass);

    size_t overlapping = 0;
    for (int x : intersects) overlapping += static_cast<size_t>(x);
    Json set_pairs = Json::array();
    for (size_t k = 0; k < pairs.size(); ++k) {
        const Pair& p = pairs[k];
        set_pairs.push_back({{"a", p.a},
                             {"b", p.b},
                             {"qa", {p.qa.x, p.qa.y, p.qa.z, p.qa.w}},
                             {"qb", {p.qb.x, p.qb.y, p.qb.z, p.qb.w}},
                             {"tb", {p.tb.x, p.tb.y, p.tb.z}},
                             {"distance", distances[k]},
                             {"intersects", intersects[k] == 1},
                             {"depth", k < contact_pairs ? Json(depths[k]) : Json(nullptr)}});
    }
    std::ofstream(set_path) << Json{{"vertices", vertices}, {"shapes", set_shapes}, {"pairs", set_pairs}}.dump() << "\n";

    const double n = static_cast<double>(pairs.size());
    const Json line{{"tool", "solidkit"},
                    {"vertices", vertices},
                    {"pairs", pairs.size()},
                    {"overlapping", overlapping},
                    {"distance_per_s", n / distance_s},
                    {"collide_per_s", n / intersect_s},
                    {"contact_per_s", static_cast<double>(contact_pairs) / contact_s},
                    {"contact_pairs", contact_pairs},
                    {"repeat", repeat}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
}
