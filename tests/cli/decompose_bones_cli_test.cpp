// `solidkit decompose --by-bones` end to end on the corpus' skinned glTFs
// (CesiumMan, Fox). The facts come from the input file read in the test
// (glb_facts.h: its JSON and BIN chunks, not solidkit's reader): which joint
// each vertex is bound to, the inverse bind matrices, the joint names and
// parents. What is checked is the written GLB: every bound vertex, taken to
// its joint's bind space by the file's inverse bind matrix, lies inside the
// hull on that joint's node; nodes are named and parented as the skeleton;
// joints with fewer than four vertices are reported by name.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "../io/glb_facts.h"
#include "cli_fixture.h"

namespace {

using glb_facts::Glb;
using glb_facts::SkinFacts;

// The joint (index into the skin) a vertex is bound to as docs/decompose.md
// defines it: the largest share of the vertex's weight, a joint's slots
// added, ties to the lower index; -1 below `min_weight` or without weight.
int boundJoint(const std::array<double, 4>& joints, const std::array<double, 4>& weights, double min_weight) {
    std::map<int, double> per_joint;
    double total = 0;
    for (size_t c = 0; c < 4; ++c) {
        per_joint[static_cast<int>(joints[c])] += weights[c];
        total += weights[c];
    }
    if (!(total > 0)) return -1;
    int best = -1;
    double best_w = 0;
    for (const auto& [j, w] : per_joint)  // ascending joint: a tie keeps the lower
        if (w > best_w) best = j, best_w = w;
    return best >= 0 && best_w / total >= min_weight ? best : -1;
}

struct Hull {
    std::vector<std::array<double, 3>> corners;
    std::vector<std::array<double, 4>> planes;  // outward n, d from each triangle (n·x + d = 0)
};

Hull hullOfNode(const Glb& glb, size_t node) {
    const nlohmann::json& primitive = glb.json["meshes"][glb.json["nodes"][node]["mesh"].get<size_t>()]["primitives"][0];
    EXPECT_EQ(primitive.value("mode", 4), 4);
    const std::vector<double> p = glb.accessor(primitive["attributes"]["POSITION"]);
    const std::vector<double> idx = glb.accessor(primitive["indices"]);
    Hull h;
    for (size_t i = 0; i < p.size() / 3; ++i) h.corners.push_back({p[i * 3], p[i * 3 + 1], p[i * 3 + 2]});
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const auto& a = h.corners[static_cast<size_t>(idx[t])];
        const auto& b = h.corners[static_cast<size_t>(idx[t + 1])];
        const auto& c = h.corners[static_cast<size_t>(idx[t + 2])];
        const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(len > 0)) continue;
        for (double& x : n) x /= len;
        h.planes.push_back({n[0], n[1], n[2], -(n[0] * a[0] + n[1] * a[1] + n[2] * a[2])});
    }
    return h;
}

class BonesCli : public Cli {
protected:
    // Runs --by-bones on `input` with `extra` options into a GLB and checks
    // everything the file states; returns the report (null on failure).
    nlohmann::json checkBones(const std::string& input, double min_weight, const std::string& extra,
                              size_t max_corners = 0) {
        nlohmann::json report;
        checkBonesInto(report, input, min_weight, extra, max_corners);
        return report;
    }

