#pragma once
// Helpers for tests that run the granval executable: a shell command with its exit code and output, and a
// reader of the CSV files it writes.
#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <signal.h>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace granval::test {

struct Result {
    int code;
    std::string output; ///< stdout and stderr together
};

/// Runs a shell command line (sh -c), stdout and stderr together.
inline Result run_shell(const std::string& cmd) {
    Result r{-1, ""};
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return r;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) r.output.append(buf, n);
    const int status = pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

inline Result run(const std::string& args) {
    return run_shell(std::string(GRANVAL_EXE) + " " + args + " 2>&1");
}

/// granval under a file-size limit of `kib` KiB (ulimit -f): its writes past the limit fail as on a full
/// disk.
inline Result run_with_file_limit(const std::string& args, int kib) {
    return run_shell("ulimit -f " + std::to_string(kib) + "; exec " + std::string(GRANVAL_EXE) + " " + args +
                     " 2>&1");
}

/// Starts granval with `args` (split at spaces, output discarded), waits until `ready` exists and then
/// `delay_s` more, sends `sig` (SIGINT unless given) and returns the exit code (128 + signal when killed by
/// one).
inline int run_and_interrupt(const std::string& args, const std::filesystem::path& ready, double delay_s,
                             int sig = SIGINT) {
    std::vector<std::string> words{GRANVAL_EXE};
    std::stringstream ss(args);
    for (std::string w; ss >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    if (posix_spawn(&pid, GRANVAL_EXE, &actions, nullptr, argv.data(), environ) != 0) return -1;
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    for (int i = 0; i < 6000 && !std::filesystem::exists(ready); ++i) {
        if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
    kill(pid, sig);
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string source(const std::string& rel) { return std::string(GRANVAL_SOURCE_DIR) + "/" + rel; }

/// A new, empty folder of its own (mkdtemp), so two test runs on one machine never share one.
inline std::filesystem::path fresh_dir(const std::string& name) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("granval_regression_" + name + "_XXXXXX")).string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    return pattern;
}

/// Columns of a CSV file with a header line ('#' lines skipped), by name.
inline std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::map<std::string, std::vector<double>> cols;
    std::vector<std::string> names;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream ss(line);
        std::string cell;
        if (names.empty()) {
            while (std::getline(ss, cell, ',')) names.push_back(cell);
            continue;
        }
        for (std::size_t c = 0; std::getline(ss, cell, ','); ++c)
            if (c < names.size()) cols[names[c]].push_back(std::stod(cell));
    }
    return cols;
}

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace granval::test
