// Every fuzz seed (tests/fuzz/seeds/<target>/, reproducers included) and every
// file a bug report brought in (tests/regressions/) replayed through the
// solidkit binary, forever: each must be read (exit 0) or refused as invalid
// input (exit 3) with one error in the usual form, never a crash, a signal, a
// hang or an internal error. Like Manifold's test/models/.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <ostream>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

struct Replay {
    std::string name;  // for the test name
    fs::path path;
    std::string args;  // the command line, the file quoted in it
    int expected_exit = -1;  // tests/regressions: the table's exit code; seeds: -1 (0 or 3)
    std::string expected_phrase;  // tests/regressions: a phrase stderr must contain
};

// tests/regressions/README.md's table: | file | exit | stderr contains | why |.
struct Expectation {
    int exit = -1;
    std::string phrase;
};
std::map<std::string, Expectation> regressionTable(const fs::path& readme) {
    std::map<std::string, Expectation> table;
    std::ifstream in(readme);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| ", 0) != 0) continue;
        std::vector<std::string> cells;
        std::stringstream row(line.substr(1));
        for (std::string cell; std::getline(row, cell, '|');) {
            const size_t b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
            cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        }
        if (cells.size() < 3 || cells[1].empty() || !std::isdigit(static_cast<unsigned char>(cells[1][0]))) continue;
        table[cells[0]] = {std::stoi(cells[1]), cells[2]};
    }
    return table;
}

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The command that reads `path` through the reader its folder names: a mesh
// format (info --format F), or ray, point or pose records (raycast, inside,
// contact against the shipped cube, the record format from the extension,
// else text), or a batch manifest (batch --dry-run).
std::string commandFor(const std::string& folder, const fs::path& path) {
    const std::string file = shellQuote(path.string());
    const std::string cube = shellQuote((fs::path(SOLIDKIT_SOURCE_DIR) / "data" / "cube.obj").string());
    auto recordFormat = [&] {
        const std::string ext = path.extension().string();
        if (ext == ".f32" || ext == ".f64") return ext.substr(1);
        if (ext == ".ndjson" || ext == ".jsonl") return std::string("ndjson");
        return std::string("text");
    };
    if (folder.rfind("rays", 0) == 0) return "raycast " + cube + " --rays " + file + " --rays-format " + recordFormat() + " -q";
    if (folder.rfind("points", 0) == 0) return "inside " + cube + " --points " + file + " --points-format " + recordFormat();
    if (folder.rfind("poses", 0) == 0)
        return "contact " + cube + " " + cube + " --poses " + file + " --poses-format " + recordFormat();
    if (folder == "manifest")  // batch's manifest, read and printed, nothing run
        return "batch " + file + " --dry-run --manifest-format " + (path.extension() == ".csv" ? "csv" : "ndjson");
    return "info " + file + " --format " + folder;
}

std::vector<Replay> replays() {
    std::vector<Replay> all;
    auto name = [](const std::string& folder, const fs::path& p) {
        std::string n = folder + "_" + p.filename().string();
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    };
    const fs::path seeds = fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "fuzz" / "seeds";
    for (const auto& dir : fs::directory_iterator(seeds)) {
        if (!dir.is_directory()) continue;
        const std::string folder = dir.path().filename().string();
        for (const auto& f : fs::directory_iterator(dir.path()))
            if (f.is_regular_file()) all.push_back({name(folder, f.path()), f.path(), commandFor(folder, f.path()), -1, ""});
    }
    // tests/regressions/: meshes named by their format's extension.
    const fs::path regressions = fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "regressions";
    const std::map<std::string, Expectation> table = regressionTable(regressions / "README.md");
    for (const auto& f : fs::directory_iterator(regressions)) {
        if (!f.is_regular_file() || f.path().extension() == ".md") continue;
        const auto row = table.find(f.path().filename().string());
        // note: a file without a row gets exit -2, which no run gives: the test fails and says why.
        const Expectation e = row == table.end() ? Expectation{-2, ""} : row->second;
        all.push_back({name("regression", f.path()), f.path(), "info " + shellQuote(f.path().string()), e.exit, e.phrase});
    }
    std::sort(all.begin(), all.end(), [](const Replay& a, const Replay& b) { return a.name < b.name; });
    return all;
}

void PrintTo(const Replay& replay, std::ostream* os) { *os << replay.path.string(); }

class Replays : public Cli, public ::testing::WithParamInterface<Replay> {};

TEST_P(Replays, ReadOrRefusedNeverACrash) {
    const Replay& replay = GetParam();
    const Result r = run(replay.args);
    EXPECT_TRUE(r.status == 0 || r.status == 3)
        << replay.path << ": solidkit " << replay.args << " exits " << r.status << " (-1: a signal)\n" << r.err;
    if (replay.expected_exit != -1) {
        ASSERT_NE(replay.expected_exit, -2) << replay.path.filename() << " has no row in tests/regressions/README.md";
        EXPECT_EQ(r.status, replay.expected_exit) << replay.path << "\n" << r.err;
        EXPECT_NE(r.err.find(replay.expected_phrase), std::string::npos)
            << replay.path << ": stderr lacks '" << replay.expected_phrase << "':\n" << r.err;
    }
    if (r.status == 3) {
        EXPECT_NE(r.err.find(replay.path.filename().string()), std::string::npos) << "the error does not name the file: " << r.err;
    }
}

INSTANTIATE_TEST_SUITE_P(SeedsAndRegressions, Replays, ::testing::ValuesIn(replays()),
                         [](const ::testing::TestParamInfo<Replay>& p) { return p.param.name; });

}  // namespace
