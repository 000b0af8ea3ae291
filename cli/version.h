// blanch's version for --version: the project version (CMakeLists.txt) and the source tree's
// `git describe` captured when the binary was built (cmake/version.cmake).
#pragma once
#include <string>

namespace blanch::cli {

/// "blanch 0.1.0 (git 05020c9-dirty)".
std::string version_text();

}  // namespace blanch::cli
