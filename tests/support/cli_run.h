// Runs the built `blanch` binary for end-to-end tests: exit code and captured stderr.
#pragma once
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace blanch::testing {

struct CliResult {
    int code = -1;
    std::string err;
    double cpu_seconds = 0;  // user + system time of the command (robust on a loaded machine)
};

inline double children_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Runs `blanch <args>` (args are passed to the shell as written), stdout discarded.
inline CliResult run_blanch(const std::string& args) {
    namespace fs = std::filesystem;
    fs::path errf =
        fs::temp_directory_path() / ("blanch_cli_stderr_" + std::to_string(::getpid()) + ".txt");
    std::string cmd =
        std::string(BLANCH_BINARY) + " " + args + " 2>" + errf.string() + " >/dev/null";
    double cpu0 = children_cpu_seconds();
    int status = std::system(cmd.c_str());
    double cpu = children_cpu_seconds() - cpu0;
    std::ifstream f(errf);
    std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err, cpu};
}

/// Runs `blanch <args>` and returns its stdout (stderr discarded).
inline std::string run_blanch_stdout(const std::string& args) {
    namespace fs = std::filesystem;
    fs::path outf =
        fs::temp_directory_path() / ("blanch_cli_stdout_" + std::to_string(::getpid()) + ".txt");
    std::string cmd =
        std::string(BLANCH_BINARY) + " " + args + " >" + outf.string() + " 2>/dev/null";
    [[maybe_unused]] int status = std::system(cmd.c_str());
    std::ifstream f(outf);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace blanch::testing
