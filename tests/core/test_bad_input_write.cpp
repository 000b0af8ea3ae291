// A failed atomic write says why: the rename's error is kept (it once printed "cannot write:
// Success", the error code overwritten by the clean-up before it was printed).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;

TEST(BadWrite, FailedRenameReportsItsOwnError) {
    fs::path dir = blanch::testing::scratch_dir("bad_write");
    fs::create_directories(dir / "taken" / "child");  // a non-empty folder where the file goes
    try {
        blanch::write_text_file((dir / "taken").string(), "text");
        ADD_FAILURE() << "the write over a folder succeeded";
    } catch (const std::exception& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("cannot write: "), std::string::npos) << what;
        EXPECT_EQ(what.find("Success"), std::string::npos) << what;
        EXPECT_NE(what.find("directory"), std::string::npos) << what;  // "Is a directory"
    }
    for (const auto& e : fs::directory_iterator(dir))  // no temporary left behind
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}
