// `solidkit hull` end to end: point files and meshes in, closed hull meshes and
// the JSON report out, degenerate input refused with exit 4, and the volume of a
// real mesh's hull against Qhull's.
#include <cmath>
#include <set>
#include <vector>

#include "cli_fixture.h"

namespace {

// A unit cube's corners, after points on its faces and edges, one inside and a
// repeated corner: the hull has the 8 corners (input lines 7..14) and 6 faces.
const char* kCubeWithExtras =
    "# cube corners come after face and edge points\n"
    "0.5 0.5 0\n0.5 0.5 1\n0 0.25 0.75\n0.5 0 0\n1 1 0.3\n0.5 0.5 0.5\n"
    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
    "1 1 1\n";

TEST_F(Cli, HullOfACubeCloudHasSixSquareFaces) {
    const fs::path out = dir_ / "hull.obj";
    const Result r = run("hull - --format xyz --polygons --json -o " + quote(out.string()), file("cube.xyz", kCubeWithExtras).string());
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "hull");
    EXPECT_EQ(j["points"], 15);
    EXPECT_EQ(j["vertices"], 8);
    EXPECT_EQ(j["faces"], 6);
    EXPECT_EQ(j["planes"], 6);
    EXPECT_EQ(j["triangles"], 12);
    EXPECT_EQ(j["volume"], 1.0);
    EXPECT_EQ(j["area"], 6.0);
    EXPECT_EQ(j["max_outside_distance"], 0.0);
    EXPECT_EQ(j["vertex_sources"], (std::vector<int>{6, 7, 8, 9, 10, 11, 12, 13}));
    ASSERT_EQ(j["face_planes"].size(), 6u);
    std::set<std::vector<double>> planes;
    for (const auto& p : j["face_planes"]) planes.insert(p.get<std::vector<double>>());
    const std::set<std::vector<double>> expected{{-1, 0, 0, 0}, {1, 0, 0, -1}, {0, -1, 0, 0},
                                                 {0, 1, 0, -1}, {0, 0, -1, 0}, {0, 0, 1, -1}};
    EXPECT_EQ(planes, expected);
    // The file: 8 vertices and 6 quads.
    const std::string obj = slurp(out);
    size_t v = 0, quads = 0;
    std::istringstream lines(obj);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("v ", 0) == 0) ++v;
        if (line.rfind("f ", 0) == 0) {
            std::istringstream f(line.substr(2));
            int k = 0;
            for (std::string idx; f >> idx;) ++k;
            quads += k == 4;
        }
    }
    EXPECT_EQ(v, 8u);
    EXPECT_EQ(quads, 6u);
}

// The default output is triangles: a closed, outward mesh by `info`'s judgement.
TEST_F(Cli, HullTrianglesAreAClosedOutwardMesh) {
    const fs::path out = dir_ / "hull.ply";
    const Result r = run("hull " + quote(data("spot.obj")) + " -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["faces"], j["triangles"]);
    EXPECT_LE(j["max_outside_distance"].get<double>(), j["tolerance"].get<double>());
    const Result info = run("info " + quote(out.string()));
    ASSERT_EQ(info.status, 0) << info.err;
    const nlohmann::json i = info.json();
    const std::string dump = i.dump();
    EXPECT_NE(dump.find("\"closed\":true"), std::string::npos) << dump;
    EXPECT_NE(dump.find("\"consistently_oriented\":true"), std::string::npos) << dump;
    const Result mass = run("massprops " + quote(out.string()));
    ASSERT_EQ(mass.status, 0) << mass.err;
    EXPECT_NEAR(mass.json()["volume"].get<double>(), j["volume"].get<double>(), 1e-12 * j["volume"].get<double>());
    EXPECT_EQ(mass.err.find("inside-out"), std::string::npos) << mass.err;  // outward already
}

// Qhull (qconvex FS) on the vertices of the same mesh: the same volume.
TEST_F(Cli, HullVolumeOfAMeshAgreesWithQhull) {
    ASSERT_EQ(std::system("command -v qconvex >/dev/null 2>&1"), 0) << "qconvex (qhull-bin) is missing; scripts/setup installs it";
    std::ifstream in(data("spot.obj"));
    std::ostringstream points;
    size_t n = 0;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("v ", 0) == 0) points << line.substr(2) << '\n', ++n;
    const fs::path qh = file("spot.qh", "3\n" + std::to_string(n) + "\n" + points.str());
    const std::string cmd = "qconvex FS < " + quote(qh.string()) + " > " + quote((dir_ / "qh.out").string());
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::istringstream qout(slurp(dir_ / "qh.out"));
    int zero, two;
    double area, volume;
    qout >> zero >> two >> area >> volume;
    const Result r = run("hull " + quote(data("spot.obj")));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.json()["output"], nullptr);
    EXPECT_NEAR(r.json()["volume"].get<double>(), volume, 1e-9 * volume);
    EXPECT_NEAR(r.json()["area"].get<double>(), area, 1e-9 * area);
}

