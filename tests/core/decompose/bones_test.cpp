// Hulls from bones (bones.h) on skins whose answer is known by construction:
// two unit cubes, each bound to one joint, the second joint's bind space a
// translation, give the unit cube twice in bind space; a joint with three
// vertices, four coplanar ones or a thin slab is skipped with its reason; min_weight drops
// weakly bound vertices; a budget keeps every vertex inside; threads do not
// change the result.
#include "core/decompose/bones.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"

namespace solidkit {
namespace {

// Unit cube corners offset by `o`.
std::vector<Vec3> cube(Vec3 o) {
    std::vector<Vec3> c;
    for (int i = 0; i < 8; ++i) c.push_back(o + Vec3{double(i & 1), double(i >> 1 & 1), double(i >> 2 & 1)});
    return c;
}

// A skinned point set: each group of points bound wholly to one joint.
Mesh skinned(const std::vector<std::vector<Vec3>>& groups, const std::vector<AffineMap>& bind_from_positions) {
    Mesh m;
    for (size_t j = 0; j < groups.size(); ++j) {
        for (const Vec3& p : groups[j]) {
            m.positions.push_back(p);
            m.joints.push_back({static_cast<uint16_t>(j), 0, 0, 0});
            m.weights.push_back({1, 0, 0, 0});
        }
        m.joint_names.push_back("j" + std::to_string(j));
        SkinJoint joint;
        joint.bind_from_positions = bind_from_positions[j];
        if (j > 0) joint.parent = 0;
        m.skeleton.push_back(joint);
    }
    return m;
}

AffineMap translation(Vec3 t) {
    AffineMap a;
    a.offset = t;
    return a;
}

TEST(Bones, TwoCubesGiveTheUnitCubeTwiceInBindSpace) {
    const Mesh m = skinned({cube({0, 0, 0}), cube({2, 0, 0})}, {AffineMap{}, translation({-2, 0, 0})});
    const BoneDecomposition d = decomposeByBones(m);
    ASSERT_EQ(d.joints.size(), 2u);
    EXPECT_EQ(d.unbound_vertices, 0u);
    for (const BoneHull& b : d.joints) {
        ASSERT_TRUE(b.hull) << b.skipped;
        EXPECT_EQ(b.vertices, 8u);
        EXPECT_EQ(b.hull->vertices().size(), 8u);
        EXPECT_EQ(b.hull->faceCount(), 6u);
        EXPECT_NEAR(volume(*b.hull), 1.0, 1e-14);
        for (const Vec3& x : b.hull->vertices())  // the unit cube's corners exactly: bind space, not model space
            for (double c : {x.x, x.y, x.z}) EXPECT_TRUE(c == 0 || c == 1) << c;
    }
}

TEST(Bones, ARotatedBindSpaceHoldsTheRotatedPoints) {
    // A quarter turn about z: the cube [0,1]^3 maps onto [-1,0]x[0,1]x[0,1].
    AffineMap turn;
    turn.linear = Mat3{{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}}};
    const Mesh m = skinned({cube({0, 0, 0})}, {turn});
    const BoneDecomposition d = decomposeByBones(m);
    ASSERT_TRUE(d.joints[0].hull);
    for (const Vec3& x : d.joints[0].hull->vertices()) {
        EXPECT_TRUE(x.x == -1 || x.x == 0) << x.x;
        EXPECT_TRUE(x.y == 0 || x.y == 1) << x.y;
    }
}

TEST(Bones, FewerThanFourOrFlatVerticesAreSkippedWithTheReason) {
    const std::vector<Vec3> three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<Vec3> flat{{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {1, 1, 5}};
    const Mesh m = skinned({cube({0, 0, 0}), three, flat}, {AffineMap{}, AffineMap{}, AffineMap{}});
    const BoneDecomposition d = decomposeByBones(m);
    ASSERT_EQ(d.joints.size(), 3u);
    EXPECT_TRUE(d.joints[0].hull);
    EXPECT_FALSE(d.joints[1].hull);
    EXPECT_EQ(d.joints[1].vertices, 3u);
    EXPECT_NE(d.joints[1].skipped.find("fewer than four"), std::string::npos) << d.joints[1].skipped;
    EXPECT_FALSE(d.joints[2].hull);
    EXPECT_EQ(d.joints[2].vertices, 4u);
    EXPECT_NE(d.joints[2].skipped.find("no volume"), std::string::npos) << d.joints[2].skipped;
}

TEST(Bones, ASlabThinnerThanTheThresholdIsFlat) {
    // Two unit squares 1e-7 apart (1e-7 of a diagonal of about 1.41): below
    // 1e-5, skipped; 1e-3 apart, kept with the box's volume.
    auto slab = [](double t) {
        std::vector<Vec3> s = cube({0, 0, 0});
        for (Vec3& p : s) p.z *= t;
        return s;
    };
    const Mesh m = skinned({slab(1e-7), slab(1e-3)}, {AffineMap{}, AffineMap{}});
    const BoneDecomposition d = decomposeByBones(m);
    EXPECT_FALSE(d.joints[0].hull);
    EXPECT_NE(d.joints[0].skipped.find("slab"), std::string::npos) << d.joints[0].skipped;
    ASSERT_TRUE(d.joints[1].hull) << d.joints[1].skipped;
    EXPECT_NEAR(volume(*d.joints[1].hull), 1e-3, 1e-15);
}

TEST(Bones, TheDominantJointAddsSlotsAndBreaksTiesLow) {
    // Joint 3 in two slots (0.3 + 0.3) beats joint 1 (0.4).
    auto d = dominantJoint({1, 3, 3, 0}, {0.4, 0.3, 0.3, 0});
    ASSERT_TRUE(d);
    EXPECT_EQ(d->joint, 3);
    EXPECT_NEAR(d->share, 0.6, 1e-15);
    // A tie goes to the lower joint; shares are of the total (weights summing to 2 here).
    d = dominantJoint({5, 2, 0, 0}, {1, 1, 0, 0});
    ASSERT_TRUE(d);
    EXPECT_EQ(d->joint, 2);
    EXPECT_EQ(d->share, 0.5);
    EXPECT_FALSE(dominantJoint({0, 0, 0, 0}, {0, 0, 0, 0}));
}

TEST(Bones, MinWeightDropsWeaklyBoundVertices) {
    Mesh m = skinned({cube({0, 0, 0})}, {AffineMap{}});
    m.joint_names.push_back("other");
    m.skeleton.push_back(SkinJoint{});
    // One corner shared 0.6 / 0.4: kept at 0.6, dropped above.
    m.joints[7] = {0, 1, 0, 0};
    m.weights[7] = {0.6, 0.4, 0, 0};
    BonesOptions options;
    options.min_weight = 0.6;
    EXPECT_EQ(decomposeByBones(m, options).joints[0].vertices, 8u);
    options.min_weight = 0.7;
    const BoneDecomposition d = decomposeByBones(m, options);
    EXPECT_EQ(d.joints[0].vertices, 7u);
    EXPECT_EQ(d.unbound_vertices, 1u);
    EXPECT_NEAR(volume(*d.joints[0].hull), 5.0 / 6.0, 1e-14);  // the cube less the corner's tetrahedron
    options.min_weight = std::nextafter(1.0, 2.0);
    EXPECT_THROW(decomposeByBones(m, options), Error);  // no vertex bound at all
}

TEST(Bones, ABudgetKeepsEveryVertexInside) {
    // 400 points on a sphere: the full hull has about 400 corners.
    std::vector<Vec3> sphere;
    for (int i = 0; i < 400; ++i) {
        const double z = 1 - (2 * i + 1) / 400.0, r = std::sqrt(1 - z * z), a = i * 2.399963229728653;
        sphere.push_back({r * std::cos(a), r * std::sin(a), z});
    }
    const Mesh m = skinned({sphere}, {translation({10, 0, 0})});
    BonesOptions options;
    options.hull_budget.max_vertices = 16;
    options.float32_corners = true;
    const BoneDecomposition d = decomposeByBones(m, options);
    ASSERT_TRUE(d.joints[0].hull);
    EXPECT_TRUE(d.joints[0].simplified);
    EXPECT_LE(d.joints[0].hull->vertices().size(), 16u);
    for (const Vec3& p : sphere) EXPECT_TRUE(contains(*d.joints[0].hull, p + Vec3{10, 0, 0}, 0));
    for (const Vec3& x : d.joints[0].hull->vertices())
        for (double c : {x.x, x.y, x.z}) EXPECT_EQ(static_cast<double>(static_cast<float>(c)), c);
}

TEST(Bones, TheResultDoesNotDependOnTheThreads) {
    std::vector<std::vector<Vec3>> groups;
    std::vector<AffineMap> maps;
    for (int j = 0; j < 9; ++j) {
        groups.push_back(cube({3.0 * j, 0.5 * j, 0}));
        maps.push_back(translation({-3.0 * j, 0, 0}));
    }
    const Mesh m = skinned(groups, maps);
    BonesOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const BoneDecomposition a = decomposeByBones(m, one), b = decomposeByBones(m, three);
    ASSERT_EQ(a.joints.size(), b.joints.size());
    for (size_t j = 0; j < a.joints.size(); ++j) {
        ASSERT_TRUE(a.joints[j].hull && b.joints[j].hull);
        EXPECT_EQ(a.joints[j].hull->vertices(), b.joints[j].hull->vertices());
    }
}

}  // namespace
}  // namespace solidkit
