// Thickness-aware calibration of the walk's albedo (bsdf/slab_calibration.h): Kubelka–Munk's
// limits, and the claim that matters, against a brute-force slab that is not the walk nor KM:
// a slab of the calibrated medium lit on both sides returns the semi-infinite target.
#include <gtest/gtest.h>

#include <cmath>

#include "bsdf/albedo_inversion.h"
#include "bsdf/slab_calibration.h"
#include "support/analog_slab.h"

using namespace blanch;
using blanch::testing::analog_slab;

TEST(SlabCalibration, KubelkaMunkLimits) {
    for (double r : {0.1, 0.5, 0.9, 0.99}) {
        EXPECT_NEAR(km_slab_reflectance_plus_transmittance(r, 50.0), r, 1e-12);
        EXPECT_NEAR(km_slab_reflectance_plus_transmittance(r, 1e-9), 1.0, 1e-6);
        // Thinner slabs return more: monotonic in x.
        double prev = 1.0;
        for (double x = 0.05; x < 20; x *= 1.5) {
            double v = km_slab_reflectance_plus_transmittance(r, x);
            EXPECT_LT(v, prev + 1e-12) << r << " " << x;
            EXPECT_GE(v, r - 1e-12);
            prev = v;
        }
    }
    EXPECT_EQ(km_slab_reflectance_plus_transmittance(1.0, 0.5), 1.0);
    EXPECT_EQ(km_slab_reflectance_plus_transmittance(0.0, 0.5), 0.0);
}

TEST(SlabCalibration, ThickPartsAndUnknownThicknessKeepTheAlbedo) {
    const float rho = 0.9f, mfp = 1.0f;
    EXPECT_EQ(slab_calibrated_albedo(rho, mfp, 0.0f, AlbedoInversion::DEon), rho);
    EXPECT_EQ(slab_calibrated_albedo(rho, mfp, NAN, AlbedoInversion::DEon), rho);
    EXPECT_EQ(slab_calibrated_albedo(rho, mfp, 10.0f, AlbedoInversion::DEon), rho);  // 10 m
    // Thin parts get a darker walk, darker the thinner.
    float a30 = slab_calibrated_albedo(rho, mfp, 0.030f, AlbedoInversion::DEon);
    float a10 = slab_calibrated_albedo(rho, mfp, 0.010f, AlbedoInversion::DEon);
    EXPECT_LT(a30, rho);
    EXPECT_LT(a10, a30);
}

// The correction's purpose: on a slab of the skin's thicknesses (a fingertip 10–15 mm, the back
// of the hand 25 mm) lit all round, a medium with the calibrated albedo returns the target
// within 1 % (the analog slab counts R + T for light from one side, which by symmetry is what
// leaves one side under uniform light on both). Uncalibrated, the same slab overshoots by more
// than the 3 % the furnace allows for the red: the test fails without the correction.
TEST(SlabCalibration, CalibratedSlabLitOnBothSidesReturnsTheTarget) {
    struct Case {
        float rho, mfp_mm, thickness_mm;
    };
    const Case cases[] = {{0.90f, 1.0f, 12.0f},
                          {0.90f, 1.0f, 25.0f},
                          {0.95f, 1.0f, 15.0f},
                          {0.80f, 0.5f, 6.0f},
                          {0.70f, 1.0f, 4.0f}};
    double worst_uncalibrated = 0;
    uint64_t seed = 11;
    for (const Case& c : cases) {
        // The default inversion, whose semi-infinite albedo is the target exactly (Chiang's fit
        // is itself 3 % off a semi-infinite medium at 0.9, so KM's R∞ = ρ does not hold).
        for (AlbedoInversion inv : {AlbedoInversion::DEon}) {
            float cal = slab_calibrated_albedo(c.rho, c.mfp_mm, c.thickness_mm * 1e-3f, inv);
            auto rt = [&](float albedo) {
                SubsurfaceCoefficients m =
                    coefficients_from_albedo(Rgb(albedo), Rgb(c.mfp_mm), inv);
                double tau = double(m.sigma_t[0]) * c.thickness_mm * 1e-3;
                auto ref =
                    analog_slab(tau, double(m.sigma_s[0]) / double(m.sigma_t[0]), 40000, seed++);
                return std::pair{ref.R + ref.T, std::hypot(ref.sd_R, ref.sd_T)};
            };
            auto [got, sd] = rt(cal);
            EXPECT_NEAR(got / c.rho, 1.0, 0.01 + 3 * sd / c.rho)
                << "rho " << c.rho << " mfp " << c.mfp_mm << " d " << c.thickness_mm;
            worst_uncalibrated = std::max(worst_uncalibrated, rt(c.rho).first / c.rho - 1);
        }
    }
    EXPECT_GT(worst_uncalibrated, 0.03);
}
