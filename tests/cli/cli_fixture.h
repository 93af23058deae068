// Test fixture for the solidkit binary: runs it through the shell with files in
// a fresh temporary folder, and captures status, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

// The path of a mesh of the repository's corpus (tests/corpus).
inline std::string corpus(const std::string& name) {
    return (fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / name).string();
}

// The box [lo, hi] as OBJ lines, outward, its vertices numbered from `first` (1-based).
inline std::string boxLines(const double lo[3], const double hi[3], int first = 1) {
    std::string s;
    for (int i = 0; i < 8; ++i)
        s += "v " + std::to_string((i & 1) ? hi[0] : lo[0]) + " " + std::to_string((i & 2) ? hi[1] : lo[1]) + " " +
             std::to_string((i & 4) ? hi[2] : lo[2]) + "\n";
    const int t[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& f : t)
        s += "f " + std::to_string(f[0] + first) + " " + std::to_string(f[1] + first) + " " + std::to_string(f[2] + first) + "\n";
    return s;
}

// The box [x0, x1] x [0, 1] x [0, 1] as OBJ, numbered from `first`, as object
// `name` when one is given.
inline std::string boxObj(double x0, double x1, int first = 1, const std::string& name = "") {
    const double lo[3] = {x0, 0, 0}, hi[3] = {x1, 1, 1};
    return (name.empty() ? "" : "o " + name + "\n") + boxLines(lo, hi, first);
}

// The JSON values of an NDJSON text, one a non-empty line.
inline std::vector<nlohmann::json> ndjsonLines(const std::string& text) {
    std::vector<nlohmann::json> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(nlohmann::json::parse(line));
    return out;
}

struct Result {
    int status = -1;
    std::string out, err;
    nlohmann::json json() const { return nlohmann::json::parse(out); }
};

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "solidkit-cli-XXXXXX").string();
        ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override { fs::remove_all(dir_); }

    static std::string quote(const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    }

    // Runs `solidkit ARGS` (ARGS already shell-quoted where needed).
    // With `stdout_path` (say /dev/full) the output goes there and Result::out is empty.
    Result run(const std::string& args, const std::string& stdin_path = "", const std::string& stdout_path = "") const {
        const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
        fs::remove(out);
        std::string cmd = quote(SOLIDKIT_BINARY) + " " + args + " >" + quote(stdout_path.empty() ? out.string() : stdout_path) +
                          " 2>" + quote(err.string());
        cmd += stdin_path.empty() ? " </dev/null" : " <" + quote(stdin_path);
        const int raw = std::system(cmd.c_str());
        Result r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.out = slurp(out);
        r.err = slurp(err);
        expectErrorForm(r, args);
        return r;
    }

    // Every failure any CLI test reaches prints exactly one error line in the
    // form of docs/conventions.md, "Errors and exit codes",
    // `solidkit: error: <subject>: <fact>; <fix>`, where the subject is a file,
    // an option or the command line.
    static void expectErrorForm(const Result& r, const std::string& args) {
        if (r.status == 0 || r.status == 1) return;
        static const std::regex form(R"(solidkit: error: [^ :][^:]*: [^;]+; .+)");
        std::istringstream lines(r.err);
        int errors = 0;
        for (std::string line; std::getline(lines, line);) {
            if (line.rfind("solidkit: error: ", 0) != 0) continue;
            ++errors;
            EXPECT_TRUE(std::regex_match(line, form)) << "solidkit " << args << "\n  prints: " << line;
        }
        EXPECT_EQ(errors, 1) << "solidkit " << args << " exits " << r.status << " with stderr:\n" << r.err;
    }

    static std::string slurp(const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    }
    fs::path file(const std::string& name, const std::string& bytes) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    static std::string data(const std::string& name) { return (fs::path(SOLIDKIT_SOURCE_DIR) / "data" / name).string(); }

    fs::path dir_;
};

