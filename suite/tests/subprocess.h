// Test helper: run the built `glint` (GLINT_CLI, from CMake's $<TARGET_FILE:glint>) as a child
// process and collect its exit status, stdout and stderr. No shell: arguments go to execve as they
// are, so paths with spaces or quotes need no escaping.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace glint::test {

struct ProcessResult {
    int exitCode = -1;  // the exit status; 128 + signal when killed by one
    std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Starts `argv` (argv[0] the program) without waiting, its stdout written to `outPath` and its
// stderr to `errPath` (appended after stdout when the two are the same file); `env` entries
// ("NAME=value") are added to (and override) this process's environment. Returns the child's pid,
// or -1 when posix_spawn fails.
inline pid_t spawnProcess(std::vector<std::string> argStore, const std::vector<std::string>& env,
                          const std::filesystem::path& outPath, const std::filesystem::path& errPath) {
    std::vector<char*> argv;
    for (std::string& a : argStore) argv.push_back(a.data());
    argv.push_back(nullptr);

    std::vector<std::string> envStore;
    for (char** e = environ; *e; ++e) {
        const std::string entry = *e;
        bool overridden = false;
        for (const std::string& x : env)
            overridden |= entry.compare(0, x.find('=') + 1, x, 0, x.find('=') + 1) == 0;
        if (!overridden) envStore.push_back(entry);
    }
    envStore.insert(envStore.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (std::string& e : envStore) envp.push_back(e.data());
    envp.push_back(nullptr);

    const int errFlags = O_WRONLY | O_CREAT | (errPath == outPath ? O_APPEND : O_TRUNC);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&actions, 2, errPath.c_str(), errFlags, 0600);
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    return spawned == 0 ? pid : -1;
}

// Runs `program` (GLINT_CLI unless told) with `args` and waits for it; `env` as for spawnProcess.
inline ProcessResult runGlint(const std::vector<std::string>& args,
                              const std::vector<std::string>& env = {}, const char* program = GLINT_CLI) {
    namespace fs = std::filesystem;
    static int serial = 0;
    const fs::path dir = fs::temp_directory_path() / ("glint-subprocess-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path outPath = dir / (std::to_string(++serial) + ".out");
    const fs::path errPath = dir / (std::to_string(serial) + ".err");

    std::vector<std::string> argStore{program};
    argStore.insert(argStore.end(), args.begin(), args.end());
    ProcessResult r;
    const pid_t pid = spawnProcess(argStore, env, outPath, errPath);
    if (pid < 0) {
        r.err = "posix_spawn failed for " + argStore[0];
        return r;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(outPath);
    r.err = slurp(errPath);
    fs::remove(outPath);
    fs::remove(errPath);
    return r;
}

}  // namespace glint::test
