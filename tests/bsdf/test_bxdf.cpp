// Properties every BxDF must have (through the BxDF variant): energy conservation, weight =
// eval / pdf, reciprocity, pdf normalisation, no NaN at degenerate directions; plus the
// exact white-Lambert and the coat's energy behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/fresnel_quadrature.h"
#include "tests/bsdf/bxdf_cases.h"

using namespace blanch;
using namespace blanch::test;

// Monte Carlo directional albedo ∫ f cos dωi = E[weight], per channel.
static Rgb mc_albedo(const BxDF& b, Vec3 wo, int n, uint64_t seed = 3) {
    Pcg32 rng(seed);
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        float u1 = rng.next_float();
        Vec2 u2(rng.next_float(), rng.next_float());
        if (auto s = sample(b, wo, u1, u2))
            for (int k = 0; k < 3; ++k) sum[k] += s->weight[k];
    }
    return Rgb(float(sum[0] / n), float(sum[1] / n), float(sum[2] / n));
}

TEST(Bxdf, EnergyIsConserved) {
    for (const BxdfCase& c : bxdf_cases()) {
        float worst = 0;
        for (Vec3 wo : incident_directions()) {
            Rgb e = mc_albedo(c.bxdf, wo, 400000);
            EXPECT_LE(max_component(e), 1.01f) << c.name << " cos θo " << wo.z;
            EXPECT_GE(std::min(e.x, std::min(e.y, e.z)), 0.0f) << c.name;
            worst = std::max(worst, max_component(e));
        }
        std::printf("  %-24s max directional albedo %.4f\n", c.name.c_str(), worst);
    }
}

TEST(Bxdf, WhiteLambertReflectsExactlyOne) {
    BxDF b = LambertBxDF{Rgb(1.0f)};
    Pcg32 rng(11);
    for (Vec3 wo : incident_directions()) {
        for (int i = 0; i < 10000; ++i) {
            float u1 = rng.next_float();
            auto s = sample(b, wo, u1, Vec2(rng.next_float(), rng.next_float()));
            ASSERT_TRUE(s);
            ASSERT_EQ(s->weight, Rgb(1.0f));
            ASSERT_TRUE(same_hemisphere(wo, s->wi));
        }
        EXPECT_EQ(mc_albedo(b, wo, 1000), Rgb(1.0f));
        EXPECT_EQ(albedo_estimate(b), Rgb(1.0f));
    }
}

TEST(Bxdf, CoatConservesEnergyAndLosesOnlyWhatTheCoatLoses) {
    // With a white base the diffuse path returns exactly 1 − F(cos θo) (see coated_diffuse.h),
    // so the total lies in [1 − F(cos θo), 1]. Print the albedos for the record.
    for (float r : {0.05f, 0.2f, 0.5f, 1.0f}) {
        CoatedDiffuseBxDF coat{Rgb(1.0f), r, 1.4f};
        for (float deg : {0.0f, 30.0f, 60.0f, 80.0f, 89.0f}) {
            Vec3 wo = spherical_direction(deg * M_PI / 180, 0.5);
            float total = mc_albedo(coat, wo, 400000).x;
            float fo = fresnel_dielectric(wo.z, coat.eta);
            std::printf("  coated white r=%.2f θo=%2.0f°: albedo %.4f  (1 − F = %.4f)\n", r, deg,
                        total, 1 - fo);
            EXPECT_LE(total, 1.01f) << r << " " << deg;
            EXPECT_GE(total, (1 - fo) * 0.99f) << r << " " << deg;
        }
        // albedo_estimate approximates the normal-incidence albedo.
        Rgb est = coat.albedo_estimate();
        float mc = mc_albedo(coat, Vec3(0, 0, 1), 200000).x;
        EXPECT_NEAR(est.x, mc, 0.03f) << r;
    }
}

