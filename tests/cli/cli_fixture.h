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

namespace fs = std::filesystem;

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

