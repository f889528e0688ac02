#include "granval/study/process.hpp"

#include "granval/core/atomic_file.hpp"
#include "granval/core/error.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <map>
#include <ostream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace granval::study {
namespace fs = std::filesystem;
namespace {

std::string joined(const std::vector<std::string>& argv) {
    std::string s;
    for (const std::string& a : argv)
        s += (s.empty() ? "" : " ") + a;
    return s;
}

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
    if (argv.empty()) throw Error("internal: empty command");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string log_path = log.string();
    if (!log.empty()) {
        posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                         O_WRONLY | O_CREAT | O_APPEND, 0644);
        posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    }
    std::vector<char*> args;
    for (const std::string& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw Error("cannot start '" + joined(argv) + "': " + std::strerror(rc));
    return pid;
}

int exit_code(int status) {
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return 255;
}

int wait_for(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw Error(std::string("waitpid failed: ") + std::strerror(errno));
    return exit_code(status);
}

int env_int(const char* name, int fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    return (end && *end == '\0') ? static_cast<int>(n) : fallback;
}

} // namespace

fs::path self_executable() {
    std::error_code ec;
    fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw Error("cannot find the running executable (/proc/self/exe): " + ec.message());
    return p;
}

int run_command(const std::vector<std::string>& argv, const fs::path& log) {
    return wait_for(spawn(argv, log));
}

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, unsigned max_parallel,
                                 std::ostream* progress) {
    if (max_parallel == 0) max_parallel = 1;
    std::vector<JobOutcome> out(jobs.size());
    std::vector<std::size_t> step(jobs.size(), 0);
    std::vector<std::size_t> pending;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        out[i].name = jobs[i].name;
        if (fs::exists(jobs[i].dir / kCompleteMarker)) {
            out[i].state = JobState::skipped;
            if (progress) *progress << "skip  " << jobs[i].name << " (complete before)\n" << std::flush;
            continue;
        }
        pending.push_back(i);
    }
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    auto start_step = [&](std::size_t i) {
        const Job& job = jobs[i];
        running[spawn(job.steps[step[i]], job.dir / "log.txt")] = i;
    };
    auto finish = [&](std::size_t i, bool ok, int code) {
        const Job& job = jobs[i];
        if (ok) {
            write_text_atomic(job.dir / kCompleteMarker, "complete\n");
            out[i].state = JobState::done;
            if (progress) *progress << "done  " << job.name << "\n" << std::flush;
        } else {
            out[i].state = JobState::failed;
            out[i].exit_code = code;
            out[i].failed_step = step[i];
            write_text_atomic(job.dir / kFailedMarker, "step " + std::to_string(step[i]) + " (" +
                                                           joined(job.steps[step[i]]) + ") exited with " +
                                                           std::to_string(code) + "\n");
            if (progress)
                *progress << "FAIL  " << job.name << ": step " << step[i] + 1 << " exited with " << code
                          << ", see " << (job.dir / "log.txt").string() << "\n"
                          << std::flush;
        }
    };
    while (next < pending.size() || !running.empty()) {
        while (next < pending.size() && running.size() < max_parallel) {
            const std::size_t i = pending[next++];
            ensure_writable_directory(jobs[i].dir);
            std::error_code ec;
            fs::remove(jobs[i].dir / kFailedMarker, ec);
            if (jobs[i].steps.empty()) {
                finish(i, true, 0);
                continue;
            }
            if (progress) *progress << "start " << jobs[i].name << "\n" << std::flush;
            start_step(i);
        }
        if (running.empty()) continue;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            throw Error(std::string("waitpid failed: ") + std::strerror(errno));
        }
        const auto it = running.find(pid);
        if (it == running.end()) continue; // not one of ours
        const std::size_t i = it->second;
        running.erase(it);
        const int code = exit_code(status);
        if (code != 0) {
            finish(i, false, code);
        } else if (++step[i] < jobs[i].steps.size()) {
            start_step(i);
        } else {
            --step[i];
            finish(i, true, 0);
        }
    }
    return out;
}

RankShare rank_share_from_env() {
    RankShare s;
    s.rank = env_int("OMPI_COMM_WORLD_RANK", env_int("PMI_RANK", 0));
    s.size = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", 1));
    if (s.size < 1) s.size = 1;
    if (s.rank < 0 || s.rank >= s.size)
        throw Error("MPI environment: rank " + std::to_string(s.rank) + " is outside [0, " +
                    std::to_string(s.size) + ")");
    return s;
}

std::vector<std::size_t> share_of(std::size_t n, RankShare s) {
    std::vector<std::size_t> idx;
    for (std::size_t i = static_cast<std::size_t>(s.rank); i < n; i += static_cast<std::size_t>(s.size))
        idx.push_back(i);
    return idx;
}

} // namespace granval::study