TEST(Bxdf, SampleWeightEqualsEvalOverPdf) {
    Pcg32 rng(5);
    for (const BxdfCase& c : bxdf_cases()) {
        int produced = 0;
        for (int i = 0; i < 20000; ++i) {
            Vec3 wo = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
            float u1 = rng.next_float();
            auto s = sample(c.bxdf, wo, u1, Vec2(rng.next_float(), rng.next_float()));
            if (!s) continue;
            ++produced;
            ASSERT_TRUE(same_hemisphere(wo, s->wi)) << c.name;
            ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f) << c.name;
            float p = pdf(c.bxdf, wo, s->wi);
            ASSERT_GT(p, 0.0f) << c.name;
            ASSERT_NEAR(s->pdf, p, 1e-4f * p) << c.name;
            Rgb f = eval(c.bxdf, wo, s->wi);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(s->weight[k], f[k] / p, 1e-4f * std::max(1.0f, f[k] / p))
                    << c.name << " channel " << k;
        }
        EXPECT_GT(produced, 10000) << c.name;  // rough black coat: ~30 % below horizon
    }
}

TEST(Bxdf, Reciprocity) {
    Pcg32 rng(9);
    for (const BxdfCase& c : bxdf_cases()) {
        for (int i = 0; i < 20000; ++i) {
            Vec3 a = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
            Vec3 b = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
            if (std::abs(a.z) < 1e-3f || std::abs(b.z) < 1e-3f) continue;
            Rgb fab = eval(c.bxdf, a, b) / std::abs(b.z);
            Rgb fba = eval(c.bxdf, b, a) / std::abs(a.z);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(fab[k], fba[k], 2e-4f * std::max(1.0f, fab[k])) << c.name;
        }
    }
}

TEST(Bxdf, ReflectionOnly) {
    Vec3 up = normalize(Vec3(0.2f, 0.1f, 0.9f)), down = normalize(Vec3(0.1f, -0.3f, -0.8f));
    for (const BxdfCase& c : bxdf_cases()) {
        EXPECT_EQ(eval(c.bxdf, up, down), Rgb(0.0f)) << c.name;
        EXPECT_EQ(pdf(c.bxdf, down, up), 0.0f) << c.name;
        EXPECT_GT(pdf(c.bxdf, up, up * Vec3(-1, -1, 1)), 0.0f) << c.name;
    }
}

TEST(Bxdf, PdfIntegratesToTheShareOfSamplesTheSamplerReturns) {
    for (const BxdfCase& c : bxdf_cases()) {
        for (Vec3 wo : incident_directions()) {
            auto cells = integrate_cells([&](Vec3 wi) { return pdf(c.bxdf, wo, wi); }, 40, 80);
            double total = 0;
            for (double x : cells) total += x;
            EXPECT_LE(total, 1.002) << c.name << " cos θo " << wo.z;
            if (std::holds_alternative<LambertBxDF>(c.bxdf)) {
                EXPECT_NEAR(total, 1.0, 1e-4) << c.name;
            }
            // What the pdf misses is exactly what the sampler loses (a coat sample reflected
            // below the horizon): ∫pdf = P(sample returns a direction), within 4 binomial
            // standard errors plus the cells' quadrature tolerance.
            constexpr int kN = 200000;
            Pcg32 rng(17);
            int accepted = 0;
            for (int i = 0; i < kN; ++i) {
                float u1 = rng.next_float();
                accepted += bool(sample(c.bxdf, wo, u1, Vec2(rng.next_float(), rng.next_float())));
            }
            const double p = double(accepted) / kN;
            EXPECT_NEAR(total, p, 4 * std::sqrt(p * (1 - p) / kN) + 2e-3)
                << c.name << " cos θo " << wo.z;
        }
    }
}

TEST(Bxdf, NoNanAtDegenerateDirections) {
    const float e = 1e-7f;
    std::vector<Vec3> dirs = {Vec3(1, 0, 0),
                              Vec3(0, 1, 0),
                              Vec3(0, 0, 1),
                              Vec3(0, 0, -1),
                              normalize(Vec3(1, 0, e)),
                              normalize(Vec3(1, 0, -e)),
                              normalize(Vec3(0.6f, 0.8f, 1e-30f)),
                              Vec3(0.6f, 0.8f, 0)};
    const float us[] = {0.0f, 1e-7f, 0.5f, 0.9999999f};
    for (const BxdfCase& c : bxdf_cases()) {
        for (Vec3 wo : dirs) {
            for (Vec3 wi : dirs) {
                Rgb f = eval(c.bxdf, wo, wi);
                float p = pdf(c.bxdf, wo, wi);
                ASSERT_TRUE(is_finite(f)) << c.name;
                ASSERT_TRUE(std::isfinite(p)) << c.name;
                ASSERT_GE(std::min(f.x, std::min(f.y, f.z)), 0.0f) << c.name;
                ASSERT_GE(p, 0.0f) << c.name;
            }
            for (float u1 : us)
                for (float ux : us)
                    for (float uy : us) {
                        auto s = sample(c.bxdf, wo, u1, Vec2(ux, uy));
                        if (!s) continue;
                        ASSERT_TRUE(is_finite(s->weight) && is_finite(s->wi)) << c.name;
                        ASSERT_TRUE(s->pdf > 0 && std::isfinite(s->pdf)) << c.name;
                        ASSERT_GE(std::min(s->weight.x, std::min(s->weight.y, s->weight.z)), 0.0f);
                        ASSERT_NEAR(length(s->wi), 1.0f, 1e-3f) << c.name;
                    }
        }
    }
}

