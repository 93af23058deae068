// `solidkit decompose` end to end: a convex input is one hull that covers it,
// the output reads back with one part per hull, and open input is refused
// with --preprocess off (decompose_preprocess_cli_test.cpp: the rebuild).
#include <string>

#include "cli_fixture.h"

namespace {

TEST_F(Cli, DecomposeACubeIsOneHullThatCoversIt) {
    const fs::path out = dir_ / "hulls.obj";
    const Result r = run("decompose " + quote(data("cube.obj")) + " -o " + quote(out.string()) + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "decompose");
    EXPECT_EQ(j["hull_count"], 1);
    EXPECT_EQ(j["coverage"].get<double>(), 1.0);
    EXPECT_NEAR(j["hulls"][0]["volume"].get<double>(), 1.0, 1e-12);
    EXPECT_EQ(j["hulls"][0]["name"], "hull_000");
    EXPECT_EQ(j["hulls"][0]["corners"].size(), 8u);
    // What was written: a solid of the cube's volume, as massprops reads it.
    const Result m = run("massprops " + quote(out.string()));
    ASSERT_EQ(m.status, 0) << m.err;
    EXPECT_NEAR(m.json()["volume"].get<double>(), 1.0, 1e-12);
}

TEST_F(Cli, DecomposeRefusesAnOpenSurfaceWithoutPreprocessing) {
    file("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
    const Result r = run("decompose " + quote((dir_ / "open.obj").string()) + " --preprocess off -o " + quote((dir_ / "h.obj").string()));
    EXPECT_EQ(r.status, 4) << r.err;  // run() checks the error's form
    EXPECT_NE(r.err.find("boundary edges"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "h.obj"));
}

}  // namespace
