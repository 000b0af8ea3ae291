// Light emission spectra (core/emission_spectrum.h) against published colorimetry: D65 at
// luminance 1 is sRGB white; illuminant A's colour is the one its CIE chromaticity
// (x, y) = (0.44757, 0.40745) gives through the IEC 61966-2-1 matrix, written out here; every
// spectrum has luminance 1 by a quadrature finer than the class's; a table is interpolated
// linearly and is zero outside its rows; bad tables are refused with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/cie_1931_observer.h"
#include "core/emission_spectrum.h"

using namespace blanch;

namespace {

// ∫ S ȳ dλ / ∫ ȳ dλ at 0.25 nm (the class integrates at 1 nm).
double luminance_of(const EmissionSpectrum& s) {
    double num = 0, den = 0;
    for (double nm = 360; nm <= 830; nm += 0.25) {
        const double y = cie_1931_xyz(float(nm)).y;
        num += s(float(nm)) * y;
        den += y;
    }
    return num / den;
}

}  // namespace

TEST(EmissionSpectrum, D65IsWhiteAndAHasItsPublishedColour) {
    const Rgb white = EmissionSpectrum::d65().linear_srgb();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(white[c], 1.0, 5e-3) << "channel " << c;
    // CIE 015:2004: illuminant A's chromaticity; XYZ at Y = 1, then IEC 61966-2-1's matrix.
    const double x = 0.44757, y = 0.40745, X = x / y, Z = (1 - x - y) / y;
    const double r = 3.2406 * X - 1.5372 - 0.4986 * Z, g = -0.9689 * X + 1.8758 + 0.0415 * Z,
                 b = 0.0557 * X - 0.2040 + 1.0570 * Z;
    const Rgb a = EmissionSpectrum::illuminant_a().linear_srgb();
    EXPECT_NEAR(a.x, r, 0.01 * r);
    EXPECT_NEAR(a.y, g, 0.01 * g);
    EXPECT_NEAR(a.z, b, 0.01 * b);
}

TEST(EmissionSpectrum, EverySpectrumHasLuminanceOne) {
    const EmissionSpectrum led = EmissionSpectrum::table({{440, 0}, {455, 1}, {470, 0}});
    const EmissionSpectrum ramp = EmissionSpectrum::table({{400, 0.2f}, {700, 3}});
    const EmissionSpectrum d65 = EmissionSpectrum::d65(), a = EmissionSpectrum::illuminant_a();
    for (const EmissionSpectrum* s : {&led, &ramp, &d65, &a})
        EXPECT_NEAR(luminance_of(*s), 1.0, 2e-3);
}

TEST(EmissionSpectrum, ATableIsInterpolatedLinearlyAndZeroOutsideIt) {
    const EmissionSpectrum s = EmissionSpectrum::table({{500, 1}, {520, 3}, {540, 3}});
    const float k = s(500);
    ASSERT_GT(k, 0.0f);
    EXPECT_FLOAT_EQ(s(510) / k, 2.0f);
    EXPECT_FLOAT_EQ(s(530) / k, 3.0f);
    EXPECT_EQ(s(499.9f), 0.0f);
    EXPECT_EQ(s(540.1f), 0.0f);
    // A blue LED lies outside the sRGB gamut: RGB mode emits its clamped colour.
    const Rgb blue = EmissionSpectrum::table({{440, 0}, {455, 1}, {470, 0}}).linear_srgb();
    EXPECT_GT(blue.z, blue.y);
    EXPECT_GE(blue.x, 0.0f);
}

TEST(EmissionSpectrum, BadTablesAreRefusedWithTheReason) {
    auto reason = [](std::vector<std::pair<float, float>> rows) -> std::string {
        try {
            EmissionSpectrum::table(std::move(rows));
        } catch (const std::invalid_argument& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(reason({{500, 1}}).find("two"), std::string::npos);
    EXPECT_NE(reason({{500, 1}, {490, 1}}).find("increase"), std::string::npos);
    EXPECT_NE(reason({{500, 1}, {500, 1}}).find("increase"), std::string::npos);
    EXPECT_NE(reason({{500, -1}, {510, 1}}).find(">= 0"), std::string::npos);
    EXPECT_NE(reason({{500, NAN}, {510, 1}}).find(">= 0"), std::string::npos);
    EXPECT_NE(reason({{200, 1}, {510, 1}}).find("300-900"), std::string::npos);
    EXPECT_NE(reason({{840, 1}, {900, 1}}).find("luminance"), std::string::npos);
    EXPECT_NE(reason({{500, 0}, {510, 0}}).find("luminance"), std::string::npos);
}
