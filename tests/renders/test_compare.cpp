// The compare metrics: RMSE over covered pixels, the relative error, and the removal of the
// subsurface image's Monte Carlo noise measured from a second seed.
#include <gtest/gtest.h>

#include "core/hash.h"
#include "renders/compare.h"

using namespace blanch;

namespace {
constexpr int kChannels = 16;  // the film layout of renders/render_image.h
Image film(int w, int h, float value, float noise_sigma, uint64_t seed) {
    Image img(w, h, kChannels);
    Pcg32 rng(seed);
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        for (int c = 0; c < 3; ++c) {
            // Box-Muller normal noise.
            float u1 = std::max(rng.next_float(), 1e-7f), u2 = rng.next_float();
            float n = std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
            img.pixels[p * kChannels + c] = value + noise_sigma * n;
        }
        img.pixels[p * kChannels + 3] = 1.0f;    // covered
        img.pixels[p * kChannels + 15] = -1.0f;  // no finger
    }
    return img;
}
}  // namespace

TEST(Compare, RmseAndRelativeErrorOfKnownOffsets) {
    Image naive = film(32, 32, 0.5f, 0, 1), shader = film(32, 32, 0.45f, 0, 2),
          sss = film(32, 32, 0.4f, 0, 3);
    ModeErrors e = mode_errors(naive, shader, sss, nullptr);
    EXPECT_NEAR(e.rmse_naive_subsurface, 0.1, 1e-6);
    EXPECT_NEAR(e.rmse_shader_subsurface, 0.05, 1e-6);
    EXPECT_NEAR(e.relative, 0.5, 1e-5);
    EXPECT_EQ(e.pixels, 1024u);
}

TEST(Compare, NoiseOfTheSubsurfaceImageIsMeasuredAndRemoved) {
    // True difference 0.1 and 0.05; subsurface noise sigma 0.2, larger than both.
    Image naive = film(64, 64, 0.5f, 0, 1), shader = film(64, 64, 0.45f, 0, 2);
    Image sss = film(64, 64, 0.4f, 0.2f, 3), sss2 = film(64, 64, 0.4f, 0.2f, 4);
    ModeErrors e = mode_errors(naive, shader, sss, &sss2);
    EXPECT_NEAR(e.noise_subsurface, 0.2, 0.01);
    EXPECT_GT(e.relative, 0.8);                                // noise hides the difference...
    EXPECT_NEAR(e.rmse_naive_subsurface_denoised, 0.1, 0.02);  // ...removing it recovers it
    EXPECT_NEAR(e.rmse_shader_subsurface_denoised, 0.05, 0.025);
    EXPECT_NEAR(e.relative_denoised, 0.5, 0.2);
}

TEST(Compare, UncoveredPixelsAndOtherFingersAreLeftOut) {
    Image naive = film(8, 8, 0.5f, 0, 1), shader = film(8, 8, 0.5f, 0, 2),
          sss = film(8, 8, 0.5f, 0, 3);
    naive.pixels[0 * kChannels + 3] = 0.5f;   // partly covered: out
    sss.pixels[0 * kChannels + 0] = 10.0f;    // a huge error there must not count
    naive.pixels[1 * kChannels + 15] = 1.0f;  // pixel 1 is the index fingertip
    sss.pixels[1 * kChannels + 1] = 0.7f;
    ModeErrors all = mode_errors(naive, shader, sss, nullptr);
    EXPECT_EQ(all.pixels, 63u);
    ModeErrors index = mode_errors(naive, shader, sss, nullptr, 1);
    EXPECT_EQ(index.pixels, 1u);
    EXPECT_NEAR(index.rmse_naive_subsurface, std::sqrt(0.04 / 3), 1e-5);
}

// oiiotool --diff's figures against their closed forms on a known pair: two values changed
// by +0.1 and −0.3 in a 4x4 image of 0.25.
TEST(Compare, ImageDiffMatchesClosedForm) {
    Image a(4, 4, 3), b(4, 4, 16);
    for (float& v : a.pixels) v = 0.25f;
    for (size_t p = 0; p < 16; ++p)
        for (int c = 0; c < 3; ++c) b.pixels[p * 16 + c] = 0.25f;
    b.pixels[(1 * 4 + 2) * 16 + 1] += 0.1f;  // pixel (2, 1), green
    b.pixels[(3 * 4 + 0) * 16 + 0] -= 0.3f;  // pixel (0, 3), red
    ImageDiff d = image_diff(a, b);
    const double d1 = double(0.25f + 0.1f) - 0.25, d2 = 0.25 - double(0.25f - 0.3f);
    EXPECT_EQ(d.values, 48u);
    EXPECT_NEAR(d.mean_error, (d1 + d2) / 48, 1e-12);
    EXPECT_NEAR(d.rms_error, std::sqrt((d1 * d1 + d2 * d2) / 48), 1e-12);
    EXPECT_NEAR(d.max_error, d2, 1e-12);
    EXPECT_EQ(d.max_x, 0);
    EXPECT_EQ(d.max_y, 3);
    EXPECT_NEAR(d.psnr_db, 20 * std::log10(1 / std::sqrt((d1 * d1 + d2 * d2) / 48)), 1e-9);
    EXPECT_NEAR(image_diff(a, b, 2.0).psnr_db, d.psnr_db + 20 * std::log10(2.0), 1e-9);
    ImageDiff same = image_diff(a, a);
    EXPECT_EQ(same.max_error, 0);
    EXPECT_TRUE(std::isinf(same.psnr_db) && same.psnr_db > 0);
    EXPECT_THROW(image_diff(a, Image(3, 4, 3)), std::invalid_argument);
}

// The low-spp warning: silent when the noise is small against the difference it is removed
// from, and naming a higher spp when it is not.
TEST(Compare, NoiseWarningWhenSppIsTooLow) {
    ModeErrors e;
    e.pixels = 100;
    e.noise_subsurface = 0.01;
    e.rmse_shader_subsurface_denoised = 0.05;
    EXPECT_EQ(noise_warning(e, 16), "");
    e.noise_subsurface = 0.05;  // as large as the difference: 4x the allowed half
    std::string w = noise_warning(e, 16);
    EXPECT_NE(w.find("--spp 16 is too low"), std::string::npos) << w;
    EXPECT_NE(w.find("--spp 64"), std::string::npos) << w;  // 16 * (0.05 / 0.025)^2
    e.rmse_shader_subsurface_denoised = 0;                  // noise hides everything
    EXPECT_NE(noise_warning(e, 8).find("--spp 32"), std::string::npos);
    e.noise_subsurface = 0;  // no repeat render: nothing to say
    EXPECT_EQ(noise_warning(e, 8), "");
}
