// `solidkit check` end to end: verdicts and exit status, --require, located
// examples, --fix on a broken cube and on a mesh that needs nothing, and bad
// usage.
#include <algorithm>
#include <random>
#include <sstream>
#include <vector>

#include "cli_fixture.h"

namespace {

struct Obj {
    std::vector<std::array<double, 3>> v;
    std::vector<std::array<int, 3>> f;  // 0-based
    std::string text() const {
        std::ostringstream s;
        for (const auto& p : v) s << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        for (const auto& t : f) s << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
        return s.str();
    }
};

// A unit cube, 8 corners, 12 outward triangles.
Obj cube() {
    Obj o;
    for (int i = 0; i < 8; ++i) o.v.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    o.f = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return o;
}

TEST_F(Cli, CheckPassesASolidCube) {
    const Result r = run("check " + quote(file("cube.obj", cube().text()).string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "check");
    EXPECT_TRUE(j["passed"].get<bool>());
    EXPECT_TRUE(j["solid"].get<bool>());
    EXPECT_EQ(j["required"], std::vector<std::string>{"solid"});
    for (const auto& [name, verdict] : j["verdicts"].items()) EXPECT_TRUE(verdict.get<bool>()) << name;
    EXPECT_EQ(j["components"]["count"], 1);
    EXPECT_EQ(j["components"]["examples"][0]["genus"], 0);
    EXPECT_EQ(j["components"]["examples"][0]["volume"], 1.0);
    EXPECT_EQ(j["checks"]["self_intersections"]["checked"], true);
}

TEST_F(Cli, CheckTakesThreadsInTheRangeEveryCommandTakes) {
    // --threads is one option for every command (cli/command.h): 0 to 1024.
    const std::string cube_path = quote(file("cube.obj", cube().text()).string());
    for (const char* bad : {"-1", "1025", "5000"}) {
        const Result r = run("check " + cube_path + " --threads " + bad);
        EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    }
    EXPECT_EQ(run("check " + cube_path + " --threads 1024").status, 0);
}

TEST_F(Cli, CheckLocatesAHoleAndFailsOnlyWhatIsRequired) {
    Obj o = cube();
    o.f.erase(o.f.begin());  // triangle (0, 2, 1): a hole at z = 0
    const fs::path in = file("open.obj", o.text());
    const Result r = run("check - --format obj", in.string());
    ASSERT_EQ(r.status, 1) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_FALSE(j["passed"].get<bool>());
    EXPECT_FALSE(j["verdicts"]["closed"].get<bool>());
    EXPECT_TRUE(j["verdicts"]["oriented"].get<bool>());
    const auto& b = j["checks"]["boundary_edges"];
    EXPECT_EQ(b["count"], 3);
    EXPECT_EQ(b["holes"], 1);
    EXPECT_EQ(b["examples"][0]["vertices"], (std::vector<int>{0, 1}));
    EXPECT_EQ(b["examples"][0]["positions"][1], (std::vector<double>{1, 0, 0}));
    EXPECT_EQ(run("check " + quote(in.string()) + " --require oriented,manifold").status, 0);
    EXPECT_EQ(run("check " + quote(in.string()) + " --require oriented,closed").status, 1);
    EXPECT_EQ(run("check " + quote(in.string()) + " --max-examples 1").json()["checks"]["boundary_edges"]["examples"].size(), 1u);
}

TEST_F(Cli, CheckFindsTheCorpusSelfIntersections) {
    const std::string rabbit = (fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / "rabbit.obj").string();
    ASSERT_TRUE(fs::exists(rabbit)) << rabbit << " is missing from the repository";
    const Result r = run("check " + quote(rabbit));
    ASSERT_EQ(r.status, 1) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_GT(j["checks"]["self_intersections"]["count"].get<int>(), 0);  // TetGen -d agrees (corpus.json)
    EXPECT_FALSE(j["verdicts"]["solid"].get<bool>());
    EXPECT_EQ(run("check " + quote(rabbit) + " --require closed,manifold,oriented,outward").status, 0);
    // Skipped, the pass reports null verdicts, and cannot be required.
    const Result fast = run("check " + quote(rabbit) + " --no-self-intersections --require closed");
    ASSERT_EQ(fast.status, 0) << fast.err;
    EXPECT_TRUE(fast.json()["verdicts"]["solid"].is_null());
    EXPECT_EQ(run("check " + quote(rabbit) + " --no-self-intersections").status, 2);
}

TEST_F(Cli, CheckFixRepairsAShuffledPartlyFlippedCube) {
    // Every triangle with its own three corners, in shuffled order, three of them flipped.
    const Obj c = cube();
    Obj soup;
    std::vector<int> order(c.f.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::mt19937 rng(3);
    std::shuffle(order.begin(), order.end(), rng);
    for (size_t k = 0; k < order.size(); ++k) {
        auto t = c.f[order[k]];
        if (k % 4 == 1) std::swap(t[1], t[2]);
        const int base = static_cast<int>(soup.v.size());
        for (int corner : t) soup.v.push_back(c.v[corner]);
        soup.f.push_back({base, base + 1, base + 2});
    }
    soup.f.push_back(soup.f[0]);                                   // a duplicate
    soup.v.push_back({0.5, 0, 0});
    soup.f.push_back({soup.f[0][0], soup.f[0][0], static_cast<int>(soup.v.size() - 1)});  // a degenerate
    const fs::path in = file("broken.obj", soup.text()), fixed = dir_ / "fixed.obj";
    const Result r = run("check " + quote(in.string()) + " --fix " + quote(fixed.string()));
    ASSERT_EQ(r.status, 1) << r.err;  // the input fails
    const nlohmann::json j = r.json();
    EXPECT_FALSE(j["verdicts"]["oriented"].get<bool>());
    const auto& fix = j["fix"];
    EXPECT_TRUE(fix["changed"].get<bool>());
    EXPECT_EQ(fix["triangles_flipped"], 3);
    EXPECT_EQ(fix["duplicates_dropped"], 1);
    EXPECT_EQ(fix["degenerate_dropped"], 1);
    EXPECT_TRUE(fix["verdicts"]["solid"].get<bool>());
    const Result again = run("check " + quote(fixed.string()));
    ASSERT_EQ(again.status, 0) << again.out;
    const nlohmann::json k = again.json();
    EXPECT_EQ(k["vertices"], 8);
    EXPECT_EQ(k["triangles"], 12);
    EXPECT_EQ(k["components"]["examples"][0]["volume"], 1.0);

    // Inside out as a whole: reversed.
    Obj inside_out = cube();
    for (auto& t : inside_out.f) std::swap(t[1], t[2]);
    const fs::path io = file("inside_out.obj", inside_out.text()), io_fixed = dir_ / "io_fixed.obj";
    const Result rio = run("check " + quote(io.string()) + " --fix " + quote(io_fixed.string()));
    ASSERT_EQ(rio.status, 1);
    EXPECT_EQ(rio.json()["fix"]["components_reversed"], 1);
    EXPECT_EQ(run("check " + quote(io_fixed.string())).status, 0);
}

TEST_F(Cli, CheckFixNeverChangesAPassingMesh) {
    const fs::path in = file("cube.obj", cube().text()), fixed = dir_ / "same.obj", converted = dir_ / "converted.obj";
    const Result r = run("check " + quote(in.string()) + " --fix " + quote(fixed.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_FALSE(r.json()["fix"]["changed"].get<bool>());
    ASSERT_EQ(run("convert " + quote(in.string()) + " -o " + quote(converted.string())).status, 0);
    EXPECT_EQ(slurp(fixed), slurp(converted));  // what was read, written back
    // spot.obj (UVs, normals, seams that the weld joins) too: attributes kept.
    const fs::path spot_fixed = dir_ / "spot_fixed.obj", spot_converted = dir_ / "spot_converted.obj";
    ASSERT_EQ(run("check " + quote(data("spot.obj")) + " --fix " + quote(spot_fixed.string())).status, 0);
    ASSERT_EQ(run("convert " + quote(data("spot.obj")) + " -o " + quote(spot_converted.string())).status, 0);
    EXPECT_EQ(slurp(spot_fixed), slurp(spot_converted));
}

TEST_F(Cli, CheckRefusesBadUsageAndWritesNothing) {
    const fs::path in = file("cube.obj", cube().text()), out = dir_ / "never.obj";
    Result r = run("check " + quote(in.string()) + " --require closed,bogus");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("bogus"), std::string::npos) << r.err;
    EXPECT_EQ(run("check " + quote(in.string()) + " --fix -").status, 2);
    r = run("check " + quote((dir_ / "missing.obj").string()) + " --fix " + quote(out.string()));
    EXPECT_EQ(r.status, 3);
    EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    // The same bytes on any thread count.
    EXPECT_EQ(run("check " + quote(data("spot.obj")) + " --threads 1").out, run("check " + quote(data("spot.obj")) + " --threads 3").out);
}

}  // namespace
