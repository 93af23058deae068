// solidkit_contact_fcl: FCL's own C++ rate on the pairs of
// solidkit_contact_bench, for bench/contact.sh (built when CMake finds FCL,
// Debian's libfcl-dev).
//
//   solidkit_contact_fcl SET.json [--repeat R]
//   solidkit_contact_fcl --all-pairs HULLS.obj [--repeat R] [--depths OUT.json]
//
// Each shape of SET.json becomes an fcl::Convexd over the faces of its hull
// (solidkit's convexHull of the same corners, the polygons as they are), in
// one CollisionObjectd for A's role and one for B's. Timed over every pair,
// once untimed and then R times (default 5), medians: fcl::distance with a
// default DistanceRequestd (GJK on libccd's or FCL's own solver, as FCL
// chooses), and fcl::collide with a default CollisionRequestd; each pair's
// two transforms are set inside the loop, as in a simulation. Prints one
// JSON line: rates and the agreement with solidkit's answers in the set
// (as contact_peers.py reports them).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fcl/fcl.h>
#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "contact_parts.h"
#include "core/convex/hull.h"

namespace {

using solidkit::bench::Clock;
using solidkit::bench::median;
using solidkit::bench::seconds;
using Json = nlohmann::json;

Eigen::Quaterniond quaternion(const Json& q) {
    return Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()).normalized();
}

std::shared_ptr<fcl::Convexd> fclConvex(const solidkit::ConvexPolyhedron& hull) {
    auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
    for (const solidkit::Vec3& p : hull.vertices()) vertices->emplace_back(p.x, p.y, p.z);
    auto faces = std::make_shared<std::vector<int>>();
    for (size_t f = 0; f < hull.boundary.faceCount(); ++f) {
        const auto face = hull.boundary.face(f);
        faces->push_back(static_cast<int>(face.size()));
        for (uint32_t v : face) faces->push_back(static_cast<int>(v));
    }
    return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.boundary.faceCount()), faces);
}

struct AllPairsData {
    bool enable_contact = false;
    size_t tested = 0, colliding = 0;
    double max_depth = 0;
    std::vector<std::array<double, 3>> depths;  // enable_contact: (part, part, depth) of each colliding pair
};

size_t partOf(const fcl::CollisionObjectd* o) { return reinterpret_cast<size_t>(o->getUserData()); }

bool allPairsCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* raw) {
    auto& data = *static_cast<AllPairsData*>(raw);
    fcl::CollisionRequestd request(1, data.enable_contact);
    fcl::CollisionResultd result;
    ++data.tested;
    if (fcl::collide(o1, o2, request, result) > 0) {
        ++data.colliding;
        if (data.enable_contact) {
            const double depth = result.getContact(0).penetration_depth;
            data.max_depth = std::max(data.max_depth, depth);
            const size_t a = std::min(partOf(o1), partOf(o2)), b = std::max(partOf(o1), partOf(o2));
            data.depths.push_back({static_cast<double>(a), static_cast<double>(b), depth});
        }
    }
    return false;  // every pair
}

