// solidkit_startup_bench: how long a process takes from spawn to exit, for
// bench/startup.sh.
//
//   solidkit_startup_bench N PROGRAM [ARG...]
//
// Starts PROGRAM N times one after another (posix_spawn, stdout and stderr to
// /dev/null, waitpid) and prints one JSON line: the median, 10th and 90th
// percentile wall time in milliseconds, and the exit status of the last run.
// A small C++ loop, so that the figure is the program's start-up and not an
// interpreter's; nothing is asserted.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_util.h"

extern char** environ;

int main(int argc, char** argv) {
    if (argc < 3 || std::atoi(argv[1]) < 1) {
        std::fprintf(stderr, "usage: solidkit_startup_bench N PROGRAM [ARG...]\n");
        return 2;
    }
    const int n = std::atoi(argv[1]);
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
    std::vector<double> ms;
    int status = 0;
    for (int i = 0; i < n; ++i) {
        const auto t0 = solidkit::bench::Clock::now();
        pid_t pid = 0;
        if (posix_spawn(&pid, argv[2], &quiet, nullptr, argv + 2, environ) != 0) {
            std::fprintf(stderr, "solidkit_startup_bench: cannot start %s\n", argv[2]);
            return 3;
        }
        waitpid(pid, &status, 0);
        ms.push_back(1e3 * solidkit::bench::seconds(t0, solidkit::bench::Clock::now()));
    }
    std::sort(ms.begin(), ms.end());
    auto at = [&](double q) { return ms[static_cast<size_t>(q * static_cast<double>(ms.size() - 1))]; };
    std::printf("{\"program\":\"%s\",\"runs\":%d,\"median_ms\":%.4f,\"p10_ms\":%.4f,\"p90_ms\":%.4f,\"exit\":%d}\n", argv[2], n,
                at(0.5), at(0.1), at(0.9), WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return 0;
}
