// Child processes for `solidkit batch`: each job is the solidkit executable
// run again with the job's arguments, so that a job's failure, crash or
// memory is its own and the batch goes on. The pool runs up to `slots`
// children at once and collects each one's stdout, stderr, exit status and
// time; the batch decides what to run and what to record.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace solidkit::cli {

struct JobLaunch {
    std::vector<std::string> args;  // after the executable's own name
    std::string folder;             // the child's working folder; empty: the batch's
    std::vector<std::string> env;   // NAME=VALUE added to the batch's environment
};

struct JobEnd {
    size_t id = 0;
    int exit_code = -1;  // the exit status, or -1 when a signal ended it (`signal`)
    int signal = 0;
    std::string out, err;
    double seconds = 0;
};

class JobPool {
public:
    explicit JobPool(int slots);
    ~JobPool();  // interrupts and reaps any child still running
    JobPool(const JobPool&) = delete;
    JobPool& operator=(const JobPool&) = delete;

    size_t running() const { return children_.size(); }
    // No child running and no end left to hand back (a start that failed is one).
    bool idle() const { return children_.empty() && failed_starts_.empty(); }
    bool full() const { return children_.size() >= static_cast<size_t>(slots_); }

    // Starts job `id`. A child that cannot be started (no process or pipe
    // left) ends at once with exit code 70 and the reason on its stderr.
    void start(size_t id, const JobLaunch& launch);
    // Waits up to `timeout` for output or an end, and returns the jobs that
    // ended (each once), in the order their ends were seen. A signal to the
    // batch (SIGINT) returns early, with what ended so far.
    std::vector<JobEnd> wait(std::chrono::milliseconds timeout);
    // Sends `signal` to every running child.
    void signalAll(int signal);

private:
    struct Child {
        size_t id = 0;
        pid_t pid = -1;
        int out_fd = -1, err_fd = -1;
        std::string out, err;
        std::chrono::steady_clock::time_point start;
    };
    static JobEnd reap(Child& c);
    int slots_;
    std::vector<Child> children_;
    std::vector<JobEnd> failed_starts_;
};

// The path of the running executable (/proc/self/exe), for the children.
std::string selfExecutable();

}  // namespace solidkit::cli
