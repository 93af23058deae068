// `solidkit raycast` and `solidkit inside` end to end: the per-ray and
// per-point records, every query mode and output format, identical bytes for any
// thread count, and bad records refused with the line named.
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <vector>

#include "cli_fixture.h"

namespace {

// Against the unit cube of data/cube.obj: one ray in through x = 0, one that
// misses, one from the centre.
const char* kRays = "# origin direction\n-1 0.5 0.25 1 0 0\n-1 2 0.5 1 0 0\n0.5 0.5 0.5 0 0 2\n";

TEST_F(Cli, RaycastClosestGivesTheHitRecord) {
    const Result r = run("raycast " + quote(data("cube.obj")) + " --rays - -q", file("rays.txt", kRays).string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // -q: no summary
    const auto j = ndjsonLines(r.out);
    ASSERT_EQ(j.size(), 3u);
    EXPECT_EQ(j[0]["hit"], true);
    EXPECT_EQ(j[0]["t"], 1.0);
    EXPECT_EQ(j[0]["point"], (std::vector<double>{0, 0.5, 0.25}));
    EXPECT_EQ(j[0]["normal"], (std::vector<double>{-1, 0, 0}));
    EXPECT_EQ(j[0]["front"], true);
    const double u = j[0]["uv"][0], v = j[0]["uv"][1];
    EXPECT_TRUE(u >= 0 && v >= 0 && u + v <= 1);
    EXPECT_EQ(j[1], nlohmann::json({{"hit", false}}));
    EXPECT_EQ(j[2]["t"], 0.25);  // t in lengths of the direction (2)
    EXPECT_EQ(j[2]["front"], false);  // from inside: a back face (slide 15)
}

TEST_F(Cli, RaycastAnyAllCountAndFormats) {
    const fs::path rays = file("rays.txt", kRays);
    const std::string base = "raycast " + quote(data("cube.obj")) + " --rays " + quote(rays.string()) + " -q ";
    const Result any = run(base + "--any");
    ASSERT_EQ(any.status, 0) << any.err;
    EXPECT_EQ(any.out, "{\"hit\":true}\n{\"hit\":false}\n{\"hit\":true}\n");
    const Result count = run(base + "--count --output-format text");
    EXPECT_EQ(count.out, "2\n0\n1\n");
    const Result all = run(base + "--all");
    const auto j = ndjsonLines(all.out);
    ASSERT_EQ(j[0]["hits"].size(), 2u);
    EXPECT_EQ(j[0]["hits"][0]["t"], 1.0);
    EXPECT_EQ(j[0]["hits"][1]["t"], 2.0);
    EXPECT_EQ(j[0]["hits"][1]["front"], false);
    EXPECT_TRUE(j[1]["hits"].empty());
    const Result text = run(base + "--output-format text");
    EXPECT_EQ(text.out.substr(0, 2), "1 ");
    EXPECT_NE(text.out.find("\ninf\n"), std::string::npos) << text.out;
    const Result f32 = run(base + "--output-format f32");
    EXPECT_EQ(f32.out.size(), 3u * 16);
    float t0;
    std::memcpy(&t0, f32.out.data(), 4);
    EXPECT_EQ(t0, 1.0f);
    EXPECT_EQ(run(base + "--all --output-format f32").status, 2);
    EXPECT_EQ(run(base + "--any --count").status, 2);
    const Result stats = run(base + "--stats");
    const auto s = ndjsonLines(stats.out);
    ASSERT_EQ(s.size(), 4u);
    EXPECT_EQ(s[3]["stats"]["rays"], 3);
    EXPECT_EQ(s[3]["stats"]["hits"], 2);
}

TEST_F(Cli, RaycastIsTheSameOnAnyThreadCount) {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1, 1);
    std::ostringstream rays;
    rays.precision(17);
    for (int i = 0; i < 20000; ++i) rays << u(rng) * 2 << ' ' << u(rng) * 2 << ' ' << 3 << ' ' << u(rng) * 0.3 << ' ' << u(rng) * 0.3 << " -1\n";
    const fs::path path = file("rays.txt", rays.str());
    const std::string base = "raycast " + quote(data("spot.obj")) + " --rays " + quote(path.string()) + " -q ";
    const Result one = run(base + "--threads 1"), two = run(base + "--threads 2"), three = run(base + "--threads 3");
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_EQ(one.out, two.out);
    EXPECT_EQ(one.out, three.out);
    EXPECT_NE(one.out.find("\"hit\":true"), std::string::npos);
    const Result c1 = run(base + "--count --threads 1"), c2 = run(base + "--count --threads 2");
    EXPECT_EQ(c1.out, c2.out);
    // The spatial-split hierarchy changes the work, never the answers.
    EXPECT_EQ(run(base + "--bvh sbvh").out, one.out);
    EXPECT_EQ(run(base + "--bvh sbvh --count").out, c1.out);
    EXPECT_EQ(run(base + "--bvh sbvh --all").out, run(base + "--all").out);
}

TEST_F(Cli, RaycastRefusesBadRaysNamingTheLine) {
    const std::string mesh = quote(data("cube.obj"));
    const Result zero = run("raycast " + mesh + " --rays " + quote(file("z.txt", "0 0 0 1 0 0\n0 0 0 0 0 0\n").string()));
    EXPECT_EQ(zero.status, 3);
    EXPECT_NE(zero.err.find("line 2"), std::string::npos) << zero.err;
    const Result nan = run("raycast " + mesh + " --rays " + quote(file("n.txt", "nan 0 0 1 0 0\n").string()));
    EXPECT_EQ(nan.status, 3);
    EXPECT_NE(nan.err.find("line 1"), std::string::npos) << nan.err;
    const Result empty = run("raycast " + mesh + " --rays " + quote(file("e.txt", "").string()) + " -q");
    EXPECT_EQ(empty.status, 0) << empty.err;
    EXPECT_TRUE(empty.out.empty());
    EXPECT_EQ(run("raycast - --format obj --rays -").status, 2);
    const Result missing = run("raycast " + mesh + " --rays " + quote((dir_ / "absent.txt").string()));
    EXPECT_EQ(missing.status, 3);
}

const char* kPoints = "0.5 0.5 0.5\n2 0.5 0.5\n1 0.5 0.5\n0.999 0.2 0.3\n";

TEST_F(Cli, InsideByWindingAndByRay) {
    const fs::path pts = file("p.xyz", kPoints);
    for (const char* method : {"winding", "ray"}) {
        const Result r = run("inside " + quote(data("cube.obj")) + " --points " + quote(pts.string()) + " --method " + method);
        ASSERT_EQ(r.status, 0) << method << ": " << r.err;
        const auto j = ndjsonLines(r.out);
        ASSERT_EQ(j.size(), 4u);
        EXPECT_EQ(j[0]["inside"], true) << method;
        EXPECT_NEAR(j[0]["winding"].get<double>(), 1.0, 1e-9) << method;
        EXPECT_EQ(j[0]["on_surface"], false);
        EXPECT_EQ(j[1]["inside"], false) << method;
        EXPECT_NEAR(j[1]["winding"].get<double>(), 0.0, 1e-9) << method;
        EXPECT_EQ(j[2]["on_surface"], true) << method;  // on the face x = 1
        EXPECT_EQ(j[3]["inside"], true) << method;
        EXPECT_EQ(j[3]["on_surface"], false) << method;
    }
}

// An open box (the top face removed): --method ray refuses it, the winding number
// at the centre is 1 - (solid angle of the hole) / 4π = 5/6.
TEST_F(Cli, InsideOnAnOpenMesh) {
    const fs::path open = file("open.obj",
                               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                               "f 1 3 4 2\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
    const fs::path pts = file("c.xyz", "0.5 0.5 0.5\n");
    const Result w = run("inside " + quote(open.string()) + " --points " + quote(pts.string()));
    ASSERT_EQ(w.status, 0) << w.err;
    EXPECT_NEAR(ndjsonLines(w.out)[0]["winding"].get<double>(), 5.0 / 6.0, 1e-12);
    const Result ray = run("inside " + quote(open.string()) + " --points " + quote(pts.string()) + " --method ray");
    EXPECT_EQ(ray.status, 4);
    EXPECT_NE(ray.err.find("boundary edges"), std::string::npos) << ray.err;
    const Result text = run("inside " + quote(data("cube.obj")) + " --points - --output-format text", pts.string());
    std::istringstream fields(text.out);
    int inside = -1, on_surface = -1;
    double winding = 0;
    fields >> inside >> winding >> on_surface;
    EXPECT_EQ(inside, 1);
    EXPECT_NEAR(winding, 1.0, 1e-12);
    EXPECT_EQ(on_surface, 0);
}

// The unit cube of data/cube.obj with every face reversed: closed, consistent,
// facing inward. Both methods orient it outward and say so, so that `inside`
// never contradicts `winding` on the same line.
TEST_F(Cli, InsideOnAnInsideOutMesh) {
    const fs::path inverted = file("inverted.obj",
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                                   "f 2 4 3 1\nf 7 8 6 5\nf 5 6 2 1\nf 4 8 7 3\nf 3 7 5 1\nf 6 8 4 2\n");
    const fs::path pts = file("p.xyz", kPoints);
    for (const char* method : {"ray", "winding"}) {
        const Result r = run("inside " + quote(inverted.string()) + " --points " + quote(pts.string()) + " --method " + method);
        ASSERT_EQ(r.status, 0) << method << ": " << r.err;
        EXPECT_NE(r.err.find("faces inward"), std::string::npos) << method << ": " << r.err;
        const auto j = ndjsonLines(r.out);
        ASSERT_EQ(j.size(), 4u);
        for (size_t i = 0; i < j.size(); ++i)
            EXPECT_EQ(j[i]["inside"].get<bool>(), j[i]["winding"].get<double>() > 0.5) << method << ", point " << i;
        EXPECT_EQ(j[0]["inside"], true) << method;
        EXPECT_NEAR(j[0]["winding"].get<double>(), 1.0, 1e-9) << method;
        EXPECT_EQ(j[1]["inside"], false) << method;
        EXPECT_NEAR(j[1]["winding"].get<double>(), 0.0, 1e-9) << method;
        EXPECT_EQ(j[3]["inside"], true) << method;
    }
    // An outward mesh gets no such warning.
    const Result outward = run("inside " + quote(data("cube.obj")) + " --points " + quote(pts.string()) + " --method ray");
    EXPECT_EQ(outward.err.find("faces inward"), std::string::npos) << outward.err;
}

// An ASCII STL cube [-1, 1]^3 whose face x = 1 is split along its diagonal from
// (1, -1, -1) to (1, 1, 1), and whose two triangles there write the diagonal's
// corners with the last of eleven digits changed, each moved 1e-10 away from the
// other triangle: a crack 2.8e-10 wide, which the weld (3.5e-9 here) closes. The
// probe ray from (0, -1/3, 0) leaves the cube at (1, 1/3, 1/3) on that diagonal,
// through the crack. Traced on the triangles as written it escapes (winding 0);
// traced on the welded mesh, which is what was judged closed, it crosses the face.
TEST_F(Cli, InsideByRayTracesTheWeldedMesh) {
    struct Tri {
        const char* a;
        const char* b;
        const char* c;
    };
    const std::vector<Tri> tris = {
        // x = 1, split along the diagonal; A on the side y > z, B on the side y < z.
        {"1 -0.9999999999 -1.0000000001", "1 1 -1", "1 1.0000000001 0.9999999999"},  // A, corners moved by (0, +, -)
        {"1 -1.0000000001 -0.9999999999", "1 0.9999999999 1.0000000001", "1 -1 1"},  // B, corners moved by (0, -, +)
        {"-1 -1 -1", "-1 -1 1", "-1 1 1"}, {"-1 -1 -1", "-1 1 1", "-1 1 -1"},            // x = -1
        {"-1 1 -1", "-1 1 1", "1 1 1"}, {"-1 1 -1", "1 1 1", "1 1 -1"},                  // y = 1
        {"-1 -1 -1", "1 -1 -1", "1 -1 1"}, {"-1 -1 -1", "1 -1 1", "-1 -1 1"},            // y = -1
        {"-1 -1 1", "1 -1 1", "1 1 1"}, {"-1 -1 1", "1 1 1", "-1 1 1"},                  // z = 1
        {"-1 -1 -1", "-1 1 -1", "1 1 -1"}, {"-1 -1 -1", "1 1 -1", "1 -1 -1"},            // z = -1
    };
    std::string stl = "solid crack\n";
    for (const Tri& t : tris)
        stl += std::string("facet normal 0 0 0\nouter loop\nvertex ") + t.a + "\nvertex " + t.b + "\nvertex " + t.c +
               "\nendloop\nendfacet\n";
    stl += "endsolid crack\n";
    const fs::path mesh = file("crack.stl", stl);
    const fs::path pts = file("p.xyz", "0 -0.33333333333333331 0\n0 0 0\n3 0 0\n");
    const Result r = run("inside " + quote(mesh.string()) + " --points " + quote(pts.string()) + " --method ray");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = ndjsonLines(r.out);
    ASSERT_EQ(j.size(), 3u);
    EXPECT_EQ(j[0]["inside"], true) << r.out;
    EXPECT_EQ(j[0]["winding"], 1) << r.out;
    EXPECT_EQ(j[1]["inside"], true);
    EXPECT_EQ(j[2]["inside"], false);
    // The winding number agrees (it sums solid angles; a crack that thin changes it by ~1e-10).
    const Result w = run("inside " + quote(mesh.string()) + " --points " + quote(pts.string()));
    ASSERT_EQ(w.status, 0) << w.err;
    EXPECT_EQ(ndjsonLines(w.out)[0]["inside"], true);
}

}  // namespace
