// Where the tests find the source tree, the build tree and the built `blanch`: absolute paths
// known only at configure time. They are compiled into test_paths.cpp alone, so that no other
// test translation unit's flags name a directory and clean clones elsewhere (CI's) hit ccache.
#pragma once
#include <string>

namespace blanch::testing {

std::string source_dir();       // the repository checkout (CMAKE_SOURCE_DIR)
std::string build_dir();        // the build tree (CMAKE_BINARY_DIR)
std::string blanch_binary();    // the built blanch executable
std::string cmake_command();    // the cmake that configured the build
std::string project_version();  // PROJECT_VERSION, e.g. "0.1.0"

}  // namespace blanch::testing
