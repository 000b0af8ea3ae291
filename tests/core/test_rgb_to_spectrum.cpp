// Jakob & Hanika 2019 RGB → spectrum (core/rgb_to_spectrum.h, its table generated at build
// time by core/generator/): every colour of a 10-step sRGB grid (0, 1/9, ..., 1 per channel,
// decoded to linear) lifted to a spectrum and integrated back under D65 through the observer
// at 1 nm (not the fit's 5 nm quadrature) returns within 1 % of white (0.01 per channel, linear
// sRGB); greys are exact constants; an RGB light of (1, 1, 1) is D65 at Y = 1.
// Catches (docs/testing.md): the lookup's channels rotated the wrong way, z located among the
// nodes off by one, a table fitted under another illuminant, the unbounded scale dropped.
#include <gtest/gtest.h>

#include <cmath>

#include "core/cie_illuminants.h"
#include "core/color.h"
#include "core/rgb_to_spectrum.h"
#include "core/rgb_to_spectrum_fit.h"
#include "core/xyz_srgb.h"
#include "support/cie_quadrature.h"

using namespace blanch;

namespace {

/// The colour of a reflectance under D65 (Y = 1).
template <class Spectrum>
Rgb colour_under_d65(Spectrum s) {
    return xyz_to_linear_srgb(
        test::xyz_by_quadrature([&](float l) { return s(l) * cie_d65_unit_luminance(l); }));
}

}  // namespace

TEST(RgbToSpectrum, SrgbGridRoundTripsWithinOnePercent) {
    float worst = 0;
    Rgb worst_colour;
    for (int r = 0; r < 10; ++r)
        for (int g = 0; g < 10; ++g)
            for (int b = 0; b < 10; ++b) {
                Rgb c = srgb_to_linear(Rgb{r / 9.0f, g / 9.0f, b / 9.0f});
                Rgb back = colour_under_d65(RgbAlbedoSpectrum(c));
                float err = max_component(max(back - c, c - back));
                if (err > worst) {
                    worst = err;
                    worst_colour = c;
                }
            }
    EXPECT_LT(worst, 0.01f) << "worst at linear (" << worst_colour.x << ", " << worst_colour.y
                            << ", " << worst_colour.z << ")";
    std::cout << "sRGB 10-step grid round trip: largest error " << worst << " (linear)\n";
}

TEST(RgbToSpectrum, GreysAreExactConstants) {
    for (float v : {0.0f, 0.18f, 0.5f, 0.9f, 1.0f}) {
        RgbAlbedoSpectrum s{Rgb(v)};
        for (float l : {360.0f, 500.0f, 700.0f, 830.0f}) EXPECT_NEAR(s(l), v, 1e-6f);
    }
}

TEST(RgbToSpectrum, FitReachesASaturatedColour) {
    // The fit on its own, from the grey start: linear sRGB (0.8, 0.1, 0.05).
    SpectrumFit f = fit_sigmoid_polynomial({0.8f, 0.1f, 0.05f}, {});
    EXPECT_LT(f.residual, 1e-5);
    Rgb c = sigmoid_polynomial_to_linear_srgb(f.poly);
    EXPECT_NEAR(c.x, 0.8f, 1e-5f);
    EXPECT_NEAR(c.y, 0.1f, 1e-5f);
    EXPECT_NEAR(c.z, 0.05f, 1e-5f);
}

TEST(RgbToSpectrum, WhiteLightIsD65AndColouredLightsKeepTheirColour) {
    RgbIlluminantSpectrum white{Rgb(1.0f)};
    for (float l : {400.0f, 555.0f, 700.0f})
        EXPECT_NEAR(white(l), cie_d65_unit_luminance(l), 1e-5f * cie_d65_unit_luminance(l));
    // An emitter brighter than 1: the unbounded scale carries the magnitude.
    Rgb e{4.0f, 2.0f, 0.5f};
    RgbUnboundedSpectrum u(e);
    Rgb back = colour_under_d65(u);
    // The table's 1 % of white, at the scale 2 · max = 8.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], e[i], 0.01f * 2 * max_component(e));
}
