// Runs the built `blanch` binary for end-to-end tests: exit code and captured stderr.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace blanch::testing {

struct CliResult {
    int code = -1;
    std::string err;
};

/// Runs `blanch <args>` (args are passed to the shell as written), stdout discarded.
inline CliResult run_blanch(const std::string& args) {
    namespace fs = std::filesystem;
    fs::path errf =
        fs::temp_directory_path() / ("blanch_cli_stderr_" + std::to_string(::getpid()) + ".txt");
    std::string cmd =
        std::string(BLANCH_BINARY) + " " + args + " 2>" + errf.string() + " >/dev/null";
    int status = std::system(cmd.c_str());
    std::ifstream f(errf);
    std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

}  // namespace blanch::testing
