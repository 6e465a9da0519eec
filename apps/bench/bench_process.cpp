// Whole-process command timing (see bench_process.hpp).
#include "apps/bench/bench_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>

extern char** environ;

namespace imgtool::bench {

// Runs argv with stdin, stdout and stderr on /dev/null; returns the wall time in seconds, or
// a negative value when the program could not be started or failed. posix_spawn (vfork
// semantics in glibc), not fork: this process has OpenImageIO and the reference libraries
// mapped, and copying its page tables would be timed as the child's start-up.
double run_once(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = -1;
    const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return -1;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) return -1;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
    return std::chrono::duration<double>(t1 - t0).count();
}

// 2 warm-ups, then `runs` timed runs; nullopt when the command fails.
std::optional<Measurement> time_command(const std::string& name,
                                        const std::vector<std::string>& argv, int runs) {
    for (int i = 0; i < 2; ++i) {
        if (run_once(argv) < 0) return std::nullopt;
    }
    std::vector<double> times;
    for (int i = 0; i < std::max(runs, 5); ++i) {
        const double t = run_once(argv);
        if (t < 0) return std::nullopt;
        times.push_back(t);
    }
    Measurement m;
    m.name = name;
    m.unit = "ms";
    m.timing.median_s = median(times);
    m.timing.min_s = *std::min_element(times.begin(), times.end());
    m.timing.max_s = *std::max_element(times.begin(), times.end());
    m.timing.runs = int(times.size());
    m.value = 1e3 * m.timing.median_s;
    return m;
}

bool program_on_path(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::string p = path ? path : "";
    std::size_t start = 0;
    while (start <= p.size()) {
        const std::size_t end = std::min(p.find(':', start), p.size());
        const std::string dir = p.substr(start, end - start);
        if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
        start = end + 1;
    }
    return false;
}

}  // namespace imgtool::bench
