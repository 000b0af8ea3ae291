// `blanch simulate -o LOG` writes the format LOG's extension names (.csv forces, .jsonl the
// whole record) and refuses any other extension before simulating; `blanch trace` reads a log
// by its content and names a log whose extension says the other format (a JSON Lines log once
// written as sim.csv failed on its first line as CSV). Run from an empty folder, as a user would.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/cli_run.h"
#include "support/scratch_dir.h"

namespace blanch {
namespace {

namespace fs = std::filesystem;
using testing::run_blanch_in;
using testing::slurp;

std::string first_lines(const fs::path& p, int n) {
    std::ifstream in(p);
    std::string line, out;
    for (int i = 0; i < n && std::getline(in, line); ++i) out += line + "\n";
    return out;
}

TEST(SimLogFormat, CsvExtensionWritesCsvThatTraceReads) {
    const fs::path dir = testing::scratch_dir("log_format_csv", true);
    auto r = run_blanch_in(dir, "simulate -q --duration 0.2 -o sim.csv");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string head = first_lines(dir / "sim.csv", 3);
    EXPECT_NE(head.find("\ntime_s,thumb,index,middle,ring,pinky\n0,"), std::string::npos) << head;
    EXPECT_EQ(slurp(dir / "sim.csv").find('{'), std::string::npos) << "JSON in the CSV";
    EXPECT_TRUE(fs::exists(dir / "sim.png"));
    // trace reads it as the CSV it is: 0.2 s at 30 fps is 7 frames.
    auto t = run_blanch_in(dir, "trace --log sim.csv -o frames --dry-run");
    ASSERT_EQ(t.code, 0) << t.err;
    EXPECT_NE(t.out.find("frame_0007"), std::string::npos) << t.out;
}

TEST(SimLogFormat, JsonLinesUnderACsvNameIsNamedAsAMismatch) {
    const fs::path dir = testing::scratch_dir("log_format_mismatch", true);
    auto r = run_blanch_in(dir, "simulate -q --duration 0.1 -o sim.jsonl");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir / "sim.jsonl").rfind("{\"object\"", 0), 0u);
    fs::copy_file(dir / "sim.jsonl", dir / "old.csv");
    auto t = run_blanch_in(dir, "trace --log old.csv -o frames --dry-run");
    EXPECT_EQ(t.code, 2) << t.err;
    EXPECT_NE(t.err.find("old.csv:1: the content is JSON Lines"), std::string::npos) << t.err;
    EXPECT_NE(t.err.find("rename the file to .jsonl"), std::string::npos) << t.err;
}

TEST(SimLogFormat, AnyOtherExtensionExitsTwoBeforeSimulating) {
    const fs::path dir = testing::scratch_dir("log_format_other", true);
    for (const char* name : {"sim.txt", "sim", "sim.log"}) {
        auto r = run_blanch_in(dir, std::string("simulate -q -o ") + name);
        EXPECT_EQ(r.code, 2) << name << ": " << r.err;
        EXPECT_NE(r.err.find(".jsonl"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(".csv"), std::string::npos) << r.err;
    }
    EXPECT_TRUE(fs::is_empty(dir)) << "nothing is written for a refused output";
}

}  // namespace
}  // namespace blanch
