// The skin's skeleton through the glTF reader (SkinJoint, gltf_scene.cpp):
// on the corpus' CesiumMan and Fox, the joints' names, parents, rest
// transforms and inverse bind matrices equal what the file states (read by
// glb_facts.h from its JSON and BIN chunks, not by solidkit), and
// bind_from_positions takes each vertex as read (node transforms applied) to
// where the file's inverse bind matrix takes its raw POSITION; merged
// instances keep one joint per name; broken skins are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "glb_facts.h"
#include "gltf_doc.h"
#include "io/mesh_io.h"

namespace {

using namespace gltf_test;
using solidkit::AffineMap;
using solidkit::SkinJoint;

std::string corpus(const std::string& name) {
    return (std::filesystem::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / name).string();
}

void expectSkeletonAsTheFileSays(const std::string& name) {
    const glb_facts::Glb glb = glb_facts::readGlb(corpus(name));
    const glb_facts::SkinFacts f = glb_facts::skinFacts(glb);
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus(name));
    const solidkit::Mesh& m = r.mesh;
    ASSERT_EQ(m.joint_names, f.names) << name;
    ASSERT_EQ(m.skeleton.size(), f.names.size()) << name;
    EXPECT_FALSE(solidkit::findInvariantViolation(m).has_value());
    const nlohmann::json& nodes = glb.json["nodes"];
    for (size_t j = 0; j < f.names.size(); ++j) {
        const SkinJoint& s = m.skeleton[j];
        EXPECT_EQ(s.parent.has_value(), f.parent[j].has_value()) << f.names[j];
        if (s.parent && f.parent[j]) {
            EXPECT_EQ(*s.parent, *f.parent[j]) << f.names[j];
        }
        // The inverse bind matrix, column-major in the file, as an affine map.
        const std::array<double, 16>& ibm = f.inverse_bind[j];
        for (int r0 = 0; r0 < 3; ++r0) {
            for (int c = 0; c < 3; ++c) EXPECT_EQ(s.inverse_bind.linear[r0][c], ibm[static_cast<size_t>(c * 4 + r0)]);
        }
        EXPECT_EQ(s.inverse_bind.offset.x, ibm[12]);
        EXPECT_EQ(s.inverse_bind.offset.y, ibm[13]);
        EXPECT_EQ(s.inverse_bind.offset.z, ibm[14]);
        // The rest transform as the node has it.
        const nlohmann::json& node = nodes[static_cast<size_t>(f.joint_nodes[j])];
        EXPECT_FALSE(s.matrix.has_value());
        const auto t = node.value("translation", std::vector<double>{0, 0, 0});
        const auto q = node.value("rotation", std::vector<double>{0, 0, 0, 1});
        const auto sc = node.value("scale", std::vector<double>{1, 1, 1});
        EXPECT_EQ(s.translation, (solidkit::Vec3{t[0], t[1], t[2]})) << f.names[j];
        EXPECT_EQ(s.rotation, (solidkit::Quat{q[0], q[1], q[2], q[3]})) << f.names[j];
        EXPECT_EQ(s.scale, (solidkit::Vec3{sc[0], sc[1], sc[2]})) << f.names[j];
    }
    // Bind space from the positions as read equals the file's IBM on the raw POSITION.
    ASSERT_EQ(m.positions.size(), f.positions.size());
    double extent = 0;
    for (const auto& p : f.positions) extent = std::max({extent, std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    for (size_t v = 0; v < m.positions.size(); v += 7)
        for (size_t j = 0; j < f.names.size(); j += 3) {
            const auto want = glb_facts::apply(f.inverse_bind[j].data(), f.positions[v]);
            const solidkit::Vec3 got = m.skeleton[j].bind_from_positions.apply(m.positions[v]);
            EXPECT_NEAR(got.x, want[0], 1e-12 * extent * 10);
            EXPECT_NEAR(got.y, want[1], 1e-12 * extent * 10);
            EXPECT_NEAR(got.z, want[2], 1e-12 * extent * 10);
        }
}

TEST(Skeleton, CesiumManAsTheFileSays) {
    expectSkeletonAsTheFileSays("CesiumMan.glb");
    // Its root joint (node 2) hangs under node 21 under node 0, whose matrix
    // has the columns (1,0,0), (0,0,-1), (0,1,0): (1,2,3) goes to (1,3,-2).
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus("CesiumMan.glb"));
    const SkinJoint& root = r.mesh.skeleton[0];
    EXPECT_FALSE(root.parent.has_value());
    EXPECT_EQ(root.parent_world.apply({1, 2, 3}), (solidkit::Vec3{1, 3, -2}));
}

TEST(Skeleton, FoxAsTheFileSays) {
    expectSkeletonAsTheFileSays("Fox.glb");
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus("Fox.glb"));
    EXPECT_EQ(r.mesh.skeleton[0].parent_world, AffineMap{});  // "root" has no transform
}

