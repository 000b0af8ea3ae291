// Locating the data folder from the binary's own location; see data_dir.h.
#include "cli/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace blanch::cli {

namespace {

// A folder is a data folder if it holds the built-in job.
bool is_data_dir(const fs::path& d) {
    std::error_code ec;
    return fs::is_regular_file(d / "jobs" / "default.json", ec);
}

}  // namespace

std::string data_dir() {
    if (const char* env = std::getenv("BLANCH_DATA"); env && *env) {
        if (!is_data_dir(env))
            throw std::runtime_error(std::string("BLANCH_DATA=") + env +
                                     " is not a blanch data folder (no jobs/default.json in it)");
        return fs::path(env).lexically_normal().string();
    }
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        throw std::runtime_error("cannot find the blanch binary (/proc/self/exe): " + ec.message());
    const fs::path bin = exe.parent_path();
    const fs::path candidates[] = {bin / "share" / "blanch",
                                   bin.parent_path() / "share" / "blanch"};
    for (const fs::path& c : candidates)
        if (is_data_dir(c)) return c.lexically_normal().string();
    throw std::runtime_error("cannot find blanch's data: looked in " + candidates[0].string() +
                             " and " + candidates[1].string() +
                             "; reinstall (cmake --install), or set BLANCH_DATA to the folder");
}

std::string data_path(const std::string& relative) {
    return (fs::path(data_dir()) / relative).string();
}

}  // namespace blanch::cli