    void checkBonesInto(nlohmann::json& report_out, const std::string& input, double min_weight,
                        const std::string& extra, size_t max_corners) {
        const fs::path out = dir_ / "bones.glb";
        const Result r = run("decompose " + quote(corpus(input)) + " --by-bones --min-weight " + std::to_string(min_weight) +
                             " " + extra + " -o " + quote(out.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        report_out = r.json();
        const nlohmann::json& report = report_out;
        const SkinFacts f = glb_facts::skinFacts(glb_facts::readGlb(corpus(input)));
        const Glb written = glb_facts::readGlb(out.string());
        const nlohmann::json& nodes = written.json["nodes"];
        const std::vector<int> parents = written.parents();

        // Nodes: one per joint, named after it, parented as the skeleton.
        std::map<std::string, size_t> node_of;
        for (size_t i = 0; i < nodes.size(); ++i) node_of[nodes[i].value("name", std::string{})] = i;
        std::set<std::string> unique_names(f.names.begin(), f.names.end());
        EXPECT_EQ(unique_names.size(), f.names.size()) << "the test needs unique joint names";
        for (size_t j = 0; j < f.names.size(); ++j) {
            ASSERT_TRUE(node_of.count(f.names[j])) << input << ": no node named " << f.names[j];
            const int parent = parents[node_of[f.names[j]]];
            if (f.parent[j]) {
                ASSERT_GE(parent, 0) << f.names[j];
                EXPECT_EQ(nodes[static_cast<size_t>(parent)]["name"], f.names[*f.parent[j]]) << f.names[j];
            } else if (parent >= 0) {
                const std::string above = nodes[static_cast<size_t>(parent)]["name"];
                EXPECT_EQ(std::count(f.names.begin(), f.names.end(), above), 0)
                    << "root joint " << f.names[j] << " hangs under joint " << above;
            }
        }

        // Bound vertices per joint, in bind space by the file's own matrices.
        std::vector<std::vector<std::array<double, 3>>> bound(f.names.size());
        for (size_t v = 0; v < f.positions.size(); ++v) {
            const int j = boundJoint(f.joints[v], f.weights[v], min_weight);
            if (j >= 0) bound[static_cast<size_t>(j)].push_back(glb_facts::apply(f.inverse_bind[static_cast<size_t>(j)].data(), f.positions[v]));
        }
        std::map<std::string, nlohmann::json> reported, skipped;
        for (const nlohmann::json& j : report["joints"]) reported[j["name"]] = j;
        for (const nlohmann::json& j : report["skipped"]) skipped[j["name"]] = j;
        std::set<int> materials;
        size_t checked = 0;
        for (size_t j = 0; j < f.names.size(); ++j) {
            const nlohmann::json& node = nodes[node_of[f.names[j]]];
            if (bound[j].size() < 4) {
                EXPECT_TRUE(skipped.count(f.names[j])) << f.names[j] << " has " << bound[j].size() << " vertices, not reported";
                EXPECT_FALSE(node.contains("mesh")) << f.names[j];
                if (skipped.count(f.names[j])) {
                    EXPECT_EQ(skipped[f.names[j]]["vertices"], bound[j].size());
                }
                continue;
            }
            if (!node.contains("mesh")) {
                // Four or more vertices and no hull: only when they span no volume, reported.
                EXPECT_TRUE(skipped.count(f.names[j])) << f.names[j];
                continue;
            }
            ASSERT_TRUE(reported.count(f.names[j])) << f.names[j];
            EXPECT_EQ(reported[f.names[j]]["vertices"], bound[j].size()) << f.names[j];
            const Hull h = hullOfNode(written, node_of[f.names[j]]);
            if (max_corners != 0) {
                EXPECT_LE(h.corners.size(), max_corners) << f.names[j];
            }
            // The written corners are float32, pushed outward past their rounding
            // so that the written solid holds the exact hull (simplify_hull.h);
            // rounded, a face of many corners is no longer planar, and a fan
            // triangle's plane may cut into the convex hull of the corners. So a
            // vertex is tested against the triangles that support the written
            // corners (every corner on or below the plane within `tol`, 8
            // half-ulps of the largest coordinate): the convex hull of the
            // corners, which holds the written solid, is on that side of each,
            // and most triangles must be such.
            double largest = 0;
            for (const auto& x : h.corners) largest = std::max({largest, std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])});
            const double tol = 8 * 0x1p-24 * largest;
            std::vector<std::array<double, 4>> supporting;
            for (const auto& pl : h.planes) {
                bool ok = true;
                for (const auto& x : h.corners) ok = ok && pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3] <= tol;
                if (ok) supporting.push_back(pl);
            }
            EXPECT_GE(static_cast<double>(supporting.size()), 0.8 * static_cast<double>(h.planes.size())) << f.names[j];
            for (const auto& p : bound[j]) {
                double worst = -1e300;
                for (const auto& pl : supporting) worst = std::max(worst, pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] + pl[3]);
                EXPECT_LE(worst, tol) << input << ": a vertex of " << f.names[j] << " is outside its hull";
                ++checked;
            }
            std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
            for (const auto& p : bound[j])
                for (size_t c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
            const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                          (hi[2] - lo[2]) * (hi[2] - lo[2]));
            // Not a hull that holds them by being huge: without a budget, its
            // corners stay within the points' box, up to the outward push of
            // float32 rounding (where nearly parallel planes meet, several ulps).
            if (max_corners == 0) {
                for (const auto& x : h.corners)
                    for (size_t c = 0; c < 3; ++c) {
                        EXPECT_GE(x[c], lo[c] - 1e-4 * diag) << f.names[j];
                        EXPECT_LE(x[c], hi[c] + 1e-4 * diag) << f.names[j];
                    }
            }
            // Its own material.
            const nlohmann::json& primitive = written.json["meshes"][node["mesh"].get<size_t>()]["primitives"][0];
            EXPECT_TRUE(primitive.contains("material")) << f.names[j];
            if (primitive.contains("material")) {
                EXPECT_TRUE(materials.insert(primitive["material"].get<int>()).second) << f.names[j];
            }
        }
        EXPECT_GT(checked, 0u);
        EXPECT_EQ(report["vertices_outside"], 0);
        EXPECT_EQ(report["hull_count"], materials.size());
        // The colours differ too, not just the indices.
        std::set<std::vector<double>> colours;
        for (int m : materials)
            colours.insert(written.json["materials"][static_cast<size_t>(m)]["pbrMetallicRoughness"]["baseColorFactor"].get<std::vector<double>>());
        EXPECT_EQ(colours.size(), materials.size());
    }
};

