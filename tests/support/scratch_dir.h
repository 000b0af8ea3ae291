// Scratch folders for tests that write files: one root per test process,
// <temp>/blanch_test_<pid>/, so that two checkouts (or two ctest runs) testing at the same time
// never share a folder, and the root is removed when the process exits.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace blanch::testing {

/// This process's root scratch folder, created on first use and removed (with everything in
/// it) at normal process exit.
inline const std::filesystem::path& scratch_root() {
    struct Root {
        std::filesystem::path path;
        Root()
            : path(std::filesystem::temp_directory_path() /
                   ("blanch_test_" + std::to_string(::getpid()))) {
            std::filesystem::create_directories(path);
        }
        ~Root() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Root root;
    return root.path;
}

/// The folder `name` in this process's scratch root, created; emptied first if `fresh`.
inline std::filesystem::path scratch_dir(const std::string& name, bool fresh = false) {
    std::filesystem::path d = scratch_root() / name;
    if (fresh) std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace blanch::testing
