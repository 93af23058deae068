#include "core/mesh/mesh.h"

#include <gtest/gtest.h>

#include <limits>

namespace solidkit {
namespace {

TEST(Mesh, BoundsOfEmptyMeshIsEmpty) {
    EXPECT_TRUE(bounds(Mesh{}).empty());
    EXPECT_EQ(bounds(Mesh{}).diagonal(), 0.0);
}

TEST(Mesh, InvariantViolationsAreFound) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    EXPECT_FALSE(findInvariantViolation(m).has_value());
    m.triangles.push_back({0, 1, 3});
    EXPECT_TRUE(findInvariantViolation(m).has_value());
    m.triangles.pop_back();
    m.uvs.resize(2);
    EXPECT_TRUE(findInvariantViolation(m).has_value());
}

// Scanned on several threads, the problem named is the first one: the lowest
// bad triangle, and a bad position before any bad triangle.
TEST(Mesh, TheFirstInvariantViolationOnAnyThreadCount) {
    Mesh m;
    m.positions.assign(300000, Vec3{0, 0, 0});
    m.triangles.assign(400000, Triangle{0, 1, 2});
    m.triangles[350000] = {0, 300000, 2};
    m.triangles[200001] = {300001, 1, 2};
    for (const int threads : {1, 2, 4})
        EXPECT_EQ(findInvariantViolation(m, threads), "triangle 200001 indexes vertex 300001 of 300000") << threads;
    m.positions[250000].y = std::numeric_limits<double>::quiet_NaN();
    m.positions[123456].x = std::numeric_limits<double>::infinity();
    for (const int threads : {1, 2, 4})
        EXPECT_EQ(findInvariantViolation(m, threads), "position 123456 is not finite") << threads;
}

// append() zero-fills attributes one side lacks, keeps parts apart and remaps
// joint indices by joint name.
TEST(Mesh, AppendMergesPartsAttributesAndJoints) {
    Mesh a;
    a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    a.triangles = {{0, 1, 2}};
    a.joints = {{0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};
    a.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
    a.joint_names = {"hip", "knee"};
    Mesh b;
    b.positions = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    b.triangles = {{0, 2, 1}};
    b.uvs = {{0, 0}, {1, 0}, {0, 1}};
    b.joints = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 0}};
    b.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
    b.joint_names = {"knee", "ankle"};
    b.parts = {{"leg"}};
    b.triangle_parts = {0};

    append(a, b);
    EXPECT_FALSE(findInvariantViolation(a).has_value());
    EXPECT_EQ(a.triangles[1], (Triangle{3, 5, 4}));
    ASSERT_EQ(a.uvs.size(), 6u);
    EXPECT_EQ(a.uvs[0], (std::array<double, 2>{0, 0}));
    EXPECT_EQ(a.uvs[4], (std::array<double, 2>{1, 0}));
    EXPECT_EQ(a.joint_names, (std::vector<std::string>{"hip", "knee", "ankle"}));
    EXPECT_EQ(a.joints[3][0], 1);  // b's "knee" is a's joint 1
    EXPECT_EQ(a.joints[4][0], 2);  // b's "ankle" is new joint 2
    ASSERT_EQ(a.parts.size(), 2u);
    EXPECT_EQ(a.parts[1].name, "leg");
    EXPECT_EQ(a.triangle_parts, (std::vector<uint32_t>{0, 1}));
    EXPECT_EQ(trianglesByPart(a), (std::vector<std::vector<uint32_t>>{{0}, {1}}));
}

// The skeleton follows the joint names through append: a joint new to the
// mesh takes the other's entry, its parent remapped by name; a name the other
// repeats cannot close a cycle (B under A, A under the other B, read as one A
// and one B).
TEST(Mesh, AppendMergesTheSkeletonByName) {
    Mesh a, b;
    a.positions = {{0, 0, 0}};
    a.joints = {{0, 0, 0, 0}};
    a.weights = {{1, 0, 0, 0}};
    a.joint_names = {"hip"};
    a.skeleton.resize(1);
    a.skeleton[0].translation = {1, 0, 0};
    b.positions = {{0, 0, 0}};
    b.joints = {{1, 0, 0, 0}};
    b.weights = {{1, 0, 0, 0}};
    b.joint_names = {"hip", "knee"};
    b.skeleton.resize(2);
    b.skeleton[0].translation = {9, 9, 9};  // hip is a's already: a's entry stays
    b.skeleton[1].parent = 0;
    b.skeleton[1].translation = {0, -1, 0};
    append(a, b);
    ASSERT_EQ(a.skeleton.size(), 2u);
    EXPECT_EQ(a.skeleton[0].translation, (Vec3{1, 0, 0}));
    EXPECT_EQ(a.skeleton[1].parent, 0u);
    EXPECT_EQ(a.skeleton[1].translation, (Vec3{0, -1, 0}));
    EXPECT_FALSE(findInvariantViolation(a).has_value());

    Mesh c, d;
    d.positions = {{0, 0, 0}};
    d.joints = {{0, 0, 0, 0}};
    d.weights = {{1, 0, 0, 0}};
    d.joint_names = {"A", "B", "A", "B"};
    d.skeleton.resize(4);
    d.skeleton[2].parent = 1;  // the second A under the first B
    d.skeleton[3].parent = 0;  // the second B under the first A: by name, A under B under A
    c.positions = {{1, 1, 1}};
    append(c, d);
    ASSERT_EQ(c.joint_names, (std::vector<std::string>{"A", "B"}));
    EXPECT_FALSE(findInvariantViolation(c).has_value()) << *findInvariantViolation(c);
    EXPECT_TRUE(!c.skeleton[0].parent || !c.skeleton[1].parent);  // one of them became a root
}

TEST(Mesh, QuaternionToMatrixIsARotation) {
    const double s = std::sqrt(0.5);
    const Mat3 r = toMatrix(Quat{0, 0, s, s});  // 90 degrees about z
    const Vec3 x = r * Vec3{1, 0, 0};
    EXPECT_NEAR(x.x, 0, 1e-15);
    EXPECT_NEAR(x.y, 1, 1e-15);
    EXPECT_NEAR(determinant(r), 1, 1e-15);
}

}  // namespace
}  // namespace solidkit

namespace solidkit {
namespace {

// Appending into an empty mesh takes the other's parts unchanged (no unnamed
// empty part in front).
TEST(Mesh, AppendIntoEmptyMeshKeepsParts) {
    Mesh part;
    part.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    part.triangles = {{0, 1, 2}};
    part.parts = {{"only"}};
    part.triangle_parts = {0};
    Mesh all;
    append(all, part);
    ASSERT_EQ(all.parts.size(), 1u);
    EXPECT_EQ(all.parts[0].name, "only");
    EXPECT_EQ(all.triangle_parts, (std::vector<uint32_t>{0}));
}

}  // namespace
}  // namespace solidkit