TEST_F(BonesCli, CesiumManHullsHoldTheirVerticesInBindSpace) {
    const nlohmann::json r = checkBones("CesiumMan.glb", 0.0, "");
    EXPECT_EQ(r["joint_count"], 19);
    EXPECT_EQ(r["unbound_vertices"], 0);
}

TEST_F(BonesCli, FoxHullsHoldTheirVerticesInBindSpace) {
    const nlohmann::json r = checkBones("Fox.glb", 0.0, "");
    EXPECT_EQ(r["joint_count"], 24);
    // _rootJoint and b_Root_00 carry no vertex in the Fox: reported, no hull.
    EXPECT_GE(r["skipped"].size(), 1u);
}

TEST_F(BonesCli, AMinimumWeightKeepsOnlyStronglyBoundVertices) {
    const nlohmann::json r = checkBones("Fox.glb", 0.9, "");
    EXPECT_GT(r["unbound_vertices"].get<size_t>(), 0u);
    checkBones("CesiumMan.glb", 0.9, "");
}

TEST_F(BonesCli, AVertexBudgetStillHoldsEveryVertex) {
    const nlohmann::json r = checkBones("CesiumMan.glb", 0.0, "--max-vertices-per-hull 16", 16);
    for (const nlohmann::json& j : r["joints"]) EXPECT_LE(j["hull_vertices"].get<size_t>(), 16u);
    checkBones("Fox.glb", 0.5, "--preset physx-gpu", 64);
}

TEST_F(BonesCli, TheOutputIsTheSameBytesOnOneAndThreeThreads) {
    for (const char* input : {"CesiumMan.glb", "Fox.glb"}) {
        const fs::path a = dir_ / "a.glb", b = dir_ / "b.glb", o = dir_ / "a.obj", p = dir_ / "b.obj";
        const std::string in = quote(corpus(input)) + " --by-bones --max-vertices-per-hull 32";
        ASSERT_EQ(run("decompose " + in + " --threads 1 -o " + quote(a.string())).status, 0);
        ASSERT_EQ(run("decompose " + in + " --threads 3 -o " + quote(b.string())).status, 0);
        ASSERT_EQ(run("decompose " + in + " --threads 1 -o " + quote(o.string())).status, 0);
        ASSERT_EQ(run("decompose " + in + " --threads 3 -o " + quote(p.string())).status, 0);
        EXPECT_EQ(slurp(a), slurp(b)) << input;
        EXPECT_EQ(slurp(o), slurp(p)) << input;
        EXPECT_FALSE(slurp(a).empty());
    }
}