int allPairsMain(const std::string& path, int repeat, const std::string& depths_path) {
    const std::vector<solidkit::ConvexShape> shapes = solidkit::bench::readContactParts(path);
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    std::vector<fcl::CollisionObjectd*> pointers;
    for (const solidkit::ConvexShape& s : shapes) {
        objects.push_back(std::make_unique<fcl::CollisionObjectd>(fclConvex(s.polyhedron)));
        objects.back()->setUserData(reinterpret_cast<void*>(objects.size() - 1));
        pointers.push_back(objects.back().get());
    }
    Json line{{"tool", "fcl_cpp"}, {"query", "all_pairs_in_memory"}, {"parts", shapes.size()}, {"repeat", repeat}};
    for (const bool enable_contact : {false, true}) {
        AllPairsData data;
        const double s = solidkit::bench::medianTime(
            [&] {
                data = AllPairsData{enable_contact};
                fcl::DynamicAABBTreeCollisionManagerd manager;
                manager.registerObjects(pointers);
                manager.setup();
                manager.collide(&data, allPairsCallback);
            },
            repeat);
        const std::string key = enable_contact ? "contact" : "boolean";
        line[key] = {{"time_s", s}, {"candidate_pairs", data.tested}, {"colliding_pairs", data.colliding}};
        if (enable_contact) {
            line[key]["max_depth"] = data.max_depth;
            if (!depths_path.empty()) {
                std::sort(data.depths.begin(), data.depths.end());
                std::ofstream(depths_path) << Json(data.depths).dump() << "\n";
            }
        }
    }
    std::printf("%s\n", line.dump().c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 3 && std::string(argv[1]) == "--all-pairs") {
        int repeat = 5;
        std::string depths;
        for (int i = 3; i + 1 < argc; i += 2) {
            if (std::string(argv[i]) == "--repeat") repeat = std::max(1, std::atoi(argv[i + 1]));
            if (std::string(argv[i]) == "--depths") depths = argv[i + 1];
        }
        return allPairsMain(argv[2], repeat, depths);
    }
    if (argc < 2) {
        std::fprintf(stderr, "usage: solidkit_contact_fcl SET.json [--repeat R]\n"
                             "       solidkit_contact_fcl --all-pairs HULLS.obj [--repeat R] [--depths OUT.json]\n");
        return 2;
    }
    int repeat = 5;
    if (argc == 4 && std::string(argv[2]) == "--repeat") repeat = std::max(1, std::atoi(argv[3]));
    Json set;
    std::ifstream(argv[1]) >> set;

    std::vector<std::shared_ptr<fcl::Convexd>> convexes;
    for (const Json& corners : set["shapes"]) {
        std::vector<solidkit::Vec3> points;
        for (const Json& p : corners) points.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
        convexes.push_back(fclConvex(solidkit::convexHull(points).polyhedron));
    }
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> as, bs;
    for (const auto& c : convexes) {
        as.push_back(std::make_unique<fcl::CollisionObjectd>(c));
        bs.push_back(std::make_unique<fcl::CollisionObjectd>(c));
    }
    struct Pair {
        size_t a, b;
        fcl::Transform3d ta, tb;
        double distance;
        bool intersects;
    };
    std::vector<Pair> pairs;
    for (const Json& p : set["pairs"]) {
        Pair q{p["a"].get<size_t>(), p["b"].get<size_t>(), fcl::Transform3d::Identity(), fcl::Transform3d::Identity(),
               p["distance"].get<double>(), p["intersects"].get<bool>()};
        q.ta.linear() = quaternion(p["qa"]).toRotationMatrix();
        q.tb.linear() = quaternion(p["qb"]).toRotationMatrix();
        q.tb.translation() = fcl::Vector3d(p["tb"][0].get<double>(), p["tb"][1].get<double>(), p["tb"][2].get<double>());
        pairs.push_back(q);
    }

    std::vector<double> distances(pairs.size());
    std::vector<int> collides(pairs.size());
    auto distancePass = [&] {
        for (size_t k = 0; k < pairs.size(); ++k) {
            fcl::CollisionObjectd& a = *as[pairs[k].a];
            fcl::CollisionObjectd& b = *bs[pairs[k].b];
            a.setTransform(pairs[k].ta);
            b.setTransform(pairs[k].tb);
            fcl::DistanceRequestd request;
            fcl::DistanceResultd result;
            distances[k] = fcl::distance(&a, &b, request, result);
        }
    };
    auto collidePass = [&] {
        for (size_t k = 0; k < pairs.size(); ++k) {
            fcl::CollisionObjectd& a = *as[pairs[k].a];
            fcl::CollisionObjectd& b = *bs[pairs[k].b];
            a.setTransform(pairs[k].ta);
            b.setTransform(pairs[k].tb);
            fcl::CollisionRequestd request;
            fcl::CollisionResultd result;
            collides[k] = fcl::collide(&a, &b, request, result) > 0 ? 1 : 0;
        }
    };
    auto timed = [&](auto pass) { return solidkit::bench::medianTime(pass, repeat); };
    const double distance_s = timed(distancePass);
    const double collide_s = timed(collidePass);

    std::vector<double> diffs;
    size_t apart = 0, over = 0, disagree = 0;
    for (size_t k = 0; k < pairs.size(); ++k) {
        disagree += (collides[k] == 1) != pairs[k].intersects ? 1 : 0;
        if (pairs[k].intersects) continue;
        ++apart;
        if (distances[k] > 0) {
            diffs.push_back(std::fabs(distances[k] - pairs[k].distance));
            over += diffs.back() > 1e-6 ? 1 : 0;
        }
    }
    const double n = static_cast<double>(pairs.size());
    const Json line{{"tool", "fcl_cpp"},
                    {"vertices", set["vertices"]},
                    {"pairs", pairs.size()},
                    {"distance_per_s", n / distance_s},
                    {"collide_per_s", n / collide_s},
                    {"apart_pairs", apart},
                    {"distance_max_diff", diffs.empty() ? 0.0 : *std::max_element(diffs.begin(), diffs.end())},
                    {"distance_median_diff", diffs.empty() ? 0.0 : median(diffs)},
                    {"distance_over_1e-6", over},
                    {"collide_disagree", disagree}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
}
