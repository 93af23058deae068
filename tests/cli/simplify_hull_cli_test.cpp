// `solidkit simplify-hull` end to end: budgets and presets held, inner and
// outer reports, the written hull a closed solid, a hull within budget
// returned unchanged, and bad budgets refused.
#include <string>

#include "cli_fixture.h"

namespace {

TEST_F(Cli, SimplifyHullInnerAndOuterOnSpot) {
    const fs::path inner = dir_ / "inner.obj", outer = dir_ / "outer.obj";
    Result r = run("simplify-hull " + quote(data("spot.obj")) + " -o " + quote(inner.string()) + " --max-vertices 16 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "simplify-hull");
    EXPECT_EQ(j["mode"], "inner");
    EXPECT_EQ(j["vertices"], 16);
    EXPECT_EQ(j["vertex_sources"].size(), 16u);
    EXPECT_EQ(j["hausdorff"]["result_to_full"]["absolute"], 0.0);
    EXPECT_GT(j["hausdorff"]["full_to_result"]["relative"].get<double>(), 0.0);
    EXPECT_EQ(j["max_outside_distance"], j["hausdorff"]["full_to_result"]);
    EXPECT_LT(j["volume"].get<double>(), j["full_hull"]["volume"].get<double>());
    // The written hull is a solid, with the volume reported.
    Result c = run("check " + quote(inner.string()));
    ASSERT_EQ(c.status, 0) << c.out;
    EXPECT_NEAR(c.json()["components"]["examples"][0]["volume"].get<double>(), j["volume"].get<double>(), 1e-12);

    r = run("simplify-hull " + quote(data("spot.obj")) + " -o " + quote(outer.string()) + " --max-vertices 16 --mode outer --json");
    ASSERT_EQ(r.status, 0) << r.err;
    j = r.json();
    EXPECT_EQ(j["mode"], "outer");
    EXPECT_LE(j["vertices"].get<int>(), 16);
    EXPECT_EQ(j["max_outside_distance"]["absolute"], 0.0);
    EXPECT_EQ(j["hausdorff"]["full_to_result"]["absolute"], 0.0);
    EXPECT_GT(j["volume"].get<double>(), j["full_hull"]["volume"].get<double>());
    EXPECT_EQ(j["plane_sources"].size(), j["planes"].get<size_t>());
    EXPECT_EQ(run("check " + quote(outer.string()) + " --require closed,manifold,oriented,outward").status, 0);
}

// What outer mode writes is a solid that `check` accepts: no corners a
// rounding apart (fandisk's planes meet four at a point), no degenerate
// triangles. Binary STL (float32) as well as OBJ.
TEST_F(Cli, SimplifyHullOuterWritesASolid) {
    const std::string fandisk = (fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / "fandisk.off").string();
    ASSERT_TRUE(fs::exists(fandisk)) << fandisk << " is missing (the corpus is part of the repository)";
    for (const char* name : {"out.obj", "out.stl"}) {
        for (const char* n : {"32", "64"}) {
            const fs::path out = dir_ / name;
            const Result r = run("simplify-hull " + quote(fandisk) + " --mode outer --max-vertices " + n + " -o " + quote(out.string()));
            ASSERT_EQ(r.status, 0) << r.err;
            EXPECT_EQ(r.json()["max_outside_distance"]["absolute"], 0.0);
            const Result c = run("check " + quote(out.string()) + " --require solid,no_degenerate_triangles");
            EXPECT_EQ(c.status, 0) << name << " at " << n << " vertices: " << c.out;
            EXPECT_EQ(c.json()["checks"]["coincident_vertices"]["welded"], 0) << name << " at " << n;
        }
    }
    const fs::path spot = dir_ / "spot.obj";
    for (const char* n : {"8", "16", "32", "64"}) {
        ASSERT_EQ(run("simplify-hull " + quote(data("spot.obj")) + " --mode outer --max-vertices " + n + " -o " + quote(spot.string())).status, 0);
        EXPECT_EQ(run("check " + quote(spot.string()) + " --require solid,no_degenerate_triangles").status, 0) << n;
    }
}

TEST_F(Cli, SimplifyHullPresetsAndPlaneBudgets) {
    const fs::path out = dir_ / "h.obj";
    for (const char* mode : {"inner", "outer"}) {
        const Result r = run("simplify-hull " + quote(data("spot.obj")) + " -o " + quote(out.string()) + " --preset physx-gpu --mode " + mode);
        ASSERT_EQ(r.status, 0) << r.err;
        const nlohmann::json j = r.json();
        EXPECT_LE(j["vertices"].get<int>(), 64);
        EXPECT_LE(j["planes"].get<int>(), 64);
        EXPECT_LE(j["max_faces_per_vertex"].get<int>(), 32);
        EXPECT_EQ(j["budget"]["preset"], "physx-gpu");
    }
    // A plane budget alone goes through the dual: outer.
    const Result p = run("simplify-hull " + quote(data("spot.obj")) + " -o " + quote(out.string()) + " --max-planes 12");
    ASSERT_EQ(p.status, 0) << p.err;
    EXPECT_EQ(p.json()["mode"], "outer");
    EXPECT_LE(p.json()["planes"].get<int>(), 12);
}

TEST_F(Cli, SimplifyHullWithinBudgetIsUnchangedAndDeterministic) {
    const fs::path cloud = file("cube.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n0.5 0.5 0.5\n");
    const fs::path out = dir_ / "cube.obj";
    const Result r = run("simplify-hull " + quote(cloud.string()) + " -o " + quote(out.string()) + " --max-vertices 8 --polygons");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_TRUE(j["unchanged"].get<bool>());
    EXPECT_EQ(j["vertices"], 8);
    EXPECT_EQ(j["planes"], 6);
    EXPECT_EQ(j["volume"], 1.0);
    const std::string once = slurp(out);
    ASSERT_EQ(run("simplify-hull " + quote(cloud.string()) + " -o " + quote(out.string()) + " --max-vertices 8 --polygons").status, 0);
    EXPECT_EQ(slurp(out), once);
    const Result a = run("simplify-hull " + quote(data("spot.obj")) + " -o - --output-format off --max-vertices 20 --mode outer");
    const Result b = run("simplify-hull " + quote(data("spot.obj")) + " -o - --output-format off --max-vertices 20 --mode outer");
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_EQ(a.out, b.out);
    EXPECT_EQ(a.out.rfind("OFF", 0), 0u);
}

TEST_F(Cli, SimplifyHullRefusesBadBudgets) {
    const fs::path out = dir_ / "never.obj";
    const std::string in = quote(data("spot.obj"));
    EXPECT_EQ(run("simplify-hull " + in + " -o " + quote(out.string()) + " --max-vertices 3").status, 2);
    EXPECT_EQ(run("simplify-hull " + in + " -o " + quote(out.string()) + " --max-planes 2").status, 2);
    EXPECT_EQ(run("simplify-hull " + in + " -o " + quote(out.string()) + " --max-faces-per-vertex 2 --max-vertices 8").status, 2);
    const Result none = run("simplify-hull " + in + " -o " + quote(out.string()));
    EXPECT_EQ(none.status, 2);
    EXPECT_NE(none.err.find("no budget"), std::string::npos) << none.err;
    EXPECT_EQ(run("simplify-hull " + in + " --max-vertices 8").status, 2);  // no -o
    EXPECT_EQ(run("simplify-hull " + in + " -o " + quote(out.string()) + " --preset bullet").status, 2);
    EXPECT_FALSE(fs::exists(out));
    // Flat input: no hull at all.
    const fs::path flat = file("flat.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n");
    const Result f = run("simplify-hull " + quote(flat.string()) + " -o " + quote(out.string()) + " --max-vertices 8");
    EXPECT_EQ(f.status, 4);
    EXPECT_NE(f.err.find("flat.xyz"), std::string::npos) << f.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
