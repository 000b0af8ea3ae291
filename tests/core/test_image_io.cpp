// Image I/O: round trips through EXR and PNG, sRGB decoding, EXRs without the time of writing,
// and atomic replacement.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "core/atomic_file.h"
#include "core/color.h"
#include "core/error.h"
#include "core/image.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

static fs::path scratch(const std::string& name) {
    return blanch::testing::scratch_dir("image_io") / name;
}

TEST(ImageIO, ExrRoundTripIsExactWithNamedChannels) {
    Image img(5, 3, 4);
    img.channel_names = {"R", "G", "B", "depth.Z"};
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = 0.125f * float(i) - 3.0f;
    std::string p = scratch("rt.exr").string();
    write_exr(p, img);
    Image back = read_image(p);
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    ASSERT_EQ(back.channels, 4);
    EXPECT_EQ(back.channel_names[3], "depth.Z");
    for (size_t i = 0; i < img.pixels.size(); ++i) EXPECT_EQ(back.pixels[i], img.pixels[i]);
}

// OIIO writes the time of writing as capDate unless told otherwise; without it one image
// gives one file, byte for byte (frames from a farm are the local run's files).
TEST(ImageIO, ExrHeaderHasNoTimeOfWritingSoTheSameImageGivesTheSameBytes) {
    Image img(4, 2, 3);
    img.channel_names = {"R", "G", "B"};
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(i);
    auto bytes = [](const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
    };
    write_exr(scratch("a.exr").string(), img);
    const std::string a = bytes(scratch("a.exr"));
    EXPECT_FALSE(std::regex_search(a, std::regex(R"(\d{4}:\d\d:\d\d \d\d:\d\d:\d\d)")));
    write_exr(scratch("b.exr").string(), img);
    EXPECT_EQ(a, bytes(scratch("b.exr")));
}

TEST(ImageIO, PngIsSrgbEncodedAndDecodedBack) {
    Image img(4, 1, 3);
    const float values[4] = {0.0f, 0.05f, 0.2f, 0.9f};
    for (int x = 0; x < 4; ++x) img.set_rgb(x, 0, Rgb(values[x]));
    std::string p = scratch("rt.png").string();
    write_png(p, img);
    Image raw = read_image(p, /*to_linear=*/false);
    EXPECT_NEAR(raw.at(2, 0, 0), linear_to_srgb(0.2f), 1.0f / 255);
    Image lin = read_image(p);
    for (int x = 0; x < 4; ++x) EXPECT_NEAR(lin.at(x, 0, 1), values[x], 0.004f);
}

TEST(ImageIO, MissingAndCorruptFilesAreInputErrorsNamingTheFile) {
    std::string missing = scratch("nope.exr").string();
    try {
        read_image(missing);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), missing);
    }
    std::string bad = scratch("bad.png").string();
    write_text_file(bad, "not a png at all");
    EXPECT_THROW(read_image(bad), InputError);
}

TEST(ImageIO, FailedWriteLeavesThePreviousFileIntact) {
    std::string p = scratch("keep.txt").string();
    write_text_file(p, "good");
    EXPECT_THROW(write_atomically(p, [](const std::string&) { throw std::runtime_error("boom"); }),
                 std::runtime_error);
    EXPECT_EQ(read_text_file(p), "good");
    for (auto& e : fs::directory_iterator(fs::path(p).parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".keep.tmp"), std::string::npos);
}