// A skin of two joints over one triangle, with inverse bind matrices `ibm`
// (16 floats each; none when empty) and the skinned node's own transform.
Doc skinDoc(const std::vector<float>& ibm, nlohmann::json body_extra = nlohmann::json::object()) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int joints = d.accessor(d.view(std::vector<uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}), kUByte, 3, "VEC4");
    const int weights = d.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}}}));
    json body = {{"mesh", 0}, {"skin", 0}};
    body.update(body_extra);
    const int b = d.node(body);
    const int tip = d.node({{"name", "tip"}, {"translation", {0, 2, 0}}});
    const int hip = d.node({{"name", "hip"}, {"children", {tip}}});
    json skin = {{"joints", {hip, tip}}};
    if (!ibm.empty()) skin["inverseBindMatrices"] = d.floats(ibm, "MAT4", 16);
    d.j["skins"] = json::array({skin});
    d.scene({b, hip});
    return d;
}

const std::vector<float> kTwoIbms = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                                     1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -2, 0, 1};

TEST(Skeleton, WithoutInverseBindMatricesTheyAreIdentity) {
    const ReadResult r = read(skinDoc({}).gltf());
    ASSERT_EQ(r.mesh.skeleton.size(), 2u);
    EXPECT_EQ(r.mesh.skeleton[0].inverse_bind, AffineMap{});
    EXPECT_EQ(r.mesh.skeleton[1].inverse_bind, AffineMap{});
    EXPECT_EQ(r.mesh.skeleton[1].parent, 0u);
    EXPECT_EQ(r.mesh.skeleton[1].translation, (Vec3{0, 2, 0}));
}

TEST(Skeleton, TheSkinnedNodesTransformIsUndoneOnTheWayToBindSpace) {
    // The node moves the triangle by (5, 0, 0) as read; bind space is IBM * raw POSITION.
    const ReadResult r = read(skinDoc(kTwoIbms, {{"translation", {5, 0, 0}}}).gltf());
    EXPECT_EQ(r.mesh.positions[1], (Vec3{6, 0, 0}));
    EXPECT_EQ(r.mesh.skeleton[1].bind_from_positions.apply(r.mesh.positions[1]), (Vec3{1, -2, 0}));
    EXPECT_EQ(r.mesh.skeleton[0].bind_from_positions.apply(r.mesh.positions[2]), (Vec3{0, 1, 0}));
}

TEST(Skeleton, BrokenSkinsAreRefused) {
    // Too few matrices for the joints.
    std::vector<float> one(kTwoIbms.begin(), kTwoIbms.begin() + 16);
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(one).gltf()); }), "1 matrices for 2 joints"));
    // Not MAT4.
    Doc vec = skinDoc({});
    vec.j["skins"][0]["inverseBindMatrices"] = vec.floats(kTwoIbms, "VEC4", 4);
    EXPECT_TRUE(contains(invalidInput([&] { read(vec.gltf()); }), "needs MAT4"));
    // A projective last row.
    std::vector<float> projective = kTwoIbms;
    projective[3] = 0.5f;
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(projective).gltf()); }), "not affine"));
    // Not finite.
    std::vector<float> nan = kTwoIbms;
    nan[0] = std::nanf("");
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(nan).gltf()); }), "not finite"));
    // A joint listed twice.
    Doc twice = skinDoc({});
    twice.j["skins"][0]["joints"] = {2, 2};
    EXPECT_TRUE(contains(invalidInput([&] { read(twice.gltf()); }), "twice"));
    // Nodes in a cycle, outside the scene: the joint's ancestry has no root.
    Doc cycle = skinDoc({});
    cycle.j["nodes"][1]["children"] = {2};  // tip -> hip -> tip
    EXPECT_FALSE(invalidInput([&] { read(cycle.gltf()); }).empty());
}

TEST(Skeleton, InstancesMergeOneJointPerName) {
    // The same skin on two nodes: the joints once, parents kept.
    Doc d = skinDoc(kTwoIbms);
    const int second = d.node({{"mesh", 0}, {"skin", 0}, {"translation", {0, 0, 1}}});
    d.j["scenes"][0]["nodes"].push_back(second);
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.joint_names, (std::vector<std::string>{"hip", "tip"}));
    ASSERT_EQ(r.mesh.skeleton.size(), 2u);
    EXPECT_EQ(r.mesh.skeleton[1].parent, 0u);
    EXPECT_FALSE(solidkit::findInvariantViolation(r.mesh).has_value());
}

}  // namespace
