// Job numbers at the edge: a number beyond double ("1e999"), beyond float, a camera whose
// vectors overflow, a rect light larger than float, a negative environment-map scale. Each is
// an InputError naming the file and line, exit 2 from the CLI within a second of CPU.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scenes/job.h"
#include "support/cli_run.h"
#include "support/cpu_budget.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

namespace {

// The InputError parse_job throws for `text`; checks file, line and words.
void expect_refused(const std::string& text, int line, const std::string& words) {
    try {
        parse_job(text, "bad.json", "");
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "bad.json");
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        return;
    }
    ADD_FAILURE() << "no InputError for: " << text;
}

std::string job_with(const std::string& key_and_value) {
    return "{\"scene\": \"a.glb\",\n" + key_and_value + "\n}";
}

}  // namespace

TEST(BadJob, NumberBeyondDoubleNamesTheLine) {
    expect_refused(job_with(R"("render": {"spp": 1e999})"), 2, "number out of range: 1e999");
    expect_refused(job_with(R"("camera": {"from": [0, 0, -1e999]})"), 2, "out of range");
}

TEST(BadJob, NumberBeyondFloatIsNotFinite) {
    expect_refused(job_with(R"("camera": {"from": [0, 1e300, 0]})"), 2, "finite");
}

TEST(BadJob, CameraWhoseLengthsWouldOverflowFloat) {
    // |at - from|^2 is 1e40, inf in float: once passed the degeneracy check, then aborted in
    // Embree.
    expect_refused(job_with(R"("camera": {"at": [0, 1e20, 0]})"), 2, "camera.at");
    expect_refused(job_with(R"("camera": {"up": [0, 0, 1]})"), 2, "parallel");
}

TEST(BadJob, RectLightSizeBeyondFloat) {
    expect_refused(job_with(R"("lights": [{"type": "rect", "size": [1e39, 1]}])"), 2, "finite");
    expect_refused(job_with(R"("lights": [{"type": "rect", "size": [1e7, 1]}])"), 2, "size");
}

TEST(BadJob, NegativeEnvironmentMapScale) {
    // The scale is checked before the map is read: the missing file is not what is reported.
    expect_refused(job_with(R"("environment": {"map": "sky.exr", "scale": [1, -1, 1]})"), 2,
                   "environment.scale: must be >= 0");
}

TEST(BadJob, RenderNumbersOutOfRange) {
    expect_refused(job_with(R"("render": {"spp": 0})"), 2, "spp");
    expect_refused(job_with(R"("render": {"seed": -1})"), 2, "seed");
    expect_refused(job_with(R"("camera": {"fov_deg": 180})"), 2, "fov_deg");
    expect_refused(job_with(R"("lights": [{"type": "sphere", "radiance": [1, -1, 1]}])"), 2,
                   "radiance");
}

TEST(BadJob, CliSaysFileAndLineInUnderASecond) {
    fs::path dir = blanch::testing::scratch_dir("bad_job");
    fs::path job = dir / "huge.json";
    std::ofstream(job) << "{\"scene\": \"a.glb\",\n  \"render\": {\"width\": 1e999}\n}\n";
    auto r = blanch::testing::run_blanch("info " + job.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err, "blanch: error: " + job.string() + ":2: number out of range: 1e999\n");
    EXPECT_LT(r.cpu_seconds, blanch::testing::refusal_cpu_budget());
}
