// `solidkit score` end to end, on decompositions whose scores are known
// analytically: the cube against itself, against two boxes overlapping by a
// slab of volume 0.2, against a box that misses the slab x > 0.7; the L prism
// against its one hull (0.5 outside, its face x + y = 3 at most 0.5 from the
// L). HULLS as an OBJ of `o` groups, a GLB of nodes and a folder of files;
// bad input with its exit codes; the same report on 1 and 3 threads.
#include <cmath>
#include <string>

#include "cli_fixture.h"

namespace {

// The L prism of side 2, arm 1, height 1 (volume 3; its hull 3.5), outward.
std::string lObj() {
    const double p[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    std::string s;
    for (int z = 0; z < 2; ++z)
        for (const auto& q : p) s += "v " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(z) + "\n";
    auto f = [&](int a, int b, int c) { s += "f " + std::to_string(a + 1) + " " + std::to_string(b + 1) + " " + std::to_string(c + 1) + "\n"; };
    for (int i = 1; i + 1 < 6; ++i) {
        f(0, i + 1, i);
        f(6, 6 + i, 6 + i + 1);
    }
    for (int i = 0; i < 6; ++i) {
        const int j = (i + 1) % 6;
        f(i, j, 6 + j);
        f(i, 6 + j, 6 + i);
    }
    return s;
}

class Score : public Cli {
protected:
    std::string p(const std::string& name) const { return quote((dir_ / name).string()); }
    nlohmann::json score(const std::string& args) const {
        const Result r = run("score " + args);
        EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
        return r.status == 0 ? r.json() : nlohmann::json::object();
    }
    // Two boxes [0, 0.6] and [0.4, 1] in x, as OBJ `o` groups.
    std::string twoBoxes() const {
        const double a0[3] = {0, 0, 0}, a1[3] = {0.6, 1, 1}, b0[3] = {0.4, 0, 0}, b1[3] = {1, 1, 1};
        return "o left\n" + boxLines(a0, a1, 1) + "o right\n" + boxLines(b0, b1, 9);
    }
};

double num(const nlohmann::json& j, const char* key) { return j[key].get<double>(); }

TEST_F(Score, ACubeAgainstItselfIsPerfect) {
    file("cube.obj", boxObj(0, 1));
    const nlohmann::json j = score(p("cube.obj") + " " + p("cube.obj"));
    EXPECT_EQ(j["solidkit"]["command"], "score");
    EXPECT_EQ(j["hull_count"], 1);
    EXPECT_EQ(j["total_vertices"], 8);
    EXPECT_EQ(j["hulls"][0]["planes"], 6);
    EXPECT_NEAR(num(j, "mesh_volume"), 1, 1e-12);
    EXPECT_NEAR(num(j, "unit"), 0.5, 0);
    EXPECT_LT(num(j, "concavity"), 1e-9);
    EXPECT_EQ(num(j, "coverage"), 1.0);
    EXPECT_LT(num(j, "hausdorff_hulls_to_mesh"), 1e-12);
    EXPECT_EQ(num(j, "hausdorff_mesh_to_hulls"), 0.0);
    EXPECT_NEAR(num(j, "volume_outside"), 0, 1e-12);
    EXPECT_EQ(num(j, "overlap"), 0.0);
    EXPECT_EQ(j["nonconvex_parts"], 0);
    for (const char* stage : {"read", "fit", "coverage", "hausdorff", "overlap", "total"}) EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
}

TEST_F(Score, TwoBoxesOverlapByTheirSlab) {
    file("cube.obj", boxObj(0, 1));
    file("hulls.obj", twoBoxes());
    const nlohmann::json j = score(p("cube.obj") + " " + p("hulls.obj"));
    EXPECT_EQ(j["hull_count"], 2);
    EXPECT_EQ(j["hulls"][0]["name"], "left");
    EXPECT_EQ(j["hulls"][1]["name"], "right");
    EXPECT_NEAR(num(j, "overlap"), 0.2, 1e-12);
    EXPECT_NEAR(num(j, "overlap_rel"), 0.2, 1e-12);
    EXPECT_EQ(j["overlap_pairs"], 1);
    EXPECT_NEAR(num(j, "volume_outside"), 0, 1e-12);
    EXPECT_EQ(num(j, "coverage"), 1.0);
    EXPECT_EQ(j["hulls_input"]["kind"], "file");
    EXPECT_EQ(j["hulls_input"]["parts"], 2);
}

TEST_F(Score, AnLAgainstItsHull) {
    // The L is its own one part, not convex: it is scored as its hull, with
    // a warning. Diagonal of the L's box: √(4 + 4 + 1) = 3.
    file("l.obj", lObj());
    const Result r = run("score " + p("l.obj") + " " + p("l.obj"));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_NE(r.err.find("1 of 1 hulls are not convex"), std::string::npos) << r.err;
    EXPECT_EQ(j["nonconvex_parts"], 1);
    EXPECT_EQ(j["hulls"][0]["convex"], false);
    EXPECT_NEAR(num(j, "diagonal"), 3, 1e-12);
    EXPECT_NEAR(num(j, "volume_outside"), 0.5, 1e-12);
    EXPECT_NEAR(num(j, "volume_outside_rel"), 0.5 / 3, 1e-12);
    EXPECT_LE(num(j, "hausdorff_hulls_to_mesh"), 0.5 / 3 + 1e-12);
    EXPECT_GT(num(j, "hausdorff_hulls_to_mesh"), 0.49 / 3);
    EXPECT_NEAR(num(j, "concavity"), 0.5, 0.01);  // unit 1 (half the side 2)
    EXPECT_EQ(num(j, "coverage"), 1.0);
}

TEST_F(Score, AHullSetMissingASlab) {
    // Only x <= 0.7 of the cube: 3.8 of its area 6 covered, the face x = 1 is
    // 0.3 from the hull, over the diagonal √3.
    file("cube.obj", boxObj(0, 1));
    file("part.obj", boxObj(0, 0.7));
    const nlohmann::json j = score(p("cube.obj") + " " + p("part.obj"));
    EXPECT_NEAR(num(j, "coverage"), 3.8 / 6, 7e-3);  // three binomial deviations of 48000 samples
    EXPECT_NEAR(num(j, "hausdorff_mesh_to_hulls"), 0.3 / std::sqrt(3.0), 1e-12);
    EXPECT_GT(j["samples"].get<size_t>(), 10000u);
}

TEST_F(Score, AGlbOfNodesAsHulls) {
    // The two boxes through convert (one node per part): float32 corners, so
    // the slab's volume to float32's precision.
    file("cube.obj", boxObj(0, 1));
    file("hulls.obj", twoBoxes());
    ASSERT_EQ(run("convert " + p("hulls.obj") + " -o " + p("hulls.glb")).status, 0);
    const nlohmann::json j = score(p("cube.obj") + " " + p("hulls.glb"));
    EXPECT_EQ(j["hull_count"], 2);
    EXPECT_NEAR(num(j, "overlap"), 0.2, 1e-6);
    EXPECT_EQ(j["hulls_input"]["format"], "glb");
}

TEST_F(Score, WhatDecomposeWritesScoresAsItsReport) {
    file("cube.obj", boxObj(0, 1));
    ASSERT_EQ(run("decompose " + p("cube.obj") + " -o " + p("hulls.glb")).status, 0);
    const nlohmann::json j = score(p("cube.obj") + " " + p("hulls.glb"));
    EXPECT_EQ(j["hull_count"], 1);
    EXPECT_EQ(j["hulls"][0]["name"], "hull_000");
    EXPECT_EQ(num(j, "coverage"), 1.0);
}

TEST_F(Score, AFolderOfFilesAsHulls) {
    file("cube.obj", boxObj(0, 1));
    fs::create_directory(dir_ / "hulls");
    file("hulls/b.obj", boxObj(0.4, 1));
    file("hulls/a.obj", boxObj(0, 0.6));
    file("hulls/README.txt", "not a mesh\n");
    const nlohmann::json j = score(p("cube.obj") + " " + p("hulls"));
    EXPECT_EQ(j["hull_count"], 2);
    EXPECT_EQ(j["hulls"][0]["name"], "a.obj");
    EXPECT_EQ(j["hulls"][1]["name"], "b.obj");
    EXPECT_NEAR(num(j, "overlap"), 0.2, 1e-12);
    EXPECT_EQ(j["hulls_input"]["kind"], "folder");
    EXPECT_EQ(j["hulls_input"]["files"], 2);
}

TEST_F(Score, AnOpenMeshIsScoredAgainstTheSurfaceDecomposeRebuilds) {
    // The unit cube without its top (two triangles, the last of boxLines's
    // faces at z = 1 dropped): open, so rebuilt, on a grid of cell 0.0125
    // (half of 0.05 of the unit 0.5), within a cell of the cube.
    std::string open = boxObj(0, 1);
    open = open.substr(0, open.rfind("f ", open.rfind("f ") - 1));
    file("open.obj", open);
    file("cube.obj", boxObj(0, 1));
    const nlohmann::json j = score(p("open.obj") + " " + p("cube.obj"));
    EXPECT_EQ(j["preprocess"]["rebuilt"], true);
    EXPECT_NEAR(j["preprocess"]["grid"]["cell"].get<double>(), 0.0125, 1e-12);
    EXPECT_NEAR(num(j, "mesh_volume"), 1, 0.05);
    EXPECT_LT(num(j, "hausdorff_mesh_to_hulls") * num(j, "diagonal"), 0.0125);
    EXPECT_LT(num(j, "hausdorff_hulls_to_mesh") * num(j, "diagonal"), 0.0125);
    EXPECT_LT(num(j, "concavity"), 0.05);
    const Result off = run("score " + p("open.obj") + " " + p("cube.obj") + " --preprocess off");
    EXPECT_EQ(off.status, 4);
    EXPECT_NE(off.err.find("boundary edges"), std::string::npos) << off.err;
}

TEST_F(Score, BadInputExitsWithItsCode) {
    file("cube.obj", boxObj(0, 1));
    file("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
    file("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n");
    file("garbage.obj", "f 1 2 3\n");
    fs::create_directory(dir_ / "empty");
    const struct {
        std::string args;
        int status;
        const char* says;
    } cases[] = {
        {p("open.obj") + " " + p("cube.obj") + " --preprocess off", 4, "boundary edges"},
        {p("cube.obj") + " " + p("cube.obj") + " --preprocess sometimes", 2, "--preprocess"},
        {p("cube.obj") + " " + p("missing.obj"), 3, "missing.obj: no such file or folder"},
        {p("cube.obj") + " " + p("missing_folder/"), 3, "no such file or folder"},
        {p("missing.obj") + " " + p("cube.obj"), 3, "missing.obj"},
        {p("garbage.obj") + " " + p("cube.obj"), 3, "garbage.obj"},
        {p("cube.obj") + " " + p("points.obj"), 4, "points.obj: no parts"},
        {p("cube.obj") + " " + p("empty"), 4, "empty: no mesh files"},
        {p("cube.obj"), 2, "HULLS"},
        {"- - --format obj --hulls-format obj", 2, "both are stdin"},
        {p("cube.obj") + " " + p("cube.obj") + " --concavity-unit 0", 2, "concavity-unit"},
    };
    for (const auto& c : cases) {
        const Result r = run("score " + c.args);
        EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args;
    }
}

TEST_F(Score, AFlatHullIsLeftOutAndNamed) {
    // The cube's own hull and a flat square on its top (as V-HACD writes on
    // some inputs): the square encloses nothing, the cube is scored alone.
    file("cube.obj", boxObj(0, 1));
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    file("hulls.obj", "o box\n" + boxLines(lo, hi, 1) +
                          "o square\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 9 10 11\nf 9 11 12\n");
    const Result r = run("score " + p("cube.obj") + " " + p("hulls.obj"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("1 of 2 hulls are flat (their points span fewer than three dimensions: square)"), std::string::npos)
        << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["hull_count"], 1);
    EXPECT_EQ(j["flat_parts"], nlohmann::json::array({"square"}));
    EXPECT_EQ(num(j, "coverage"), 1.0);
    EXPECT_EQ(j["total_vertices"], 8);
    // Only flat parts: nothing to score (exit 4), in a file or a folder.
    file("flat.obj", "o square\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 2 3\nf 1 3 4\n");
    const Result only = run("score " + p("cube.obj") + " " + p("flat.obj"));
    EXPECT_EQ(only.status, 4) << only.err;
    EXPECT_NE(only.err.find("every part is flat"), std::string::npos) << only.err;
    fs::create_directory(dir_ / "flats");
    fs::copy_file(dir_ / "flat.obj", dir_ / "flats" / "a.obj");
    const Result folder = run("score " + p("cube.obj") + " " + p("flats"));
    EXPECT_EQ(folder.status, 4) << folder.err;
    EXPECT_NE(folder.err.find("every file is flat"), std::string::npos) << folder.err;
}

TEST_F(Score, AnInwardMeshIsTurnedWithAWarning) {
    std::string inward = boxObj(0, 1);
    // Every face reversed: `f a b c` becomes `f a c b`.
    std::string flipped;
    std::istringstream lines(inward);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("f ", 0) == 0) {
            std::istringstream w(line.substr(2));
            std::string a, b, c;
            w >> a >> b >> c;
            line = "f " + a + " " + c + " " + b;
        }
        flipped += line + "\n";
    }
    file("inward.obj", flipped);
    file("cube.obj", inward);
    const Result r = run("score " + p("inward.obj") + " " + p("cube.obj"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("faces inward"), std::string::npos) << r.err;
    EXPECT_NEAR(num(r.json(), "mesh_volume"), 1, 1e-12);
    EXPECT_EQ(num(r.json(), "coverage"), 1.0);
}

TEST_F(Score, TheSameReportOnOneAndThreeThreads) {
    file("l.obj", lObj());
    const double a0[3] = {0, 0, 0}, a1[3] = {2, 1, 1}, b0[3] = {0, 0.5, 0}, b1[3] = {1, 2, 1}, c0[3] = {1.2, 1.2, 0.2},
                 c1[3] = {1.8, 1.8, 0.8};
    file("hulls.obj", "o a\n" + boxLines(a0, a1, 1) + "o b\n" + boxLines(b0, b1, 9) + "o c\n" + boxLines(c0, c1, 17));
    nlohmann::json one = score(p("l.obj") + " " + p("hulls.obj") + " --threads 1 --json");
    nlohmann::json three = score(p("l.obj") + " " + p("hulls.obj") + " --threads 3 --json");
    one.erase("seconds");
    three.erase("seconds");
    EXPECT_EQ(one.dump(), three.dump());
    EXPECT_NEAR(num(one, "overlap"), 0.5, 1e-12);
    EXPECT_EQ(one["hulls"][0]["corners"].size(), 8u);
}

}  // namespace
