#include "job_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "core/base/error.h"

extern char** environ;

namespace solidkit::cli {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void closeFd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

}  // namespace

std::string selfExecutable() {
    std::array<char, 4096> path{};
    const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size() - 1);
    if (n <= 0) throw Error(Errc::Internal, "/proc/self/exe: cannot find the solidkit executable to run the jobs; run batch on Linux with /proc mounted");
    return std::string(path.data(), static_cast<size_t>(n));
}

JobPool::JobPool(int slots) : slots_(std::max(1, slots)) {}

JobPool::~JobPool() {
    signalAll(SIGTERM);
    for (Child& c : children_) reap(c);
}

void JobPool::start(size_t id, const JobLaunch& launch) {
    // Everything the child needs is built before fork: after it, only
    // async-signal-safe calls (dup2, chdir, execve, _exit).
    const std::string exe = selfExecutable();
    std::vector<std::string> argv_text{exe};
    argv_text.insert(argv_text.end(), launch.args.begin(), launch.args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e) {
        const std::string_view entry(*e);
        const bool replaced = std::any_of(launch.env.begin(), launch.env.end(), [&](const std::string& add) {
            const size_t eq = add.find('=');
            return entry.substr(0, eq + 1) == std::string_view(add).substr(0, eq + 1);
        });
        if (!replaced) env_text.emplace_back(entry);
    }
    env_text.insert(env_text.end(), launch.env.begin(), launch.env.end());
    std::vector<char*> envp;
    for (std::string& e : env_text) envp.push_back(e.data());
    envp.push_back(nullptr);

    int out[2] = {-1, -1}, err[2] = {-1, -1};
    auto failStart = [&](const std::string& why) {
        for (int* fd : {&out[0], &out[1], &err[0], &err[1]}) closeFd(*fd);
        JobEnd end;
        end.id = id;
        end.exit_code = 70;
        end.err = "solidkit: error: batch: cannot start the job (" + why + "); free processes or memory, or lower --jobs\n";
        failed_starts_.push_back(std::move(end));
    };
    if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) return failStart(std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) return failStart(std::strerror(errno));
    if (pid == 0) {
        // The child: stdin from /dev/null (a job reads its files, never the
        // batch's stdin), stdout and stderr into the pipes.
        const int null = ::open("/dev/null", O_RDONLY);
        if (null >= 0) ::dup2(null, STDIN_FILENO);
        ::dup2(out[1], STDOUT_FILENO);
        ::dup2(err[1], STDERR_FILENO);
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        ::signal(SIGPIPE, SIG_DFL);
        if (!launch.folder.empty() && ::chdir(launch.folder.c_str()) != 0) {
            static const char message[] = "solidkit: error: batch: cannot enter the manifest's folder; check that it exists\n";
            [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, message, sizeof message - 1);
            ::_exit(70);
        }
        ::execve(exe.c_str(), argv.data(), envp.data());
        static const char message[] = "solidkit: error: batch: cannot run the solidkit executable; check that it is still installed\n";
        [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, message, sizeof message - 1);
        ::_exit(70);
    }
    closeFd(out[1]);
    closeFd(err[1]);
    Child c;
    c.id = id;
    c.pid = pid;
    c.out_fd = out[0];
    c.err_fd = err[0];
    c.start = std::chrono::steady_clock::now();
    children_.push_back(std::move(c));
}

JobEnd JobPool::reap(Child& c) {
    // Drain what is left, then wait for the exit.
    for (int* fd : {&c.out_fd, &c.err_fd}) {
        std::string& into = fd == &c.out_fd ? c.out : c.err;
        char buffer[65536];
        while (*fd >= 0) {
            const ssize_t n = ::read(*fd, buffer, sizeof buffer);
            if (n > 0) {
                into.append(buffer, static_cast<size_t>(n));
            } else if (n < 0 && errno == EINTR) {
                continue;
            } else {
                closeFd(*fd);
            }
        }
    }
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    JobEnd end;
    end.id = c.id;
    end.seconds = secondsSince(c.start);
    if (WIFEXITED(status)) end.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) end.signal = WTERMSIG(status);
    end.out = std::move(c.out);
    end.err = std::move(c.err);
    return end;
}

std::vector<JobEnd> JobPool::wait(std::chrono::milliseconds timeout) {
    std::vector<JobEnd> ended = std::move(failed_starts_);
    failed_starts_.clear();
    if (children_.empty()) return ended;
    std::vector<pollfd> fds;
    for (const Child& c : children_) {
        fds.push_back({c.out_fd, POLLIN, 0});
        fds.push_back({c.err_fd, POLLIN, 0});
    }
    const int ready = ::poll(fds.data(), fds.size(), ended.empty() ? static_cast<int>(timeout.count()) : 0);
    if (ready <= 0) return ended;  // the time is up, or a signal came
    for (size_t i = 0; i < children_.size(); ++i) {
        Child& c = children_[i];
        for (int k = 0; k < 2; ++k) {
            int& fd = k == 0 ? c.out_fd : c.err_fd;
            if (fd < 0 || !(fds[2 * i + k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            char buffer[65536];
            const ssize_t n = ::read(fd, buffer, sizeof buffer);
            if (n > 0)
                (k == 0 ? c.out : c.err).append(buffer, static_cast<size_t>(n));
            else if (!(n < 0 && errno == EINTR))
                closeFd(fd);
        }
    }
    // A child whose two pipes are closed has exited (or closed them on its way out).
    for (size_t i = 0; i < children_.size();) {
        if (children_[i].out_fd < 0 && children_[i].err_fd < 0) {
            ended.push_back(reap(children_[i]));
            children_.erase(children_.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
            ++i;
        }
    }
    return ended;
}

void JobPool::signalAll(int signal) {
    for (const Child& c : children_) ::kill(c.pid, signal);
}

}  // namespace solidkit::cli
