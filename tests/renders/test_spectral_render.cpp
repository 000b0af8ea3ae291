// The path integrator's spectral mode (IntegratorSettings::spectral, docs/spectral.md) on
// analytic scenes:
//  * a white Lambert sphere in a uniform grey environment is invisible: the film reads the
//    environment (1 % of it), through wavelength sampling, lifting and the CIE film;
//  * a convex coloured sphere under a white environment reads its albedo (2 %: the
//    Jakob–Hanika round trip's 1 % plus noise);
//  * a white light's NEE path (a sphere lamp over a white floor) agrees with RGB mode.
// Catches (docs/testing.md): emission not lifted as D65 (white turns bluish), the film's 1/pdf
// or the lane count wrong, BxDF colours not lifted (the coloured sphere reads grey), a light
// sample's radiance left in RGB while the BxDF's is spectral.
#include <gtest/gtest.h>

#include <iostream>

#include "analytic_scenes.h"
#include "core/cie_1931_observer.h"
#include "core/emission_spectrum.h"
#include "core/sphere_light.h"
#include "renders/render_image.h"

using namespace blanch;
using namespace blanch::testing;

namespace {

RenderSettings spectral(int res, int spp, int depth, bool on = true) {
    RenderSettings rs = square_settings(res, spp, depth);
    rs.integrator.spectral = on;
    return rs;
}

}  // namespace

TEST(SpectralRender, WhiteFurnaceReadsTheEnvironment) {
    Rgb env(0.7f);
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 4), Rgb(1.0f),
                         {std::make_shared<EnvironmentLight>(env)}, looking_at_origin(), 32, 32);
    RenderResult r = render_image(s, spectral(32, 256, 64), quiet_options());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_covered(r.film, c), env[c], 0.01 * env[c]);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    std::cout << "spectral white furnace / environment: " << mean_covered(r.film, 0) / env.x << " "
              << mean_covered(r.film, 1) / env.y << " " << mean_covered(r.film, 2) / env.z << "\n";
}

TEST(SpectralRender, ConvexColouredSphereReadsItsAlbedo) {
    Rgb albedo(0.5f, 0.25f, 0.75f);
    Scene s =
        make_scene(icosphere({0, 0, 0}, 1, 4), albedo,
                   {std::make_shared<EnvironmentLight>(Rgb(1.0f))}, looking_at_origin(), 32, 32);
    RenderResult r = render_image(s, spectral(32, 256, 8), quiet_options());
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(mean_covered(r.film, c), albedo[c], 0.02 * albedo[c]) << "channel " << c;
}

TEST(SpectralRender, LampOverAFloorAgreesWithRgbMode) {
    // A grey floor (a flat box top) under a white sphere lamp out of the camera's view: direct
    // light by NEE and BSDF hits, MIS-weighted; spectral and RGB must agree within noise.
    auto lamp = std::make_shared<SphereLight>(Vec3(0, 2.5f, 0.5f), 0.3f, Rgb(60.0f));
    Scene a = make_scene(closed_box({-3, -3, -1.2f}, {3, 3, -1}), Rgb(0.6f), {lamp},
                         looking_at_origin(), 24, 24);
    RenderResult rgb = render_image(a, spectral(24, 256, 4, false), quiet_options());
    RenderResult spec = render_image(a, spectral(24, 256, 4), quiet_options());
    for (int c = 0; c < 3; ++c) {
        double m_rgb = mean_covered(rgb.film, c), m_spec = mean_covered(spec.film, c);
        EXPECT_GT(m_rgb, 0.01);
        EXPECT_NEAR(m_spec, m_rgb, 0.015 * m_rgb) << "channel " << c;
    }
}

// A light's own spectrum: a grey floor under a narrow blue LED band (440-470 nm), whose
// colour lies outside the sRGB gamut. RGB mode emits the colour clamped into the gamut;
// spectral mode must render the band itself, so its image is the LED's unclamped colour
// (computed here from the band through the observer and IEC 61966-2-1's matrix) times the
// same geometry as the RGB image's: per channel within 3 % of the brightest. Lifting the
// clamped RGB as an illuminant instead (the spectrum ignored) gives the clamped colour and
// fails it; so does a spectrum not normalised to the luminance the RGB carries.
TEST(SpectralRender, ALightsOwnSpectrumIsRenderedNotItsRgb) {
    auto band =
        std::make_shared<EmissionSpectrum>(EmissionSpectrum::table({{440, 0}, {455, 1}, {470, 0}}));
    const float luminance_y = 40.0f;
    auto lamp = std::make_shared<SphereLight>(Vec3(0, 2.5f, 0.5f), 0.3f,
                                              band->linear_srgb() * luminance_y, band);
    Scene a = make_scene(closed_box({-3, -3, -1.2f}, {3, 3, -1}), Rgb(0.6f), {lamp},
                         looking_at_origin(), 24, 24);
    RenderResult rgb = render_image(a, spectral(24, 256, 4, false), quiet_options());
    RenderResult spec = render_image(a, spectral(24, 256, 4), quiet_options());
    Vec3 xyz;
    double ybar = 0;
    for (double nm = 360; nm <= 830; nm += 0.25) {
        const Vec3 cmf = cie_1931_xyz(float(nm));
        xyz += cmf * (*band)(float(nm));
        ybar += cmf.y;
    }
    xyz = xyz / float(ybar);
    const double X = xyz.x, Y = xyz.y, Z = xyz.z;
    const double unclamped[3] = {3.2406 * X - 1.5372 * Y - 0.4986 * Z,
                                 -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
                                 0.0557 * X - 0.2040 * Y + 1.0570 * Z};
    // The geometry: the RGB image over the colour RGB mode emitted, in its brightest channel.
    const Rgb clamped = band->linear_srgb();
    const double k = mean_covered(rgb.film, 2) / clamped.z;
    double brightest = 0;
    for (int c = 0; c < 3; ++c) brightest = std::max(brightest, std::abs(k * unclamped[c]));
    for (int c = 0; c < 3; ++c) {
        std::cout << "LED floor, channel " << c << ": spectral " << mean_covered(spec.film, c)
                  << ", the band's colour " << k * unclamped[c] << ", RGB mode "
                  << mean_covered(rgb.film, c) << "\n";
        EXPECT_NEAR(mean_covered(spec.film, c), k * unclamped[c], 0.03 * brightest)
            << "channel " << c;
    }
    EXPECT_EQ(spec.stats.invalid_samples, 0u);
}
