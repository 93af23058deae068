// `solidkit decompose --preprocess`: a closed input is decomposed as it is, an
// open, non-manifold or soup input is rebuilt (closed, not inflated beyond the
// distance it reports) and its hulls cover the rebuilt surface, `off` refuses
// such input with exit 4, and the output is the same bytes on 1 and 3 threads.
#include <cmath>
#include <string>

#include "cli_fixture.h"

namespace {

// The unit cube without its top face (z = 1): 10 triangles, 4 boundary edges.
const char* kOpenCube =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\n"          // bottom, facing -z
    "f 1 2 6\nf 1 6 5\n"          // y = 0
    "f 2 3 7\nf 2 7 6\n"          // x = 1
    "f 3 4 8\nf 3 8 7\n"          // y = 1
    "f 4 1 5\nf 4 5 8\n";         // x = 0

// The JSON report without its timings, which differ between runs.
nlohmann::json withoutSeconds(nlohmann::json j) {
    j.erase("seconds");
    j["preprocess"].erase("seconds");
    j["input"].erase("path");
    j["output"].erase("path");
    return j;
}

TEST_F(Cli, DecomposePreprocessLeavesAClosedCubeAlone) {
    const Result r = run("decompose " + quote(data("cube.obj")));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["preprocess"]["mode"], "auto");
    EXPECT_EQ(j["preprocess"]["rebuilt"], false);
    EXPECT_FALSE(j["preprocess"].contains("grid"));
    EXPECT_EQ(r.err.find("rebuilt"), std::string::npos) << r.err;
    EXPECT_NEAR(j["hulls"][0]["volume"].get<double>(), 1.0, 1e-12);  // the cube itself, not a grid's
}

TEST_F(Cli, DecomposePreprocessOnRebuildsEvenAClosedCube) {
    const Result r = run("decompose " + quote(data("cube.obj")) + " --preprocess on --concavity-abs 0.074");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["preprocess"]["rebuilt"], true);
    EXPECT_EQ(j["preprocess"]["reason"], "--preprocess on");
    EXPECT_NE(r.err.find("solidkit: warning: --preprocess on: rebuilt"), std::string::npos) << r.err;
}

