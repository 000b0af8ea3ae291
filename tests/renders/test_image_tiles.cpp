// Tiles of one image (renders/image_tiles.h): the tiles of K/N cover the image once in whole
// rows; tiles written with their window and merged in any order give back the image bit for
// bit, every layer; merge refuses a missing, overlapping or foreign tile, naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <random>

#include "analytic_scenes.h"
#include "core/environment_light.h"
#include "core/error.h"
#include "core/film_denoise.h"
#include "core/image.h"
#include "core/rect_light.h"
#include "renders/image_tiles.h"
#include "renders/render_image.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

namespace {

Image random_film(int w, int h) {
    Image img(w, h, 5);
    img.channel_names = {"R", "G", "B", "A", "samples"};
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-2.0f, 5.0f);
    for (float& v : img.pixels) v = u(rng);
    return img;
}

Image crop(const Image& img, const PixelRect& r) {
    Image part(r.width(), r.height(), img.channels);
    part.channel_names = img.channel_names;
    for (int y = 0; y < r.height(); ++y)
        for (int x = 0; x < r.width(); ++x)
            for (int c = 0; c < img.channels; ++c) part.at(x, y, c) = img.at(r.x0 + x, r.y0 + y, c);
    return part;
}

std::string message_of(const std::vector<std::string>& paths) {
    try {
        merge_tiles(paths);
    } catch (const InputError& e) {
        return e.message();
    }
    return "";
}

}  // namespace

TEST(ImageTiles, TilesCoverTheImageOnceInWholeRows) {
    for (int n : {1, 2, 3, 4, 7, 17})
        for (int h : {17, 18, 100}) {
            int next = 0, smallest = h, largest = 0;
            for (int k = 1; k <= n; ++k) {
                PixelRect r = tile_rect(k, n, 33, h);
                EXPECT_EQ(r.x0, 0);
                EXPECT_EQ(r.x1, 33);
                EXPECT_EQ(r.y0, next);
                next = r.y1;
                smallest = std::min(smallest, r.height());
                largest = std::max(largest, r.height());
            }
            EXPECT_EQ(next, h);
            EXPECT_LE(largest - smallest, 1);
            EXPECT_GE(smallest, 1);
        }
    EXPECT_TRUE(parse_tile("2/4", 64, 48) == tile_rect(2, 4, 64, 48));
    EXPECT_TRUE(parse_crop("1,2,30,40", 64, 48) == (PixelRect{1, 2, 30, 40}));
    for (const char* bad : {"0/4", "5/4", "2", "2/4x", "1/49"})
        EXPECT_THROW(parse_tile(bad, 64, 48), UsageError) << bad;
    for (const char* bad : {"0,0,65,48", "5,5,5,9", "-1,0,4,4", "1,2,3", "0,0,4,4,"})
        EXPECT_THROW(parse_crop(bad, 64, 48), UsageError) << bad;
}

TEST(ImageTiles, MergedInAnyOrderTheTilesAreTheImageBitForBit) {
    const fs::path dir = blanch::testing::scratch_dir("image_tiles", true);
    const Image film = random_film(37, 23);
    std::vector<std::string> paths;
    for (int k = 1; k <= 4; ++k) {
        PixelRect r = tile_rect(k, 4, film.width, film.height);
        paths.push_back((dir / ("tile_" + std::to_string(k) + ".exr")).string());
        write_tile(paths.back(), crop(film, r), r, film.width, film.height);
        ImageWindow w = read_image_window(paths.back());
        EXPECT_EQ(w.y, r.y0);
        EXPECT_EQ(w.full_width, 37);
        EXPECT_EQ(w.full_height, 23);
    }
    // A crop tile too: the left and right halves of tile 4.
    const PixelRect t4 = tile_rect(4, 4, film.width, film.height);
    const PixelRect left{0, t4.y0, 20, t4.y1}, right{20, t4.y0, 37, t4.y1};
    paths.pop_back();
    for (const PixelRect& r : {right, left}) {
        paths.push_back((dir / ("crop_" + std::to_string(r.x0) + ".exr")).string());
        write_tile(paths.back(), crop(film, r), r, film.width, film.height);
    }
    std::reverse(paths.begin(), paths.end());
    Image merged = merge_tiles(paths);
    EXPECT_EQ(merged.width, film.width);
    EXPECT_EQ(merged.height, film.height);
    EXPECT_EQ(merged.channel_names, film.channel_names);
    EXPECT_EQ(merged.pixels, film.pixels);

    // Refused: a tile left out, one given twice, a tile of another image.
    std::vector<std::string> missing(paths.begin() + 1, paths.end());
    EXPECT_NE(message_of(missing).find("uncovered"), std::string::npos) << message_of(missing);
    std::vector<std::string> twice = paths;
    twice.push_back(paths[2]);
    EXPECT_NE(message_of(twice).find("overlaps"), std::string::npos) << message_of(twice);
    const Image other = random_film(40, 23);
    const std::string foreign = (dir / "foreign.exr").string();
    write_tile(foreign, crop(other, tile_rect(1, 4, 40, 23)), tile_rect(1, 4, 40, 23), 40, 23);
    std::vector<std::string> mixed = paths;
    mixed.back() = foreign;
    EXPECT_NE(message_of(mixed).find("foreign.exr"), std::string::npos) << message_of(mixed);
}