// ---- the subsurface lobes (bsdf/subsurface_lobes.h) ------------------------------------------

// Weight = eval / pdf for the entry's coat reflections and the exit lobe. The entry's
// transmitted samples are not seen by eval (the integrator hands them to the walk), so their
// weight is checked against the lobe the header describes: energy 1 − F(cos θo), spread as
// |cos θi| / π below the surface, i.e. weight (1 − F) |cos θi| / (π pdf) = 1.
// Catches: a transmission weight of 1 − F (F counted twice, once in the pick), a pdf that
// leaves out the pick probability, an exit weight that leaves out (1 − F(cos θi)).
TEST(Bxdf, SubsurfaceLobesWeightIsEvalOverPdf) {
    Pcg32 rng(13);
    for (const BxdfCase& c : subsurface_cases()) {
        bool entry = std::holds_alternative<SubsurfaceEntryBxDF>(c.bxdf);
        float eta = entry ? std::get<SubsurfaceEntryBxDF>(c.bxdf).eta
                          : std::get<SubsurfaceExitBxDF>(c.bxdf).eta;
        int reflected = 0, transmitted = 0;
        for (int i = 0; i < 20000; ++i) {
            Vec3 wo = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
            float u1 = rng.next_float();
            auto s = sample(c.bxdf, wo, u1, Vec2(rng.next_float(), rng.next_float()));
            if (entry && wo.z <= 0) {
                ASSERT_FALSE(s) << c.name << ": light arriving from inside is not an entry";
                continue;
            }
            if (!s) continue;
            ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f) << c.name;
            float p = pdf(c.bxdf, wo, s->wi);
            ASSERT_GT(p, 0.0f) << c.name;
            ASSERT_NEAR(s->pdf, p, 1e-4f * p) << c.name;
            Rgb f = eval(c.bxdf, wo, s->wi);
            if (s->wi.z < 0) {
                ASSERT_TRUE(entry) << c.name << ": the exit lobe only leaves the surface";
                ++transmitted;
                ASSERT_EQ(f, Rgb(0.0f)) << c.name;
                f = Rgb((1 - fresnel_dielectric(wo.z, eta)) * -s->wi.z * kInvPi);
            } else {
                ++reflected;
            }
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(s->weight[k], f[k] / p, 2e-4f * std::max(1.0f, f[k] / p))
                    << c.name << " channel " << k << " wi.z " << s->wi.z;
        }
        EXPECT_GT(reflected, 1000) << c.name;
        if (entry) {
            EXPECT_GT(transmitted, 5000) << c.name;
        }
    }
}

