// Traces at the edge: a force beyond what a fingertip can press (1e300 N) and a span whose frame
// count overflowed an int (1e9 s at 30 fps read as "0 frames") are refused naming the file, the
// latter with the frame count and the --max-frames flag, before anything is rendered.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scenes/force_trace.h"
#include "scenes/trace_sampling.h"
#include "support/cli_run.h"
#include "support/cpu_budget.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
    fs::path d = blanch::testing::scratch_dir("bad_trace");
    std::ofstream(d / name) << text;
    return d / name;
}

}  // namespace

TEST(BadTrace, ForceOf1e300NewtonsIsRefused) {
    try {
        parse_trace("time_s,index\n0,1\n0.1,1e300\n", "f.csv", {});
        ADD_FAILURE() << "1e300 N accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(std::string(e.what()).find("more than the 10000 N"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(parse_trace("{\"t\": 0, \"forces\": {\"index\": 1e300}}\n", "f.jsonl", {}),
                 InputError);
}

TEST(BadTrace, HugeSpanIsRefusedWithTheFrameCount) {
    ForceTrace t = parse_trace("time_s,index\n0,1\n1e9,1\n", "span.csv", {});
    try {
        trace_frame_count(t, 30);
        ADD_FAILURE() << "1e9 s at 30 fps accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "span.csv");
        EXPECT_NE(std::string(e.what()).find("30000000001 frames at 30 fps"), std::string::npos)
            << e.what();
    }
    // Exactly at the limit is accepted, one more frame is not.
    ForceTrace ok = parse_trace("time_s,index\n0,1\n1,1\n", "ok.csv", {});
    EXPECT_EQ(trace_frame_count(ok, 30, 31), 31);
    EXPECT_THROW(trace_frame_count(ok, 30, 30), InputError);
}

TEST(BadTrace, CliDryRunRefusesTheSpanInUnderASecond) {
    fs::path log = write_file("span.csv", "time_s,index\n0,1\n1e9,1\n");
    auto r = blanch::testing::run_blanch("trace --dry-run --log " + log.string() + " -o " +
                                         (log.parent_path() / "out").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("blanch: error: " + log.string() + ": the trace spans 1e+09 s"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("--max-frames"), std::string::npos) << r.err;
    EXPECT_LT(r.cpu_seconds, blanch::testing::refusal_cpu_budget());
    // A user who means it raises the limit (and the dry run counts the frames).
    fs::path small = write_file("ten.csv", "time_s,index\n0,1\n1,1\n");
    r = blanch::testing::run_blanch("trace --dry-run --max-frames 20 --log " + small.string() +
                                    " -o " + (log.parent_path() / "out").string());
    EXPECT_EQ(r.code, 2) << r.err;
    r = blanch::testing::run_blanch("trace --dry-run --max-frames 31 --log " + small.string() +
                                    " -o " + (log.parent_path() / "out").string());
    EXPECT_EQ(r.code, 0) << r.err;
}
