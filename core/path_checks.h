// Existence tests on user-given paths that never throw. std::filesystem's one-argument
// is_regular_file / exists throw filesystem_error for a name the OS refuses (too long, a
// component that is a file): a path from a user's file must give blanch's own error naming
// the file, not a library exception (found by fuzzing forces.csv image names).
#pragma once
#include <filesystem>
#include <system_error>

namespace blanch {

/// True if p names a regular file (following links); false for anything the OS refuses.
inline bool is_regular_file_path(const std::filesystem::path& p) noexcept {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec);
}

/// True if p names anything that exists; false for anything the OS refuses.
inline bool path_exists(const std::filesystem::path& p) noexcept {
    std::error_code ec;
    return std::filesystem::exists(p, ec);
}

}  // namespace blanch