namespace {

Scene sphere_scene(int w, int h) {
    CameraParams cam;
    cam.from = Vec3(0.3f, 0.5f, 3);
    cam.fov_deg = 40;
    return blanch::testing::make_scene(
        blanch::testing::icosphere({0, 0, 0}, 1, 3), Rgb(0.7f),
        {std::make_shared<RectLight>(Vec3(1, 2, 1), Vec3(-0.4f, -1, -0.4f), Vec2(0.5f, 0.5f),
                                     Rgb(20)),
         std::make_shared<EnvironmentLight>(Rgb(0.1f))},
        cam, w, h);
}

RenderSettings fixed_spp(int w, int h, uint32_t seed, bool denoise) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.spp = 8;
    rs.seed = seed;
    rs.denoise = denoise;
    return rs;
}

}  // namespace

// The render loop's crop: tiles (and a crop not aligned to the loop's 16-pixel blocks) rendered
// on 1 and 2 threads and merged are the whole render bit for bit, every layer, at a fixed spp.
TEST(ImageTiles, TilesRenderedApartAndMergedAreTheWholeRenderBitForBit) {
    const int w = 41, h = 29;
    const Scene scene = sphere_scene(w, h);
    RenderSettings rs = fixed_spp(w, h, 5, false);
    RenderOptions whole_options;
    whole_options.quiet = true;
    const fs::path dir = blanch::testing::scratch_dir("image_tiles_render", true);
    // Through an EXR as `blanch render` writes it (OpenEXR stores the layers sorted by name).
    write_exr((dir / "whole.exr").string(), render_image(scene, rs, whole_options).film);
    const Image whole = read_image((dir / "whole.exr").string(), false);
    for (int threads : {1, 2}) {
        std::vector<std::string> paths;
        std::vector<PixelRect> parts = {tile_rect(1, 3, w, h), tile_rect(2, 3, w, h)};
        const PixelRect t3 = tile_rect(3, 3, w, h);
        parts.push_back({0, t3.y0, 7, t3.y1});  // tile 3 as two crops
        parts.push_back({7, t3.y0, w, t3.y1});
        for (const PixelRect& r : parts) {
            RenderOptions o;
            o.quiet = true;
            o.threads = threads;
            o.crop = r;
            const RenderResult part = render_image(scene, rs, o);
            ASSERT_EQ(part.film.width, r.width());
            ASSERT_EQ(part.film.height, r.height());
            EXPECT_EQ(part.stats.samples, uint64_t(r.width()) * uint64_t(r.height()) * 8u);
            paths.push_back((dir / ("part_" + std::to_string(paths.size()) + ".exr")).string());
            write_tile(paths.back(), part.film, r, w, h);
        }
        const Image merged = merge_tiles(paths);
        EXPECT_EQ(merged.channel_names, whole.channel_names);
        ASSERT_EQ(merged.pixels.size(), whole.pixels.size());
        EXPECT_EQ(0, std::memcmp(merged.pixels.data(), whole.pixels.data(),
                                 whole.pixels.size() * sizeof(float)))
            << threads << " threads";
    }
    // Another seed changes the tiles: the test compares renders, not copies.
    rs.seed = 6;
    RenderOptions o;
    o.quiet = true;
    o.crop = tile_rect(1, 3, w, h);
    const Image other = render_image(scene, rs, o).film;
    EXPECT_NE(0, std::memcmp(other.pixels.data(), whole.pixels.data(),
                             other.pixels.size() * sizeof(float)));
}

// Tiles of a denoised job keep their half buffers undenoised; the merged film denoised whole is
// the whole denoised render bit for bit (a tile denoised alone differs at its border).
TEST(ImageTiles, DenoisedAfterTheMergeTheTilesAreTheWholeDenoisedRender) {
    const int w = 40, h = 30;
    const Scene scene = sphere_scene(w, h);
    const RenderSettings rs = fixed_spp(w, h, 3, true);
    RenderOptions whole_options;
    whole_options.quiet = true;
    const fs::path dir = blanch::testing::scratch_dir("image_tiles_denoise", true);
    write_exr((dir / "whole.exr").string(), render_image(scene, rs, whole_options).film);
    const Image whole = read_image((dir / "whole.exr").string(), false);
    std::vector<std::string> paths;
    Image first_tile;
    for (int k = 1; k <= 2; ++k) {
        RenderOptions o;
        o.quiet = true;
        o.threads = 2;
        o.crop = tile_rect(k, 2, w, h);
        const RenderResult part = render_image(scene, rs, o);
        // The halves are kept and the beauty is raw (a denoised film has noisy.R/G/B).
        EXPECT_TRUE(missing_denoise_channels(part.film).empty());
        const auto& names = part.film.channel_names;
        EXPECT_EQ(std::find(names.begin(), names.end(), "noisy.R"), names.end());
        if (k == 1) first_tile = part.film;
        paths.push_back((dir / ("tile_" + std::to_string(k) + ".exr")).string());
        write_tile(paths.back(), part.film, o.crop, w, h);
    }
    write_exr((dir / "merged.exr").string(), denoise_film(merge_tiles(paths)));
    const Image merged = read_image((dir / "merged.exr").string(), false);
    EXPECT_EQ(merged.channel_names, whole.channel_names);
    ASSERT_EQ(merged.pixels.size(), whole.pixels.size());
    EXPECT_EQ(0, std::memcmp(merged.pixels.data(), whole.pixels.data(),
                             whole.pixels.size() * sizeof(float)));
    // Denoised alone, the first tile's beauty is not the whole render's there.
    const Image alone = denoise_film(first_tile);
    const auto& names = merged.channel_names;
    const int r = int(std::find(names.begin(), names.end(), "R") - names.begin());
    ASSERT_LT(r, merged.channels);
    bool differs = false;
    for (int y = 0; y < alone.height; ++y)
        for (int x = 0; x < alone.width; ++x) differs |= alone.at(x, y, 0) != merged.at(x, y, r);
    EXPECT_TRUE(differs);
}
