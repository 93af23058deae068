// The contract every command inherits from the one output path (docs/command-line.md): no command replaces a file it read, whatever the spelling of
// the path; a report that cannot be written is exit 5; an unknown command is
// named. Each case runs every command that writes, so a new command that
// bypasses the shared path fails here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

const char* const kRays = "0.5 0.5 5 0 0 -1\n";
const char* const kPoints = "0.5 0.5 0.5\n";

class Contract : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        fs::copy_file(data("cube.obj"), dir_ / "m.obj");
        mesh_bytes_ = slurp(dir_ / "m.obj");
        file("r.txt", kRays);
        file("p.txt", kPoints);
    }

    // Every file of the folder but the fixture's own capture files.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) {
            const std::string n = e.path().filename().string();
            if (n != "stdout" && n != "stderr") names.push_back(n);
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    // Runs a command that would replace `victim` and checks that it is refused
    // with exit 2, the file is untouched and no temporary is left behind.
    void expectRefused(const std::string& args, const std::string& victim, const std::string& stdin_path = "") {
        const std::string before = slurp(dir_ / victim);
        const std::vector<std::string> listing = entries();
        const Result r = run(args, stdin_path);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("is an input of this command"), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(slurp(dir_ / victim), before) << args << " changed " << victim;
        EXPECT_EQ(entries(), listing) << args << " left a file behind";
    }

    std::string p(const std::string& name) const { return quote((dir_ / name).string()); }
    std::string mesh_bytes_;
};

// The commands that write a file, each told to write over `target`.
std::vector<std::string> writers(const std::string& mesh, const std::string& target) {
    return {
        "convert " + mesh + " -o " + target,
        "hull " + mesh + " -o " + target,
        "simplify-hull " + mesh + " --max-vertices 4 -o " + target,
        "check " + mesh + " --fix " + target,
        "crop " + mesh + " --plane 1,0,0,-0.5 -o " + target,
        "decompose " + mesh + " -o " + target,
        "contact " + mesh + " " + mesh + " -o " + target,
    };
}

TEST_F(Contract, NoCommandOverwritesItsMesh) {
    for (const std::string& args : writers(p("m.obj"), p("m.obj"))) expectRefused(args, "m.obj");
    // crop's second input, the convex it cuts with, is an input too.
    fs::copy_file(dir_ / "m.obj", dir_ / "c.obj");
    expectRefused("crop " + p("m.obj") + " --with " + p("c.obj") + " -o " + p("c.obj"), "c.obj");
    expectRefused("crop " + p("m.obj") + " --subtract " + p("c.obj") + " -o " + p("c.obj"), "c.obj");
    // simulate's animation is glTF: over its own input, a GLB.
    ASSERT_EQ(run("convert " + p("m.obj") + " -o " + p("m.glb")).status, 0);
    expectRefused("simulate rigid " + p("m.glb") + " --omega 1,0,0 --steps 2 -o " + p("m.glb"), "m.glb");
    expectRefused("simulate soft " + p("m.glb") + " --steps 2 -o " + p("m.glb"), "m.glb");
    // --pin-vertices' file is an input too.
    file("pins.glb", "0\n");
    expectRefused("simulate soft " + p("m.glb") + " --steps 2 --pin-vertices " + p("pins.glb") + " -o " + p("pins.glb"), "pins.glb");
}

TEST_F(Contract, NoCommandOverwritesItsRecords) {
    expectRefused("raycast " + p("m.obj") + " --rays " + p("r.txt") + " -o " + p("r.txt"), "r.txt");
    expectRefused("inside " + p("m.obj") + " --points " + p("p.txt") + " -o " + p("p.txt"), "p.txt");
    file("poses.txt", "2 0 0 0 0 0 1\n");
    expectRefused("contact " + p("m.obj") + " " + p("m.obj") + " --poses " + p("poses.txt") + " -o " + p("poses.txt"), "poses.txt");
    // The mesh itself as the results file, with the rays on stdin (an empty
    // stream: today's main renamed an empty result over the mesh).
    expectRefused("raycast " + p("m.obj") + " --rays - -o " + p("m.obj"), "m.obj");
    expectRefused("inside " + p("m.obj") + " --points - -o " + p("m.obj"), "m.obj", (dir_ / "p.txt").string());
}

// A glTF's external buffer is an input too.
TEST_F(Contract, GltfBuffersAreInputs) {
    for (const char* f : {"TestScene.gltf", "TestScene.bin"})
        fs::copy_file(fs::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / f, dir_ / f);
    expectRefused("convert " + p("TestScene.gltf") + " -o " + p("TestScene.bin") + " --output-format glb", "TestScene.bin");
}

// Stdin redirected from a file is that file: the output may not replace it.
TEST_F(Contract, StdinFromAFileIsAnInput) {
    expectRefused("hull - --format obj -o " + p("m.obj"), "m.obj", (dir_ / "m.obj").string());
    expectRefused("raycast " + p("m.obj") + " --rays - -o " + p("r.txt"), "r.txt", (dir_ / "r.txt").string());
}

// The same file through `..`, a symlink and a hard link.
TEST_F(Contract, OtherSpellingsOfTheInputAreRefused) {
    fs::create_directory(dir_ / "sub");
    fs::create_symlink(dir_ / "m.obj", dir_ / "link.obj");
    fs::create_hard_link(dir_ / "m.obj", dir_ / "hard.obj");
    const std::string dotdot = quote((dir_ / "sub" / ".." / "m.obj").string());
    for (const std::string& target : {dotdot, p("link.obj"), p("hard.obj")})
        for (const std::string& args : writers(p("m.obj"), target)) expectRefused(args, "m.obj");
    // And the other way round: the input named through the link, the output by its name.
    for (const std::string& args : writers(p("link.obj"), p("m.obj"))) expectRefused(args, "m.obj");
}