TEST_F(BonesCli, ObjOutputHasOneObjectPerJointInModelSpace) {
    const fs::path out = dir_ / "bones.obj";
    const Result r = run("decompose " + quote(corpus("Fox.glb")) + " --by-bones -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json report = r.json();
    EXPECT_EQ(report["output"]["space"], "model");
    EXPECT_EQ(report["vertices_outside"], 0);
    // One `o` per hull, named after its joint.
    std::istringstream lines(slurp(out));
    std::vector<std::string> objects;
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("o ", 0) == 0) objects.push_back(line.substr(2));
    std::vector<std::string> hulls;
    for (const nlohmann::json& j : report["joints"]) hulls.push_back(j["name"]);
    EXPECT_EQ(objects, hulls);
    // Model space: the Fox's skinned node has no transform, so the model's box
    // is the file's POSITION box; every hull corner lies within a small margin of it.
    const SkinFacts f = glb_facts::skinFacts(glb_facts::readGlb(corpus("Fox.glb")));
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& p : f.positions)
        for (size_t c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
    const Result box = run("info " + quote(out.string()));
    ASSERT_EQ(box.status, 0) << box.err;
    const nlohmann::json info = box.json();
    const nlohmann::json& b = info["bounds"];
    for (size_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(b["min"][c].get<double>(), lo[c], 1e-3 * (hi[c] - lo[c])) << c;
        EXPECT_NEAR(b["max"][c].get<double>(), hi[c], 1e-3 * (hi[c] - lo[c])) << c;
    }
}

// Not only --by-bones: decompose's glTF output gives every hull its own colour.
TEST_F(BonesCli, DecomposeGivesEachHullItsOwnMaterial) {
    std::string obj;
    for (int k = 0; k < 2; ++k) {
        for (int i = 0; i < 8; ++i)
            obj += "v " + std::to_string(3 * k + (i & 1)) + " " + std::to_string(i >> 1 & 1) + " " + std::to_string(i >> 2 & 1) + "\n";
        const int b = 8 * k + 1;
        for (const auto& f : std::vector<std::array<int, 3>>{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}})
            obj += "f " + std::to_string(b + f[0]) + " " + std::to_string(b + f[1]) + " " + std::to_string(b + f[2]) + "\n";
    }
    const fs::path in = file("two.obj", obj), out = dir_ / "two.glb";
    const Result r = run("decompose " + quote(in.string()) + " -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const Glb g = glb_facts::readGlb(out.string());
    ASSERT_EQ(g.json["nodes"].size(), 2u);
    std::set<int> materials;
    std::set<std::vector<double>> colours;
    for (size_t n = 0; n < 2; ++n) {
        const nlohmann::json& node = g.json["nodes"][n];
        EXPECT_EQ(node["name"], n == 0 ? "hull_000" : "hull_001");
        const nlohmann::json& primitive = g.json["meshes"][node["mesh"].get<size_t>()]["primitives"][0];
        ASSERT_TRUE(primitive.contains("material"));
        materials.insert(primitive["material"].get<int>());
        colours.insert(g.json["materials"][primitive["material"].get<size_t>()]["pbrMetallicRoughness"]["baseColorFactor"]
                           .get<std::vector<double>>());
    }
    EXPECT_EQ(materials.size(), 2u);
    EXPECT_EQ(colours.size(), 2u);
}

TEST_F(BonesCli, AnInputWithoutASkinIsExitFour) {
    const fs::path out = dir_ / "h.glb";
    const Result r = run("decompose " + quote(data("cube.obj")) + " --by-bones -o " + quote(out.string()));
    EXPECT_EQ(r.status, 4) << r.err;  // run() checks the error's form
    EXPECT_NE(r.err.find("cube.obj"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no skin"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(BonesCli, SplitOptionsAndAStrayMinWeightAreUsageErrors) {
    EXPECT_EQ(run("decompose " + quote(corpus("Fox.glb")) + " --by-bones --max-hulls 3").status, 2);
    EXPECT_EQ(run("decompose " + quote(corpus("Fox.glb")) + " --min-weight 0.5").status, 2);
    EXPECT_EQ(run("decompose " + quote(corpus("Fox.glb")) + " --by-bones --min-weight 1.5").status, 2);
}

}  // namespace
