// `solidkit massprops` on surfaces that are not solids: the message names what
// is wrong (boundary edges, non-manifold edges, flipped triangles) and offers the
// fix for each of those, and only those.
#include <string>

#include "cli_fixture.h"

namespace {

// Two unit cubes, [0,1]^3 and [1,2]x[1,2]x[0,1], outward, meeting along the edge
// x = y = 1 (corners 4 and 8 of the first, shared by index): each is closed and
// consistently oriented; their common edge has four triangles. No hole, no flip.
std::string twoCubesOnAnEdge(bool with_hole = false) {
    std::string s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                    "v 2 1 0\nv 1 2 0\nv 2 2 0\nv 2 1 1\nv 1 2 1\nv 2 2 1\n"
                    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    // The second cube: corners (x, y, z) -> 4 = (1,1,0), 9 = (2,1,0), 10 = (1,2,0), 11 = (2,2,0),
    // 8 = (1,1,1), 12 = (2,1,1), 13 = (1,2,1), 14 = (2,2,1); same windings as the first.
    s += "f 4 10 11 9\nf 8 12 14 13\nf 4 9 12 8\nf 10 13 14 11\nf 4 8 13 10\n";
    if (!with_hole) s += "f 9 11 14 12\n";
    return s;
}

constexpr const char* kCube =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";

bool has(const std::string& text, const char* needle) { return text.find(needle) != std::string::npos; }

TEST_F(Cli, MasspropsWarnsThatBodiesCrossingOneAnotherCountTwice) {
    // data/crossing_cubes.obj: two unit cubes sharing half their volume. The
    // integrals are the sum (2, exact for the surface as given), with a
    // warning that says why that is not the union's 1.5.
    const Result r = run("massprops " + quote(data("crossing_cubes.obj")));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NEAR(r.json()["volume"].get<double>(), 2.0, 1e-12);
    EXPECT_TRUE(has(r.err, "its 2 bodies cross one another (")) << r.err;
    ASSERT_EQ(r.json()["warnings"].size(), 1u);
    // One body crosses nothing: no warning on the cube.
    const Result cube = run("massprops " + quote(data("cube.obj")));
    ASSERT_EQ(cube.status, 0) << cube.err;
    EXPECT_TRUE(cube.json()["warnings"].empty()) << cube.err;
}

TEST_F(Cli, MasspropsWarnsThatABodyInsideAnotherCountsTwice) {
    // The cube [0, 3]³ with the outward cube [1, 2]³ inside it: volume 28 as
    // given (the inner one counted twice), with a warning; the same inner
    // cube facing inward is a cavity (volume 26) and gets none.
    const std::string outer =
        "v 0 0 0\nv 3 0 0\nv 0 3 0\nv 3 3 0\nv 0 0 3\nv 3 0 3\nv 0 3 3\nv 3 3 3\n"
        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    const std::string inner_corners = "v 1 1 1\nv 2 1 1\nv 1 2 1\nv 2 2 1\nv 1 1 2\nv 2 1 2\nv 1 2 2\nv 2 2 2\n";
    const std::string outward = "f 9 11 12 10\nf 13 14 16 15\nf 9 10 14 13\nf 11 15 16 12\nf 9 13 15 11\nf 10 12 16 14\n";
    const std::string inward = "f 9 10 12 11\nf 13 15 16 14\nf 9 13 14 10\nf 11 12 16 15\nf 9 11 15 13\nf 10 14 16 12\n";
    const Result nested = run("massprops " + quote(file("nested.obj", outer + inner_corners + outward).string()));
    ASSERT_EQ(nested.status, 0) << nested.err;
    EXPECT_NEAR(nested.json()["volume"].get<double>(), 28.0, 1e-12);
    EXPECT_TRUE(has(nested.err, "1 of its 2 bodies lie inside another that faces the same way")) << nested.err;
    const Result cavity = run("massprops " + quote(file("cavity.obj", outer + inner_corners + inward).string()));
    ASSERT_EQ(cavity.status, 0) << cavity.err;
    EXPECT_NEAR(cavity.json()["volume"].get<double>(), 26.0, 1e-12);
    EXPECT_TRUE(cavity.json()["warnings"].empty()) << cavity.err;
}

TEST_F(Cli, MasspropsOnANonManifoldSolidNamesOnlyTheNonManifoldEdge) {
    const Result r = run("massprops " + quote(file("two.obj", twoCubesOnAnEdge()).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_TRUE(has(r.err, "0 boundary edges, 1 non-manifold edges, 0 flipped triangles")) << r.err;
    EXPECT_TRUE(has(r.err, "separate the surfaces that meet at the non-manifold edges")) << r.err;
    EXPECT_FALSE(has(r.err, "hole")) << r.err;
    EXPECT_FALSE(has(r.err, "winding")) << r.err;
    EXPECT_TRUE(has(r.err, "two.obj: ")) << r.err;
    EXPECT_TRUE(has(r.err, "--allow-open")) << r.err;
}

TEST_F(Cli, MasspropsOnAnOpenSurfaceNamesOnlyTheHoles) {
    std::string open = kCube;
    open.resize(open.rfind("f 2 4 8 6\n"));
    const Result r = run("massprops " + quote(file("open.obj", open).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_TRUE(has(r.err, "close the holes")) << r.err;
    EXPECT_FALSE(has(r.err, "winding")) << r.err;
    EXPECT_FALSE(has(r.err, "separate")) << r.err;
}

TEST_F(Cli, MasspropsOnFlippedTrianglesNamesOnlyTheWinding) {
    std::string flipped = kCube;
    flipped.replace(flipped.find("f 1 3 4 2"), 9, "f 2 4 3 1");
    const Result r = run("massprops " + quote(file("flipped.obj", flipped).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_TRUE(has(r.err, "2 flipped triangles")) << r.err;
    EXPECT_TRUE(has(r.err, "fix the winding")) << r.err;
    EXPECT_FALSE(has(r.err, "hole")) << r.err;
    EXPECT_FALSE(has(r.err, "separate")) << r.err;
}

// Both faults at once: both fixes, in one message.
TEST_F(Cli, MasspropsNamesEveryFaultThereIs) {
    const Result r = run("massprops " + quote(file("two_open.obj", twoCubesOnAnEdge(true)).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_TRUE(has(r.err, "4 boundary edges, 1 non-manifold edges, 0 flipped triangles")) << r.err;
    EXPECT_TRUE(has(r.err, "close the holes and separate the surfaces")) << r.err;
    EXPECT_FALSE(has(r.err, "winding")) << r.err;
}

}  // namespace