// The refusal is about files, not names: another file is written as usual.
TEST_F(Contract, AnotherFileIsWritten) {
    for (const std::string& args : writers(p("m.obj"), p("out.obj"))) {
        const Result r = run(args);
        EXPECT_TRUE(r.status == 0 || r.status == 1) << args << "\n" << r.err;
        EXPECT_TRUE(fs::exists(dir_ / "out.obj")) << args;
        fs::remove(dir_ / "out.obj");
    }
    EXPECT_EQ(slurp(dir_ / "m.obj"), mesh_bytes_);
}

// A report that could not be written is a failure (exit 5), for every command,
// never exit 0 or 1 with nothing delivered.
TEST_F(Contract, ReportOnAFullDeviceExitsFive) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
    const std::string m = p("m.obj");
    file("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_EQ(run("check " + p("open.obj") + " --require closed").status, 1);
    file("jobs.ndjson", "{\"command\": \"info\", \"input\": \"m.obj\"}\n");
    const std::vector<std::string> commands = {
        "info " + m,
        "massprops " + m,
        "hull " + m,
        "simplify-hull " + m + " --max-vertices 4 -o " + p("s.obj"),
        "convert " + m + " -o " + p("out.obj"),
        "check " + m,
        "check " + p("open.obj") + " --require closed",  // exit 1 when delivered
        "raycast " + m + " --rays " + p("r.txt") + " -q",
        "inside " + m + " --points " + p("p.txt"),
        "convert " + m + " -o - --output-format off",
        "hull " + m + " -o - --output-format obj",
        "crop " + m + " --plane 1,0,0,-0.5",
        "crop " + m + " --plane 1,0,0,-0.5 -o - --output-format obj",
        "decompose " + m,
        "score " + m + " " + m,
        "contact " + m + " " + m,
        "contact " + m + " --all-pairs",
        "simulate rigid " + m + " --omega 1,0,0 --steps 2",
        "simulate soft " + m + " --steps 2",
        "render " + m + " --size 40x30 -o " + p("picture.png"),
        "batch " + p("jobs.ndjson") + " -o " + p("results.ndjson"),
        "batch " + p("jobs.ndjson"),
        "--version",
        "hull --help",
    };
    for (const std::string& args : commands) {
        const Result r = run(args, "", "/dev/full");
        EXPECT_EQ(r.status, 5) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("<stdout>"), std::string::npos) << args << "\n" << r.err;
    }
}

// Outputs are durable: the data is flushed to disk (fsync) before the rename
// that publishes it, and the folder after it, so a crash right after exit 0
// cannot leave an empty file. Seen from outside through strace's log of the
// system calls, for a mesh writer and a record writer.
TEST_F(Contract, OutputsAreSyncedBeforeTheRename) {
    ASSERT_EQ(std::system("command -v strace >/dev/null 2>&1"), 0) << "strace is missing; scripts/setup installs it";
    if (std::system("strace -o /dev/null true >/dev/null 2>&1") != 0) GTEST_SKIP() << "ptrace is not permitted here";
    for (const std::string& args : {"hull " + p("m.obj") + " -o " + p("out.obj"),
                                    "raycast " + p("m.obj") + " --rays " + p("r.txt") + " -q -o " + p("hits.ndjson")}) {
        const fs::path log = dir_ / "strace.log";
        // note: LeakSanitizer cannot run under ptrace; the sanitizer build turns it off for this run only.
        const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 strace -f -qq -e trace=fsync,fdatasync,rename,renameat,renameat2 -o " + quote(log.string()) +
                                " " + quote(SOLIDKIT_BINARY) + " " + args + " >/dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << args;
        std::istringstream lines(slurp(log));
        std::vector<std::string> calls;  // "sync" or "rename", in order
        for (std::string line; std::getline(lines, line);) {
            if (line.find("fsync(") != std::string::npos || line.find("fdatasync(") != std::string::npos) calls.push_back("sync");
            else if (line.find("rename") != std::string::npos) calls.push_back("rename");
        }
        fs::remove(log);
        const auto rename = std::find(calls.begin(), calls.end(), "rename");
        ASSERT_NE(rename, calls.end()) << args << ": no rename in the trace";
        EXPECT_NE(std::find(calls.begin(), rename, "sync"), rename) << args << ": the data is not synced before the rename";
        EXPECT_NE(std::find(rename, calls.end(), "sync"), calls.end()) << args << ": the folder is not synced after it";
    }
}

// An unknown command is named, the real ones listed, exit 2 — also with --help,
// so that a script probing for a command can tell it is missing.
TEST_F(Contract, UnknownCommandIsNamed) {
    for (const std::string& args : {std::string("frobnicate ") + p("m.obj"), std::string("frobnicate --help"),
                                    std::string("frobnicate")}) {
        const Result r = run(args);
        EXPECT_EQ(r.status, 2) << args;
        EXPECT_TRUE(r.out.empty()) << args << " printed " << r.out;
        EXPECT_NE(r.err.find("frobnicate: unknown command"), std::string::npos) << r.err;
        for (const char* real : {"info", "convert", "hull", "simplify-hull", "massprops", "raycast", "inside", "check", "crop", "decompose", "score", "contact", "simulate", "render", "batch"})
            EXPECT_NE(r.err.find(real), std::string::npos) << "the list lacks " << real << ": " << r.err;
    }
    const Result none = run("");
    EXPECT_EQ(none.status, 2);
}

}  // namespace
