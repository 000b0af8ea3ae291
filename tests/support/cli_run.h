// Runs the built `blanch` binary for end-to-end tests: exit code and captured output.
#pragma once
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/scratch_dir.h"
#include "support/test_paths.h"

namespace blanch::testing {

struct CliResult {
    int code = -1;
    std::string err;
    double cpu_seconds = 0;  // user + system time of the command (robust on a loaded machine)
    std::string out;         // stdout, when captured (run_blanch_in)
};

inline double children_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

/// Runs `blanch <args>` (args are passed to the shell as written), stdout discarded.
inline CliResult run_blanch(const std::string& args) {
    namespace fs = std::filesystem;
    fs::path errf = scratch_root() / "cli_stderr.txt";
    std::string cmd = blanch_binary() + " " + args + " 2>" + errf.string() + " >/dev/null";
    double cpu0 = children_cpu_seconds();
    int status = std::system(cmd.c_str());
    double cpu = children_cpu_seconds() - cpu0;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(errf), cpu, ""};
}

/// Runs `blanch <args>` and returns its stdout (stderr discarded).
inline std::string run_blanch_stdout(const std::string& args) {
    namespace fs = std::filesystem;
    fs::path outf = scratch_root() / "cli_stdout.txt";
    std::string cmd = blanch_binary() + " " + args + " >" + outf.string() + " 2>/dev/null";
    [[maybe_unused]] int status = std::system(cmd.c_str());
    return slurp(outf);
}

/// Runs `<binary> <args>` in the folder `cwd` (binary: the build's blanch unless given; a
/// shell word list, e.g. "env X=1 /path/blanch"), capturing stdout and stderr.
inline CliResult run_blanch_in(const std::filesystem::path& cwd, const std::string& args,
                               const std::string& binary = blanch_binary()) {
    namespace fs = std::filesystem;
    static std::atomic<int> counter{0};
    const std::string tag = std::to_string(counter++);
    fs::path errf = scratch_root() / ("cli_err_" + tag + ".txt");
    fs::path outf = scratch_root() / ("cli_out_" + tag + ".txt");
    std::string cmd = "cd '" + cwd.string() + "' && " + binary + " " + args + " 2>" +
                      errf.string() + " >" + outf.string();
    int status = std::system(cmd.c_str());
    CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(errf), 0, slurp(outf)};
    std::error_code ec;
    fs::remove(errf, ec);
    fs::remove(outf, ec);
    return r;
}

/// Starts `blanch <args>` (a shell word list; redirections allowed) without waiting: its pid.
inline pid_t start_blanch(const std::string& args) {
    const std::string cmd = "exec " + blanch_binary() + " " + args;
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

/// Waits until `path` exists (a sign that a started command is under way), at most
/// `timeout_s` seconds. Returns whether it exists.
inline bool wait_for_file(const std::filesystem::path& path, double timeout_s = 120) {
    for (int i = 0; i < int(timeout_s * 100) && !std::filesystem::exists(path); ++i) usleep(10000);
    return std::filesystem::exists(path);
}

/// Sends `sig` to a started command and waits for it: its exit code, or -1 if the signal
/// killed it (no handler ran).
inline int signal_and_wait(pid_t pid, int sig) {
    kill(pid, sig);
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace blanch::testing
