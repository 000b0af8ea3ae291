// End to end through the `blanch` binary: the default render writes EXR + PNG with AOVs,
// and each kind of bad input exits 2 with "blanch: error: <file>..." on stderr.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/image.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

namespace fs = std::filesystem;

namespace {

using blanch::testing::CliResult;
CliResult run(const std::string& args) {
    return blanch::testing::run_blanch(args);
}

fs::path scratch() {
    return blanch::testing::scratch_dir("cli_render");
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

std::string job_with(const std::string& extra, const std::string& scene = "") {
    std::string s = scene.empty() ? source_dir() + "/scenes/assets/hand/right.glb" : scene;
    return "{\"scene\": \"" + s + "\", \"render\": {\"width\": 16, \"height\": 16, \"spp\": 1}" +
           extra + "}";
}

}  // namespace

TEST(CliRender, DefaultJobWritesExrWithAovsAndPng) {
    fs::path out = scratch() / "default.exr";
    CliResult r = run("render -q --res 48x32 --spp 2 -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    blanch::Image img = blanch::read_image(out.string());
    EXPECT_EQ(img.width, 48);
    EXPECT_EQ(img.height, 32);
    std::vector<std::string> want = {"R", "G", "B", "A", "albedo.R", "N.X", "Z"};
    for (auto& w : want)
        EXPECT_NE(std::find(img.channel_names.begin(), img.channel_names.end(), w),
                  img.channel_names.end())
            << w;
    EXPECT_TRUE(fs::exists(scratch() / "default.png"));
    double sum = 0;
    for (float v : img.pixels) {
        ASSERT_TRUE(std::isfinite(v));
        sum += v;
    }
    EXPECT_GT(sum, 0);
}

TEST(CliRender, HelpExitsZero) {
    EXPECT_EQ(run("--help").code, 0);
    EXPECT_EQ(run("render --help").code, 0);
    EXPECT_EQ(run("bench --help").code, 0);
}

TEST(CliRender, BadInputExitsTwoNamingTheFile) {
    fs::path d = scratch();
    // Missing job file.
    CliResult r = run("render -q " + (d / "missing.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
    // Malformed JSON.
    write(d / "malformed.json", "{\"scene\": ");
    r = run("render -q " + (d / "malformed.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("malformed.json:1"), std::string::npos) << r.err;
    // Unknown key.
    write(d / "unknown.json", job_with(", \"colour\": 1"));
    r = run("render -q " + (d / "unknown.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
    // Negative spp on the command line and in the job.
    EXPECT_EQ(run("render -q --spp -3").code, 2);
    write(d / "negspp.json", "{\"scene\": \"x.glb\", \"render\": {\"spp\": -1}}");
    r = run("render -q " + (d / "negspp.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("negspp.json"), std::string::npos);
    // Zero resolution.
    EXPECT_EQ(run("render -q --res 0x10").code, 2);
    // Truncated .glb.
    std::ifstream in(source_dir() + "/scenes/assets/hand/right.glb", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(d / "cut.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    write(d / "cut.json", job_with("", (d / "cut.glb").string()));
    r = run("render -q " + (d / "cut.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("cut.glb"), std::string::npos) << r.err;
    // Missing texture.
    write(
        d / "tex.json",
        job_with(
            ", \"materials\": {\"default\": {\"type\": \"diffuse\", \"texture\": \"nope.png\"}}"));
    r = run("render -q " + (d / "tex.json").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("nope.png"), std::string::npos) << r.err;
}

TEST(CliRender, FailedRenderLeavesPreviousOutputIntact) {
    fs::path d = scratch();
    fs::path out = d / "keep.exr";
    ASSERT_EQ(run("render -q --res 8x8 --spp 1 -o " + out.string()).code, 0);
    auto before = fs::file_size(out);
    write(d / "broken.json", job_with(", \"materials\": {\"default\": {\"type\": \"velvet\"}}"));
    EXPECT_EQ(run("render -q -o " + out.string() + " " + (d / "broken.json").string()).code, 2);
    EXPECT_EQ(fs::file_size(out), before);
}
