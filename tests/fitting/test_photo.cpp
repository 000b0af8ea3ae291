// The fit's downsampling (fitting/photo.h): resize_down is OpenImageIO's resize up to float
// rounding, on random images of 1, 3 and 4 channels and integer and fractional factors; it keeps
// a constant image constant; downsample removes detail finer than its output pixels instead of
// aliasing it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/hash.h"
#include "core/image.h"
#include "fitting/photo.h"

using namespace blanch;
using namespace blanch::fitting;

namespace {
Image random_image(int w, int h, int nc, uint64_t seed) {
    Image img(w, h, nc);
    Pcg32 rng(seed);
    for (float& v : img.pixels) v = rng.next_float();
    return img;
}
}  // namespace

TEST(Photo, ResizeDownIsOiioResizeUpToRounding) {
    struct Case {
        int sw, sh, nc, w, h;
    };
    const Case cases[] = {{512, 512, 3, 256, 256}, {256, 256, 3, 160, 160}, {300, 200, 1, 97, 61},
                          {64, 48, 4, 64, 20},     {256, 192, 3, 100, 75},  {17, 13, 3, 5, 4}};
    for (const Case& c : cases) {
        Image src = random_image(c.sw, c.sh, c.nc, hash_ints(c.sw, c.w, c.nc));
        Image ours = resize_down(src, c.w, c.h), oiio = resize_image(src, c.w, c.h);
        ASSERT_EQ(ours.width, c.w);
        ASSERT_EQ(ours.height, c.h);
        ASSERT_EQ(ours.channels, c.nc);
        float worst = 0;
        for (size_t i = 0; i < ours.pixels.size(); ++i)
            worst = std::max(worst, std::abs(ours.pixels[i] - oiio.pixels[i]));
        // Rounding bound of a sum of n taps of values in [0, 1] whose weights sum to one in
        // magnitude about 1.3 per axis (lanczos3's negative lobes): n · 2 ε, for either order.
        int rx = int(std::ceil(3.0 * c.sw / c.w)), ry = int(std::ceil(3.0 * c.sh / c.h));
        float bound = float((2 * rx + 1) * (2 * ry + 1)) * 2 * 1.1920929e-7f;
        EXPECT_LT(worst, bound) << c.sw << "x" << c.sh << " -> " << c.w << "x" << c.h;
    }
}

TEST(Photo, ResizeDownKeepsAConstantImage) {
    Image src(200, 120, 3);
    std::fill(src.pixels.begin(), src.pixels.end(), 0.37f);
    Image out = resize_down(src, 73, 41);
    for (float v : out.pixels) EXPECT_NEAR(v, 0.37f, 1e-6f);
}

TEST(Photo, DownsampleRemovesDetailFinerThanItsPixels) {
    // A one-pixel checkerboard (the source's Nyquist frequency) and one-pixel stripes, reduced
    // 8× (box 4×, then lanczos 2×): flat grey, not a pattern. Point sampling would give 0 or 1.
    for (int pattern = 0; pattern < 2; ++pattern) {
        Image src(256, 128, 1);
        for (int y = 0; y < src.height; ++y)
            for (int x = 0; x < src.width; ++x)
                src.at(x, y, 0) = float(pattern == 0 ? (x + y) % 2 : x % 2);
        Image out = downsample(src, 32, 16);
        ASSERT_EQ(out.width, 32);
        for (float v : out.pixels) EXPECT_NEAR(v, 0.5f, 1e-5f) << "pattern " << pattern;
    }
}