TEST_F(Cli, DecomposePreprocessClosesAnOpenCubeWithoutGrowingIt) {
    const fs::path in = file("open.obj", kOpenCube), out = dir_ / "hulls.obj";
    // The cell is half the threshold: 0.037, off the cube's faces.
    const Result r = run("decompose " + quote(in.string()) + " --concavity-abs 0.074 -o " + quote(out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    const nlohmann::json& p = j["preprocess"];
    EXPECT_EQ(p["rebuilt"], true);
    EXPECT_EQ(p["reason"], "not a closed, consistently oriented surface (4 boundary edges, 0 non-manifold edges, 0 flipped triangles)");
    EXPECT_NE(r.err.find("solidkit: warning: not a closed, consistently oriented surface (4 boundary edges"), std::string::npos) << r.err;
    const double h = p["grid"]["cell"].get<double>();
    EXPECT_DOUBLE_EQ(h, 0.037);
    EXPECT_EQ(p["shell"], false);
    EXPECT_GT(p["triangles"].get<size_t>(), 0u);
    // The cube's volume within the grid's error: faces placed within h / 2^6,
    // the twelve edges chamfered by at most h² per unit length.
    EXPECT_NEAR(p["volume"].get<double>(), 1.0, 6 * h / 64 + 12 * h * h);
    // Distances: the input within a tetrahedron's diameter (√3 h) of the
    // rebuilt surface; the rebuilt one 0.5 from the input at the middle of the
    // hole it closes (the nearest wall), no farther; the same in the unit
    // (half the longest side, 0.5).
    const nlohmann::json& d = p["distances"];
    EXPECT_LE(d["input_to_rebuilt"].get<double>(), std::sqrt(3.0) * h);
    EXPECT_GT(d["rebuilt_to_input"].get<double>(), 0.45);
    EXPECT_LE(d["rebuilt_to_input"].get<double>(), 0.5 + std::sqrt(3.0) * h / 64);
    EXPECT_DOUBLE_EQ(d["rebuilt_to_input_concavity"].get<double>(), d["rebuilt_to_input"].get<double>() / 0.5);
    EXPECT_DOUBLE_EQ(j["unit"].get<double>(), 0.5);
    // The hulls cover the rebuilt surface, and (the cube being convex) one
    // hull is the rebuilt cube: no larger than the cube beyond the faces'
    // placement error, as massprops reads the file written.
    EXPECT_EQ(j["coverage"].get<double>(), 1.0);
    EXPECT_EQ(j["hull_count"], 1);
    const Result m = run("massprops " + quote(out.string()));
    ASSERT_EQ(m.status, 0) << m.err;
    const double v = m.json()["volume"].get<double>();
    EXPECT_LE(v, std::pow(1 + 2 * std::sqrt(3.0) * h / 64, 3) + 1e-6);  // and float32 corners pushed out past their rounding
    EXPECT_GE(v, 1 - 6 * h / 64 - 12 * h * h);
}

// data/crossing_cubes.obj: two closed, outward cubes, [0, 1]³ and
// [0.5, 1.5] × [0, 1]², as two bodies of one file. They cross, and as they
// are their shared half counts twice (signed volume 2). Rebuilt, the solid
// is their union, volume 1.5.
TEST_F(Cli, DecomposePreprocessRebuildsBodiesThatCross) {
    const fs::path in = data("crossing_cubes.obj");
    const Result plain = run("massprops " + quote(in.string()));
    ASSERT_EQ(plain.status, 0) << plain.err;
    EXPECT_NEAR(plain.json()["volume"].get<double>(), 2.0, 1e-12);  // the input is two closed cubes: 2 as it is
    const Result r = run("decompose " + quote(in.string()) + " --concavity-abs 0.074");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    const nlohmann::json& p = j["preprocess"];
    EXPECT_EQ(p["rebuilt"], true);
    EXPECT_EQ(p["reason"].get<std::string>().rfind("closed and consistently oriented, but its 2 bodies cross one another (", 0), 0u)
        << p["reason"];
    // The union's volume within the grid's error (cell 0.037: faces within
    // h / 2^6, edges chamfered by at most h² per unit length), far from 2.
    const double h = p["grid"]["cell"].get<double>();
    EXPECT_NEAR(p["volume"].get<double>(), 1.5, 7 * h / 64 + 14 * h * h);
    EXPECT_EQ(j["hull_count"], 1);  // the union is a box
    // --preprocess off takes the two bodies as given.
    const Result off = run("decompose " + quote(in.string()) + " --concavity-abs 0.074 --preprocess off");
    ASSERT_EQ(off.status, 0) << off.err;
    EXPECT_EQ(off.json()["preprocess"]["rebuilt"], false);
}

// The corpus's self_intersectA: one closed, oriented body folded through
// itself (TetGen -d says it self-intersects, tests/corpus/corpus.json). Its
// signed volume counts what it encloses twice twice, so it is rebuilt. (At
// --concavity 0.5 the grid is coarse and the run short; at the default it
// measured 10 hulls at 0.0466, against 17 at 0.098 as it was.)
TEST_F(Cli, DecomposePreprocessRebuildsABodyFoldedThroughItself) {
    const std::string in = (fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / "self_intersectA.obj").string();
    const Result r = run("decompose " + quote(in) + " --concavity 0.5");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    const nlohmann::json& p = j["preprocess"];
    EXPECT_EQ(p["rebuilt"], true);
    EXPECT_EQ(p["reason"].get<std::string>().rfind("closed and consistently oriented, but folded through itself (338 pairs", 0), 0u)
        << p["reason"];
}

TEST_F(Cli, DecomposePreprocessOffRefusesAnOpenCube) {
    const fs::path in = file("open.obj", kOpenCube);
    const Result r = run("decompose " + quote(in.string()) + " --preprocess off -o " + quote((dir_ / "h.obj").string()));
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_NE(r.err.find("not a closed, consistently oriented surface (4 boundary edges"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "h.obj"));
}

TEST_F(Cli, DecomposePreprocessRejectsAnUnknownMode) {
    const Result r = run("decompose " + quote(data("cube.obj")) + " --preprocess maybe");
    EXPECT_EQ(r.status, 2) << r.err;
}

// The corpus's open, non-manifold and soup meshes (solidkit check: 1353
// boundary edges; 18 non-manifold edges; 100 loose triangles, 300 boundary
// edges), at a coarse threshold so that the test stays short.
struct CorpusCase {
    const char* file;
    const char* fact;  // what --preprocess off names
    bool shell;
};

TEST_F(Cli, DecomposePreprocessRebuildsTheCorpusOpenMeshes) {
    for (const CorpusCase c : {CorpusCase{"elephant-with-holes.off", "1353 boundary edges", false},
                               CorpusCase{"openscad-nonmanifold-crash.obj", "18 non-manifold edges", false},
                               CorpusCase{"soup.stl", "300 boundary edges", true}}) {
        SCOPED_TRACE(c.file);
        const std::string in = quote(corpus(c.file));
        const Result r = run("decompose " + in + " --concavity 0.3 -o " + quote((dir_ / "h.glb").string()));
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json j = r.json();
        const nlohmann::json& p = j["preprocess"];
        EXPECT_EQ(p["rebuilt"], true);
        EXPECT_EQ(p["shell"], c.shell);
        EXPECT_NE(p["reason"].get<std::string>().find(c.fact), std::string::npos) << p["reason"];
        EXPECT_EQ(j["coverage"].get<double>(), 1.0);  // of the rebuilt surface
        EXPECT_GE(j["hull_count"].get<size_t>(), 1u);
        // The two distances are reported and finite; the unit's are the same over `unit`.
        const nlohmann::json& d = p["distances"];
        for (const char* k : {"input_to_rebuilt", "rebuilt_to_input"}) {
            EXPECT_TRUE(std::isfinite(d[k].get<double>())) << k;
            EXPECT_DOUBLE_EQ(d[std::string(k) + "_concavity"].get<double>(), d[k].get<double>() / j["unit"].get<double>());
        }
        if (c.shell) {
            // A shell of half-width two cells h: every crossing vertex within
            // 2h (and the bisection's error) of the triangles, every rebuilt
            // point within a tetrahedron's diameter (√3 h) of a vertex.
            const double h = p["grid"]["cell"].get<double>();
            EXPECT_LE(d["rebuilt_to_input"].get<double>(), 2 * h + h / 64 + std::sqrt(3.0) * h);
        }
        const Result off = run("decompose " + in + " --preprocess off");
        EXPECT_EQ(off.status, 4) << off.err;
        EXPECT_NE(off.err.find(std::string("not a closed, consistently oriented surface (")), std::string::npos) << off.err;
        EXPECT_NE(off.err.find(c.fact), std::string::npos) << off.err;
    }
}

TEST_F(Cli, DecomposePreprocessIsTheSameBytesOnOneAndThreeThreads) {
    const fs::path in = file("open.obj", kOpenCube);
    std::string bytes[2];
    nlohmann::json reports[2];
    for (int k = 0; k < 2; ++k) {
        const fs::path out = dir_ / ("h" + std::to_string(k) + ".obj");
        const Result r = run("decompose " + quote(in.string()) + " --concavity-abs 0.06 --threads " + (k == 0 ? "1" : "3") +
                             " -o " + quote(out.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        bytes[k] = slurp(out);
        reports[k] = withoutSeconds(r.json());
    }
    EXPECT_FALSE(bytes[0].empty());
    EXPECT_EQ(bytes[0], bytes[1]);
    EXPECT_EQ(reports[0], reports[1]);
}

}  // namespace
