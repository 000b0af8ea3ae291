// Colorimetry of the spectral mode (core/cie_1931_observer.h, core/cie_illuminants.h,
// core/xyz_srgb.h, core/spectrum_to_rgb.h) against the CIE's published values:
//  * D65 scaled to Y = 1, integrated through the observer at 1 nm, is linear sRGB white
//    (1, 1, 1) within 0.5 %; so is the spectral film's estimate from sampled wavelengths;
//  * the chromaticities of D65 (0.31272, 0.32903) and A (0.44757, 0.40745), CIE 015:2004
//    Table T.3, within 3e-4.
// Catches (docs/testing.md): a table shifted by a sample, a wrong sRGB matrix row, the film
// without its 1/pdf or its 1/∫ȳ, illuminant A at the wrong temperature or c2.
#include <gtest/gtest.h>

#include "core/cie_1931_observer.h"
#include "core/cie_illuminants.h"
#include "core/spectrum_to_rgb.h"
#include "core/xyz_srgb.h"
#include "support/cie_quadrature.h"

using namespace blanch;

namespace {

Vec3 xyz_of(float (*s)(float)) {
    return test::xyz_by_quadrature(s);
}

Vec2 chromaticity(Vec3 xyz) {
    float s = xyz.x + xyz.y + xyz.z;
    return {xyz.x / s, xyz.y / s};
}

}  // namespace

TEST(CieColorimetry, D65IsSrgbWhite) {
    Rgb white = xyz_to_linear_srgb(xyz_of(cie_d65_unit_luminance));
    EXPECT_NEAR(white.x, 1.0f, 0.005f);
    EXPECT_NEAR(white.y, 1.0f, 0.005f);
    EXPECT_NEAR(white.z, 1.0f, 0.005f);
}

TEST(CieColorimetry, SpectralFilmOfD65IsSrgbWhite) {
    // Stratified hero wavelengths: the film's estimator, not the quadrature above.
    const int n = 4096;
    Vec3 sum;
    for (int i = 0; i < n; ++i) {
        SampledWavelengths w = sample_visible_wavelengths((i + 0.5f) / n);
        SampledSpectrum light;
        for (int k = 0; k < kSpectrumLanes; ++k) light[k] = cie_d65_unit_luminance(w.lambda_nm[k]);
        sum += spectrum_to_linear_srgb(light, w);
    }
    Rgb white = sum / float(n);
    EXPECT_NEAR(white.x, 1.0f, 0.005f);
    EXPECT_NEAR(white.y, 1.0f, 0.005f);
    EXPECT_NEAR(white.z, 1.0f, 0.005f);
}

TEST(CieColorimetry, IlluminantChromaticities) {
    Vec2 d65 = chromaticity(xyz_of(cie_d65));
    EXPECT_NEAR(d65.x, 0.31272f, 3e-4f);
    EXPECT_NEAR(d65.y, 0.32903f, 3e-4f);
    Vec2 a = chromaticity(xyz_of(cie_illuminant_a));
    EXPECT_NEAR(a.x, 0.44757f, 3e-4f);
    EXPECT_NEAR(a.y, 0.40745f, 3e-4f);
    // A's unit-luminance form keeps its chromaticity and has Y = 1.
    EXPECT_NEAR(xyz_of(cie_illuminant_a_unit_luminance).y, 1.0f, 1e-3f);
}

TEST(CieColorimetry, SrgbMatricesAreInverse) {
    for (Rgb c : {Rgb{1, 0, 0}, Rgb{0, 1, 0}, Rgb{0, 0, 1}, Rgb{0.3f, 0.6f, 0.2f}}) {
        Rgb back = xyz_to_linear_srgb(linear_srgb_to_xyz(c));
        EXPECT_NEAR(back.x, c.x, 1e-3f);
        EXPECT_NEAR(back.y, c.y, 1e-3f);
        EXPECT_NEAR(back.z, c.z, 1e-3f);
    }
}
