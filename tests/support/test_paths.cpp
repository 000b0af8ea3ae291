// The configure-time paths of test_paths.h, from compile definitions that only this file gets
// (tests/CMakeLists.txt, blanch_test_paths).
#include "support/test_paths.h"

namespace blanch::testing {

std::string source_dir() {
    return BLANCH_SOURCE_DIR;
}
std::string build_dir() {
    return BLANCH_BUILD_DIR;
}
std::string blanch_binary() {
    return BLANCH_BINARY;
}
std::string cmake_command() {
    return BLANCH_CMAKE;
}
std::string project_version() {
    return BLANCH_PROJECT_VERSION;
}

}  // namespace blanch::testing
