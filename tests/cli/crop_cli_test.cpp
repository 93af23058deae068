// `solidkit crop` end to end: what the user receives is checked by the other
// commands (`check --require solid`, `massprops`) and by volumes from geometry
// (half a cube, a box inside a cube, inclusion-exclusion for convex cuts).
#include <cmath>
#include <cstdio>
#include <string>

#include "cli_fixture.h"

namespace {

// The axis-aligned box [lo, hi]^3 as an OBJ: 8 vertices, 12 outward triangles.
std::string cubeObj(double lo, double hi, double shift = 0) {
    const double low[3] = {lo + shift, lo, lo}, high[3] = {hi + shift, hi, hi};
    return boxLines(low, high);
}

double sumOf(const nlohmann::json& pieces, const char* key) {
    double s = 0;
    for (const auto& p : pieces) s += p[key].get<double>();
    return s;
}

TEST_F(Cli, CropCubeInHalfIsASolidOfHalfTheVolume) {
    const fs::path out = dir_ / "half.obj";
    const Result r = run("crop " + quote(data("cube.obj")) + " --plane 1,0,0,-0.5 -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "crop");
    EXPECT_DOUBLE_EQ(j["input_volume"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j["volume_kept"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["volume_removed"].get<double>(), 0.5);
    EXPECT_EQ(j["closed"], true);
    ASSERT_EQ(j["planes"].size(), 1u);
    EXPECT_EQ(j["planes"][0]["loops"], 1);
    EXPECT_DOUBLE_EQ(j["planes"][0]["cap_area"].get<double>(), 1.0);
    // What the user receives, by the other commands.
    const Result check = run("check " + quote(out.string()) + " --require solid");
    EXPECT_EQ(check.status, 0) << check.out;
    const Result mass = run("massprops " + quote(out.string()));
    ASSERT_EQ(mass.status, 0) << mass.err;
    EXPECT_DOUBLE_EQ(mass.json()["volume"].get<double>(), 0.5);
}

TEST_F(Cli, CropThroughSeamsOfATexturedMeshStaysSolid) {
    // spot.obj repeats vertices along its UV seams; the cut runs through them.
    for (const char* plane : {"0,0,1,0", "0.3,-0.5,0.8,0.05", "1,0,0,-0.1"}) {
        const fs::path out = dir_ / "spot.glb";
        const Result r = run("crop " + quote(data("spot.obj")) + " --plane " + plane + " --keep above -o " + quote(out.string()));
        ASSERT_EQ(r.status, 0) << plane << r.err;
        const nlohmann::json j = r.json();
        EXPECT_EQ(j["closed"], true) << plane;
        EXPECT_NEAR(j["volume_kept"].get<double>() + j["volume_removed"].get<double>(), j["input_volume"].get<double>(),
                    1e-9 * j["input_volume"].get<double>())
            << plane;
        const Result check = run("check " + quote(out.string()) + " --require closed,manifold,oriented");
        EXPECT_EQ(check.status, 0) << plane << check.out;
    }
}

TEST_F(Cli, CropBoxOfACube) {
    const fs::path cube = file("cube.obj", cubeObj(0, 1));
    const fs::path out = dir_ / "box.ply";
    const Result r = run("crop " + quote(cube.string()) + " --box 0.25,0.25,-1,0.75,0.75,0.5 -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_DOUBLE_EQ(j["volume_kept"].get<double>(), 0.125);
    EXPECT_DOUBLE_EQ(j["volume_removed"].get<double>(), 0.875);
    EXPECT_EQ(j["planes"].size(), 6u);
    EXPECT_EQ(j["planes"][5]["loops"], 0);  // z >= -1 misses the cube
    EXPECT_EQ(run("check " + quote(out.string()) + " --require solid").status, 0);
}

TEST_F(Cli, CropKeepBothWritesBothSidesAsParts) {
    const fs::path out = dir_ / "both.obj";
    const Result r = run("crop " + quote(file("c.obj", cubeObj(0, 2)).string()) + " --plane 0,1,0,-0.5 --keep both --json -o " +
                         quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    ASSERT_EQ(j["pieces"].size(), 2u);
    EXPECT_EQ(j["pieces"][0]["name"], "below");
    EXPECT_EQ(j["pieces"][1]["name"], "above");
    EXPECT_DOUBLE_EQ(j["pieces"][0]["volume"].get<double>(), 2.0);
    EXPECT_DOUBLE_EQ(j["pieces"][1]["volume"].get<double>(), 6.0);
    std::vector<std::string> names;
    for (const auto& p : j["parts"]) names.push_back(p["name"]);
    EXPECT_EQ(names, (std::vector<std::string>{"below", "below.cap", "above", "above.cap"}));
    const std::string obj = slurp(out);
    for (const std::string& n : names) EXPECT_NE(obj.find("o " + n + "\n"), std::string::npos) << n;
}

TEST_F(Cli, CropSubtractAndWithFollowInclusionExclusion) {
    // A = [0, 2]^3, B = [1, 3] x [0, 2]^2 shifted: A ∩ B = [1, 2] x [0, 2]^2 (volume 4), A - B volume 4.
    const fs::path a = file("a.obj", cubeObj(0, 2));
    const fs::path b = file("b.obj", cubeObj(0, 2, 1));
    const Result with = run("crop " + quote(a.string()) + " --with " + quote(b.string()) + " -o " + quote((dir_ / "and.obj").string()));
    ASSERT_EQ(with.status, 0) << with.err;
    EXPECT_DOUBLE_EQ(with.json()["volume_kept"].get<double>(), 4.0);
    const Result sub = run("crop " + quote(a.string()) + " --subtract " + quote(b.string()) + " -o " + quote((dir_ / "minus.obj").string()));
    ASSERT_EQ(sub.status, 0) << sub.err;
    const nlohmann::json j = sub.json();
    EXPECT_DOUBLE_EQ(sumOf(j["pieces"], "volume"), 4.0);
    for (const auto& p : j["pieces"]) EXPECT_EQ(p["closed"], true);
    // A small box inside: 8 - 1 remains, in pieces.
    const fs::path inner = file("inner.obj", cubeObj(0.5, 1.5));
    const Result hole = run("crop " + quote(a.string()) + " --subtract " + quote(inner.string()));
    ASSERT_EQ(hole.status, 0) << hole.err;
    EXPECT_NEAR(sumOf(hole.json()["pieces"], "volume"), 7.0, 1e-12);
    EXPECT_EQ(hole.json()["pieces"].size(), 6u);
}

TEST_F(Cli, CropOfAnOpenSurfaceNeedsAllowOpen) {
    std::string open = cubeObj(0, 1);
    open = open.substr(0, open.rfind("f "));  // drop the last triangle
    const fs::path in = file("open.obj", open);
    const fs::path out = dir_ / "never.obj";
    const Result r = run("crop " + quote(in.string()) + " --plane 1,0,0,-0.5 -o " + quote(out.string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find(in.string() + ": not a closed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("3 boundary edges"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    const Result allowed = run("crop " + quote(in.string()) + " --plane 1,0,0,-0.5 --allow-open -o " + quote(out.string()));
    ASSERT_EQ(allowed.status, 0) << allowed.err;
    EXPECT_EQ(allowed.json()["closed"], false);
    EXPECT_EQ(allowed.json()["planes"][0]["loops"], 0);
    EXPECT_NE(allowed.err.find("without caps"), std::string::npos) << allowed.err;
}

TEST_F(Cli, CropByAPlaneThatMisses) {
    const fs::path cube = file("cube.obj", cubeObj(0, 1));
    const Result all = run("crop " + quote(cube.string()) + " --plane 0,0,1,-5");
    ASSERT_EQ(all.status, 0) << all.err;
    EXPECT_DOUBLE_EQ(all.json()["volume_kept"].get<double>(), 1.0);
    EXPECT_NE(all.err.find("do not cut the mesh"), std::string::npos) << all.err;
    const fs::path out = dir_ / "never.obj";
    const Result none = run("crop " + quote(cube.string()) + " --plane 0,0,1,5 -o " + quote(out.string()));
    EXPECT_EQ(none.status, 4);
    EXPECT_NE(none.err.find("nothing is left below the planes"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, CropUsageErrors) {
    const std::string cube = quote(file("cube.obj", cubeObj(0, 1)).string());
    EXPECT_EQ(run("crop " + cube).status, 2);                                  // nothing to cut by
    EXPECT_EQ(run("crop " + cube + " --plane 1,0,0").status, 2);               // three numbers
    EXPECT_EQ(run("crop " + cube + " --plane 1,0,x,0").status, 2);             // not a number
    EXPECT_EQ(run("crop " + cube + " --plane 0,0,0,1").status, 2);             // zero normal
    EXPECT_EQ(run("crop " + cube + " --plane 1,0,0,nan").status, 2);           // not finite
    EXPECT_EQ(run("crop " + cube + " --box 1,0,0,0,1,1").status, 2);           // low corner above the high one
    EXPECT_EQ(run("crop " + cube + " --subtract " + cube + " --plane 1,0,0,0").status, 2);
    EXPECT_EQ(run("crop " + cube + " --plane 1,0,0,0 --keep sideways").status, 2);
    EXPECT_EQ(run("crop " + cube + " --plane 1,0,0,0 --cap-uv 0").status, 2);
    EXPECT_EQ(run("crop " + quote((dir_ / "missing.obj").string()) + " --plane 1,0,0,0").status, 3);
}

TEST_F(Cli, CropIsDeterministicOnAnyThreadCount) {
    const Result a = run("crop " + quote(data("spot.obj")) + " --plane 0.2,0.7,-0.3,0.01 --keep both -o - --output-format obj --threads 1");
    const Result b = run("crop " + quote(data("spot.obj")) + " --plane 0.2,0.7,-0.3,0.01 --keep both -o - --output-format obj --threads 2");
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_FALSE(a.out.empty());
    EXPECT_EQ(a.out, b.out);
}

TEST_F(Cli, BoxCropIsDeterministicOnAnyThreadCount) {
    // Several planes: the band cuts, the pieces joined on the threads, and
    // the removed pieces written too (--keep both), and their report.
    for (const std::string keep : {"both", "below"}) {
        std::string first_out, first_json;
        for (const int threads : {1, 2, 3}) {
            const std::string args = "crop " + quote(data("spot.obj")) + " --box -0.3,-0.4,-0.2,0.25,0.5,0.3 --keep " + keep +
                                     " --threads " + std::to_string(threads);
            const Result mesh = run(args + " -o - --output-format obj");
            const Result json = run(args + " --json");
            ASSERT_EQ(mesh.status, 0) << mesh.err;
            ASSERT_EQ(json.status, 0) << json.err;
            EXPECT_FALSE(mesh.out.empty());
            if (threads == 1) {
                first_out = mesh.out;
                first_json = json.out;
            }
            EXPECT_EQ(mesh.out, first_out) << keep << " on " << threads << " threads";
            EXPECT_EQ(json.out, first_json) << keep << " on " << threads << " threads";
        }
    }
}

}  // namespace

namespace {

// Planes within rounding of a vertex: rabbit.obj has 40 vertices 1e-16 off
// x = 0, fandisk.off one vertex off the tilted plane. Moved onto the plane,
// they leave no zero-size triangle for `check`'s weld to fold.
TEST_F(Cli, CropByAPlaneGrazingVerticesLeavesNoDegenerateTriangles) {
    const std::pair<const char*, const char*> cases[] = {{"rabbit.obj", "1,0,0,0"}, {"fandisk.off", "-0.7,0.2,0.3,0.05"}};
    for (const auto& [mesh, plane] : cases) {
        for (const char* keep : {"below", "above"}) {
            const fs::path out = dir_ / "piece.ply";
            const Result r = run("crop " + quote(corpus(mesh)) + " --plane " + plane + " --keep " + keep + " -o " + quote(out.string()));
            ASSERT_EQ(r.status, 0) << mesh << r.err;
            EXPECT_GT(r.json()["vertices_moved_near_planes"].get<int>(), 0) << mesh;
            const Result check = run("check " + quote(out.string()) + " --require closed,manifold,oriented,no_degenerate_triangles");
            EXPECT_EQ(check.status, 0) << mesh << " " << keep << "\n" << check.out;
        }
    }
}

// The Menger sponge cut through its holes: one cap with many loops. Its
// points are float32 (GLB), so vertices within a float32 step of the plane
// move onto it, and the volumes add up to what those moves sweep (about
// float32's resolution), written as PLY (doubles) or GLB (float32 again).
TEST_F(Cli, CropOfTheMengerSpongeCapsEveryHole) {
    for (const auto& [name, rel] : {std::pair{"menger.ply", 1e-7}, std::pair{"menger.glb", 1e-7}}) {
        const fs::path out = dir_ / name;
        const Result r = run("crop " + quote(corpus("mengerSponge3.glb")) + " --plane 0.31,0.52,0.79,0 -o " + quote(out.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json j = r.json();
        EXPECT_GT(j["planes"][0]["loops"].get<int>(), 10);
        EXPECT_EQ(j["closed"], true);
        EXPECT_NEAR(j["volume_kept"].get<double>() + j["volume_removed"].get<double>(), j["input_volume"].get<double>(),
                    rel * j["input_volume"].get<double>())
            << name;
        EXPECT_EQ(run("check " + quote(out.string()) + " --require solid").status, 0) << name;
    }
}

}  // namespace

namespace {

// A convex input with positions only takes the convex path (halfspace.h):
// the destruction case of slide 35, a box inside a box subtracted as six
// convex pieces, and a cut exactly through three corners.
TEST_F(Cli, CropOfAConvexInputTakesTheConvexPath) {
    const fs::path a = file("a.obj", cubeObj(0, 2));
    const fs::path inner = file("inner.obj", cubeObj(0.5, 1.5));
    const Result sub = run("crop " + quote(a.string()) + " --subtract " + quote(inner.string()) + " -o " + quote((dir_ / "p.obj").string()));
    ASSERT_EQ(sub.status, 0) << sub.err;
    const nlohmann::json j = sub.json();
    EXPECT_EQ(j["path"], "convex");
    EXPECT_EQ(j["sliver_cuts"], 0);
    ASSERT_EQ(j["pieces"].size(), 6u);
    EXPECT_DOUBLE_EQ(sumOf(j["pieces"], "volume"), 7.0);
    for (const auto& p : j["pieces"]) EXPECT_EQ(p["closed"], true);
    // x + y + z = 2 runs through the corners (2,0,0), (0,2,0), (0,0,2): a tetrahedron stays.
    const Result corner = run("crop " + quote(a.string()) + " --plane 1,1,1,-2 --keep both -o " + quote((dir_ / "t.obj").string()));
    ASSERT_EQ(corner.status, 0) << corner.err;
    EXPECT_EQ(corner.json()["path"], "convex");
    EXPECT_NEAR(corner.json()["volume_kept"].get<double>(), 8.0 / 6.0, 1e-15);
    EXPECT_NEAR(corner.json()["planes"][0]["cap_area"].get<double>(), std::sqrt(3.0) / 4 * 8, 1e-14);  // equilateral, side 2√2
    // The same cut of the same box with a part name takes the mesh path: the same volume.
    const Result mesh = run("crop " + quote(data("cube.obj")) + " --plane 1,1,1,-1");
    ASSERT_EQ(mesh.status, 0) << mesh.err;
    EXPECT_EQ(mesh.json()["path"], "mesh");
    EXPECT_NEAR(mesh.json()["volume_kept"].get<double>(), 1.0 / 6.0, 1e-15);
}

// A convex mesh where more than three faces meet at a corner (a UV sphere:
// `slices` at each pole, six at every other corner) takes the mesh path and
// gives closed pieces: through the planes, each such corner would come out
// as several corners a rounding apart (a regression: the convex path wrote
// degenerate triangles and touching edges here, and took 18 s on 5,120
// triangles).
TEST_F(Cli, CropOfASphereWhereManyFacesMeetGivesClosedPieces) {
    const int slices = 24, stacks = 12;
    std::string obj = "v 0 0 1\n";
    for (int i = 1; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const double theta = M_PI * i / stacks, phi = 2 * M_PI * j / slices;
            char line[96];
            std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                          std::cos(theta));
            obj += line;
        }
    obj += "v 0 0 -1\n";
    const auto ring = [&](int i, int j) { return 2 + (i - 1) * slices + (j % slices); };  // OBJ indices from 1
    const int south = 2 + (stacks - 1) * slices;
    auto face = [&obj](int a, int b, int c) { obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n"; };
    for (int j = 0; j < slices; ++j) face(1, ring(1, j), ring(1, j + 1));
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) face(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)), face(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    for (int j = 0; j < slices; ++j) face(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
    const fs::path in = file("sphere.obj", obj), out = dir_ / "below.obj";
    const Result r = run("crop " + quote(in.string()) + " --plane 0.1,0.2,1,-0.3 -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["path"], "mesh");
    EXPECT_EQ(j["closed"], true);
    EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
    const Result check = run("check " + quote(out.string()) + " --require solid,no_degenerate_triangles");
    EXPECT_EQ(check.status, 0) << check.out;
}

TEST_F(Cli, CropQuantizeRoundsEveryPlaneToSmallIntegers) {
    const fs::path a = file("a.obj", cubeObj(0, 2));
    for (const std::string& in : {a.string(), data("spot.obj")}) {
        const Result r = run("crop " + quote(in) + " --plane 0.3,0.5,0.8,-1 --plane -0.7,0.1,0.2,0.3 --quantize 3");
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json j = r.json();
        for (const auto& p : j["planes"])
            for (int k = 0; k < 3; ++k) {
                const double c = p["plane"][k].get<double>();
                EXPECT_EQ(c, std::round(c)) << p;
                EXPECT_LE(std::fabs(c), 3.0) << p;
            }
        EXPECT_NEAR(j["volume_kept"].get<double>() + j["volume_removed"].get<double>(), j["input_volume"].get<double>(),
                    1e-12 * j["input_volume"].get<double>());
    }
    EXPECT_EQ(run("crop " + quote(a.string()) + " --plane 1,0,0,0 --quantize 0").status, 2);
    EXPECT_EQ(run("crop " + quote(a.string()) + " --plane 1,0,0,0 --quantize 6").status, 2);
}

}  // namespace