TEST_F(Cli, HullOfDegenerateInputIsAGeometryError) {
    const std::pair<const char*, const char*> cases[] = {
        {"0 0 0\n1 0 0\n0 1 0\n", "at least four points"},
        {"1 2 3\n1 2 3\n1 2 3\n1 2 3\n1 2 3\n", "coincident"},
        {"0 0 0\n1 1 1\n2 2 2\n3 3 3\n", "collinear"},
        {"0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0\n", "coplanar"},
        {"0 0 0\n1 0 0\n0 1 0\n1 1 1e-12\n", "coplanar within"},
    };
    for (const auto& [points, fact] : cases) {
        const fs::path in = file("flat.xyz", points);
        const fs::path out = dir_ / "never.obj";
        const Result r = run("hull " + quote(in.string()) + " -o " + quote(out.string()));
        EXPECT_EQ(r.status, 4) << points;
        EXPECT_NE(r.err.find("solidkit: error: " + in.string() + ": "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(fact), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out)) << points;
        EXPECT_TRUE(r.out.empty());
    }
}

TEST_F(Cli, HullUsageAndInputErrors) {
    const fs::path cube = file("cube.xyz", kCubeWithExtras);
    const Result stl = run("hull " + quote(cube.string()) + " --polygons -o " + quote((dir_ / "h.stl").string()));
    EXPECT_EQ(stl.status, 2);
    EXPECT_NE(stl.err.find("triangles only"), std::string::npos) << stl.err;
    EXPECT_FALSE(fs::exists(dir_ / "h.stl"));
    EXPECT_EQ(run("hull " + quote(cube.string()) + " --polygons --triangles").status, 2);
    EXPECT_EQ(run("hull " + quote(cube.string()) + " -o - --json --output-format obj").status, 2);
    EXPECT_EQ(run("hull " + quote(cube.string()) + " -o -").status, 2);  // no format for stdout
    const fs::path bad = file("bad.xyz", "0 0 0\n1 0 0\n0 1\n0 0 1\n");
    const Result r = run("hull " + quote(bad.string()));
    EXPECT_EQ(r.status, 3);
    EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
}

// `-o -` puts the mesh on stdout and nothing else; the same input gives the same bytes.
TEST_F(Cli, HullToStdoutIsDeterministic) {
    const fs::path cube = file("cube.xyz", kCubeWithExtras);
    const Result a = run("hull " + quote(cube.string()) + " -o - --output-format off --polygons");
    const Result b = run("hull " + quote(cube.string()) + " -o - --output-format off --polygons");
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_EQ(a.out.rfind("OFF\n8 6 ", 0), 0u) << a.out;
    EXPECT_EQ(a.out, b.out);
    const Result j1 = run("hull " + quote(data("spot.obj")) + " --json");
    const Result j2 = run("hull " + quote(data("spot.obj")) + " --json");
    ASSERT_EQ(j1.status, 0) << j1.err;
    EXPECT_EQ(j1.out, j2.out);
}

}  // namespace