// The exact boundary's rough lobes: the weight of every sample is the refraction lobe's
// f_t |cos θi| (bsdf/dielectric_transmission.h) over the pdf, and the exit's eval is that lobe,
// so next event estimation and BSDF sampling at an exit weigh the same function. No sample
// gains energy: E[weight] ≤ 1.
// Catches: a sampled weight (1 − F) G2 / G1 that disagrees with the eval formula (a missing
// η_i², G1 instead of G2), an entry weight that leaves out its branch probability.
TEST(Bxdf, RefractiveLobesWeightIsEvalOverPdf) {
    Pcg32 rng(19);
    for (const BxdfCase& c : refractive_cases()) {
        const auto* entry = std::get_if<SubsurfaceEntryBxDF>(&c.bxdf);
        float eta = entry ? entry->eta : std::get<RefractiveExitBxDF>(c.bxdf).eta;
        float roughness = entry ? entry->roughness : std::get<RefractiveExitBxDF>(c.bxdf).roughness;
        GGX ggx{GGX::alpha_from_roughness(roughness)};
        int transmitted = 0;
        for (Vec3 w : incident_directions()) {
            if (w.z < 0) continue;
            Vec3 wo = entry ? w : Vec3(w.x, w.y, -w.z);  // the exit is seen from inside
            double energy = 0;
            const int n = 20000;
            for (int i = 0; i < n; ++i) {
                float u1 = rng.next_float();
                auto s = sample(c.bxdf, wo, u1, Vec2(rng.next_float(), rng.next_float()));
                if (!s) continue;
                energy += s->weight.x / n;
                float p = pdf(c.bxdf, wo, s->wi);
                ASSERT_NEAR(s->pdf, p, 1e-3f * p) << c.name;
                if (s->wi.z * wo.z > 0) continue;  // the entry's coat reflection: tested above
                ++transmitted;
                float f = rough_transmission(ggx, eta, wo, s->wi);
                if (!entry) {
                    ASSERT_NEAR(eval(c.bxdf, wo, s->wi).x, f, 1e-4f * f) << c.name;
                }
                ASSERT_NEAR(s->weight.x, f / p, 1e-3f * std::max(1.0f, f / p))
                    << c.name << " wo.z " << wo.z << " wi.z " << s->wi.z;
            }
            EXPECT_LE(energy, 1.0 + 1e-3) << c.name << " wo.z " << wo.z;
        }
        EXPECT_GT(transmitted, 10000) << c.name;
    }
}

// Energy of the lobes, against closed forms. Entry: everything the coat does not reflect
// enters, so the transmitted weight sums to exactly 1 − F(cos θo) and the total stays ≤ 1.
// Exit: light that reached the surface from inside leaves with the internal-reflection series
// summed, albedo (1 − F_dr,int) / (1 − ρ F_dr,int) (1 for ρ = 1: a walk that absorbs nothing
// loses nothing at the boundary), with F_dr,int = 1 − (1 − F_dr,ext)/η² from quadrature.
// Catches: the exit scale without η² (albedo ×η²) or without the (1 − ρ F_dr,int) series, a
// transmission pick that is not 1 − F(cos θo).
TEST(Bxdf, SubsurfaceLobesConserveEnergyExactly) {
    for (const BxdfCase& c : subsurface_cases()) {
        for (Vec3 wo : incident_directions()) {
            Pcg32 rng(17);
            const int n = 200000;
            double total[3] = {0, 0, 0}, through = 0;
            for (int i = 0; i < n; ++i) {
                float u1 = rng.next_float();
                auto s = sample(c.bxdf, wo, u1, Vec2(rng.next_float(), rng.next_float()));
                if (!s) continue;
                for (int k = 0; k < 3; ++k) total[k] += s->weight[k] / n;
                if (s->wi.z < 0) through += s->weight.x / n;
            }
            for (int k = 0; k < 3; ++k) EXPECT_LE(total[k], 1.01) << c.name << " cos θo " << wo.z;
            if (const auto* e = std::get_if<SubsurfaceEntryBxDF>(&c.bxdf)) {
                if (wo.z <= 0) continue;
                // Binomial: the pick is the only randomness of the transmitted weight.
                double t = 1 - fresnel_dielectric(wo.z, e->eta);
                EXPECT_NEAR(through, t, 4 * std::sqrt(t * (1 - t) / n) + 1e-6) << c.name;
                EXPECT_GE(total[0], through) << c.name;
            } else {
                const auto& x = std::get<SubsurfaceExitBxDF>(c.bxdf);
                double fdr_int =
                    1 - (1 - blanch::testing::fresnel_diffuse_reflectance_by_quadrature(x.eta)) /
                            (double(x.eta) * x.eta);
                for (int k = 0; k < 3; ++k) {
                    double rho = x.albedo[k];
                    double expected = (1 - fdr_int) / (1 - rho * fdr_int);
                    // The lobe's F_dr is a fit good to ~1e-3; the weight varies by < 1 %.
                    EXPECT_NEAR(total[k], expected, 3e-3 * expected)
                        << c.name << " channel " << k << " cos θo " << wo.z;
                }
            }
        }
    }
}
