// `solidkit batch` end to end: every job of a manifest run and recorded once,
// each job's report the one its command prints alone, failures kept as the
// jobs' own, outputs' folders made, the summary's counts, --resume after
// results and after an interruption (SIGINT while a job waits on a FIFO),
// CSV manifests, and a manifest that cannot be read.
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_fixture.h"

extern char** environ;

namespace {

class Batch : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        fs::copy_file(data("cube.obj"), dir_ / "cube.obj");
        file("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    }
    std::string p(const std::string& name) const { return quote((dir_ / name).string()); }
    std::vector<nlohmann::json> results(const std::string& name = "results.ndjson") const {
        return ndjsonLines(slurp(dir_ / name));
    }
};

TEST_F(Batch, RunsEveryJobOnceAndKeepsEachReport) {
    // Paths relative to the manifest's folder; the hull's output folder is missing.
    file("jobs.ndjson",
         "{\"command\": \"info\", \"input\": \"cube.obj\", \"id\": \"first\"}\n"
         "# a comment, and a blank line\n\n"
         "{\"command\": \"hull\", \"input\": \"cube.obj\", \"output\": \"out/deep/cube.hull.obj\", \"args\": [\"--polygons\"]}\n"
         "{\"command\": \"check\", \"input\": \"open.obj\", \"args\": [\"--require\", \"closed\"]}\n"
         "{\"command\": \"massprops\", \"input\": \"missing.obj\"}\n");
    const Result r = run("batch " + p("jobs.ndjson") + " --jobs 2 -o " + p("results.ndjson"));
    EXPECT_EQ(r.status, 1) << r.err;  // a check did not hold, a file is missing
    EXPECT_EQ(r.err, "");             // no progress line: stderr is a file
    const std::vector<nlohmann::json> lines = results();
    ASSERT_EQ(lines.size(), 4u);
    std::map<int, nlohmann::json> by_line;
    for (const nlohmann::json& j : lines) by_line[j["job"].get<int>()] = j;
    ASSERT_EQ(by_line.size(), 4u);  // each job once
    ASSERT_TRUE(by_line.count(1) && by_line.count(4) && by_line.count(5) && by_line.count(6));
    EXPECT_EQ(by_line[1]["id"], "first");
    EXPECT_EQ(by_line[1]["exit_code"], 0);
    EXPECT_EQ(by_line[4]["exit_code"], 0);
    EXPECT_EQ(by_line[5]["exit_code"], 1);
    EXPECT_EQ(by_line[6]["exit_code"], 3);
    EXPECT_NE(by_line[6]["error"].get<std::string>().find("missing.obj"), std::string::npos) << by_line[6];
    EXPECT_TRUE(by_line[1]["error"].is_null());
    // The info job's report is what `solidkit info` prints alone, run where the manifest is.
    const Result alone = run("info " + p("cube.obj"));
    nlohmann::json expected = alone.json(), got = by_line[1]["report"];
    expected["input"].erase("path"), got["input"].erase("path");  // the same file, spelt from another folder
    EXPECT_EQ(got, expected);
    EXPECT_TRUE(fs::exists(dir_ / "out" / "deep" / "cube.hull.obj"));
    EXPECT_EQ(by_line[4]["report"]["faces"], 6);  // --polygons reached the job
    // The summary.
    const nlohmann::json s = r.json();
    EXPECT_EQ(s["solidkit"]["command"], "batch");
    EXPECT_EQ(s["jobs"], 4);
    EXPECT_EQ(s["ran"], 4);
    EXPECT_EQ(s["skipped"], 0);
    EXPECT_EQ(s["interrupted"], false);
    EXPECT_EQ(s["exit_codes"], (nlohmann::json{{"0", 2}, {"1", 1}, {"3", 1}}));
    EXPECT_EQ(s["failed"].size(), 2u);
    EXPECT_EQ(s["slowest"].size(), 4u);

    // --resume: nothing left to run (the failed read names no output: it is
    // done, and would fail again); with the hull's output gone, the hull runs again.
    Result again = run("batch " + p("jobs.ndjson") + " --jobs 2 --resume -o " + p("results.ndjson"));
    EXPECT_EQ(again.json()["skipped"], 4) << again.out;
    EXPECT_EQ(again.json()["ran"], 0);
    EXPECT_EQ(again.json()["exit_codes"], s["exit_codes"]);  // the kept jobs' codes
    EXPECT_EQ(again.status, 1);
    fs::remove(dir_ / "out" / "deep" / "cube.hull.obj");
    again = run("batch " + p("jobs.ndjson") + " --jobs 1 --resume -o " + p("results.ndjson"));
    EXPECT_EQ(again.json()["ran"], 1) << again.out;
    EXPECT_EQ(again.json()["skipped"], 3);
    EXPECT_EQ(results().size(), 5u);  // 4, then the hull again
    EXPECT_TRUE(fs::exists(dir_ / "out" / "deep" / "cube.hull.obj"));
    // Without --resume the results are replaced.
    ASSERT_EQ(run("batch " + p("jobs.ndjson") + " -o " + p("results.ndjson")).status, 1);
    EXPECT_EQ(results().size(), 4u);
}

TEST_F(Batch, ResultsOnStdoutEndWithTheSummary) {
    file("jobs.csv", "command,input,args\ninfo,cube.obj,\nhull,cube.obj,\"--tolerance 1e-9\"\nfrobnicate,cube.obj,\n");
    const Result r = run("batch " + p("jobs.csv") + " --jobs 1");
    EXPECT_EQ(r.status, 1) << r.err;
    const std::vector<nlohmann::json> lines = ndjsonLines(r.out);
    ASSERT_EQ(lines.size(), 4u) << r.out;
    EXPECT_EQ(lines[0]["job"], 2);  // one job at a time: in manifest order
    EXPECT_EQ(lines[1]["args"], (nlohmann::json{"--tolerance", "1e-9"}));
    EXPECT_EQ(lines[1]["exit_code"], 0);
    EXPECT_EQ(lines[2]["exit_code"], 2);  // the unknown command is the job's own failure
    EXPECT_NE(lines[2]["error"].get<std::string>().find("unknown command"), std::string::npos);
    ASSERT_TRUE(lines[3].contains("summary"));
    EXPECT_EQ(lines[3]["summary"]["ran"], 3);
}

// SIGINT while the second job waits on a FIFO that no one writes: the first
// job's result is kept, no job starts after it, the batch exits 130; --resume
// then runs the other two.
TEST_F(Batch, InterruptedBatchesKeepTheirResultsAndResume) {
    ASSERT_EQ(::mkfifo((dir_ / "waits.obj").c_str(), 0600), 0);
    file("jobs.ndjson",
         "{\"command\": \"info\", \"input\": \"cube.obj\"}\n"
         "{\"command\": \"info\", \"input\": \"waits.obj\"}\n"
         "{\"command\": \"info\", \"input\": \"open.obj\"}\n");
    // `exec`: the shell becomes the batch, so its pid is the batch's and its status ours to wait for.
    const std::string cmd = "exec " + quote(SOLIDKIT_BINARY) + " batch " + p("jobs.ndjson") + " --jobs 1 -o " +
                            p("results.ndjson") + " >" + p("summary.json") + " 2>" + p("stderr.txt") + " </dev/null";
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
    // The first result, then the signal (to the batch alone: it passes it on).
    for (int i = 0; i < 600 && results().size() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_EQ(results().size(), 1u);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the second job is waiting on its FIFO
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    int status = -1;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const nlohmann::json s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
    EXPECT_EQ(s["interrupted"], true);
    EXPECT_EQ(s["ran"], 1);
    EXPECT_EQ(s["not_run"], 2);
    EXPECT_NE(slurp(dir_ / "stderr.txt").find("interrupted"), std::string::npos);
    ASSERT_EQ(results().size(), 1u);
    EXPECT_EQ(results()[0]["job"], 1);
    // Resume with a file where the FIFO was.
    fs::remove(dir_ / "waits.obj");
    fs::copy_file(dir_ / "cube.obj", dir_ / "waits.obj");
    const Result r = run("batch " + p("jobs.ndjson") + " --jobs 1 --resume -o " + p("results.ndjson"));
    EXPECT_EQ(r.json()["ran"], 2) << r.out;
    EXPECT_EQ(r.json()["skipped"], 1);
    std::set<int> jobs;
    for (const nlohmann::json& j : results()) jobs.insert(j["job"].get<int>());
    EXPECT_EQ(jobs, (std::set<int>{1, 2, 3}));
    EXPECT_EQ(results().size(), 3u);
}

// --dry-run: each job's command line as the batch would run it, and no job run.
TEST_F(Batch, DryRunPrintsTheCommandLines) {
    file("jobs.ndjson", "{\"command\": \"simulate rigid\", \"input\": \"cube.obj\", \"output\": \"o/spin.glb\", "
                        "\"args\": [\"--omega\", \"1,0,0\", \"--steps\", 5]}\n");
    const Result r = run("batch " + p("jobs.ndjson") + " --dry-run");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<nlohmann::json> lines = ndjsonLines(r.out);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0]["job"], 1);
    EXPECT_EQ(lines[0]["argv"], (nlohmann::json{"simulate", "rigid", "cube.obj", "-o", "o/spin.glb", "--omega", "1,0,0", "--steps", "5"}));
    EXPECT_EQ(lines[0]["command"], "simulate rigid");
    EXPECT_EQ(lines[0]["inputs"], (nlohmann::json{"cube.obj"}));
    EXPECT_EQ(lines[0]["output"], "o/spin.glb");
    EXPECT_EQ(lines[0]["args"], (nlohmann::json{"--omega", "1,0,0", "--steps", "5"}));
    EXPECT_EQ(fs::path(lines[0]["folder"].get<std::string>()), fs::absolute(dir_));
    EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(Batch, ManifestsThatCannotBeReadStopBeforeAnyJob) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"{\"command\": \"info\", \"input\": \"cube.obj\"}\nnot json\n", "line 2"},
        {"{\"command\": \"info\", \"input\": \"cube.obj\", \"colour\": 1}\n", "unknown key"},
        {"{\"command\": \"batch\", \"input\": \"x.ndjson\"}\n", "cannot be a batch"},
        {"{\"input\": \"cube.obj\"}\n", "no command"},
        {"{\"command\": \"info\", \"args\": \"--x\"}\n", "not an array"},
        {"# only a comment\n", "no jobs"},
    };
    for (const auto& [text, fact] : cases) {
        file("bad.ndjson", text);
        const Result r = run("batch " + p("bad.ndjson") + " -o " + p("results.ndjson"));
        EXPECT_EQ(r.status, 3) << text << "\n" << r.err;
        EXPECT_NE(r.err.find(fact), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir_ / "results.ndjson")) << text;
    }
    file("bad.csv", "command,colour\ninfo,red\n");
    EXPECT_EQ(run("batch " + p("bad.csv")).status, 3);
    EXPECT_EQ(run("batch " + p("missing.ndjson")).status, 3);
    file("jobs.ndjson", "{\"command\": \"info\", \"input\": \"cube.obj\"}\n");
    EXPECT_EQ(run("batch " + p("jobs.ndjson") + " --resume").status, 2);  // --resume needs -o
    // The manifest is an input: the results may not replace it.
    EXPECT_EQ(run("batch " + p("jobs.ndjson") + " -o " + p("jobs.ndjson")).status, 2);
    EXPECT_EQ(slurp(dir_ / "jobs.ndjson"), "{\"command\": \"info\", \"input\": \"cube.obj\"}\n");
}

TEST_F(Batch, ThreadsFromTheEnvironmentAreChecked) {
    const std::string cmd = "SOLIDKIT_THREADS=many " + quote(SOLIDKIT_BINARY) + " info " + p("cube.obj") + " >/dev/null 2>" + p("err.txt");
    const int raw = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(raw), 2);
    EXPECT_NE(slurp(dir_ / "err.txt").find("SOLIDKIT_THREADS=many"), std::string::npos);
    const std::string ok = "SOLIDKIT_THREADS=1 " + quote(SOLIDKIT_BINARY) + " info " + p("cube.obj") + " >/dev/null";
    EXPECT_EQ(WEXITSTATUS(std::system(ok.c_str())), 0);
}

}  // namespace
