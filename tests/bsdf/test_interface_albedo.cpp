// The rough dielectric interface's energy compensation (bsdf/interface_albedo.h): with it, the
// exact boundary's interface reflects plus refracts all the light that meets it, from outside
// and from inside, at any angle, as a non-absorbing interface must.
#include <gtest/gtest.h>

#include <cmath>

#include "bsdf/bxdf.h"
#include "bsdf/interface_albedo.h"
#include "bsdf/subsurface_lobes.h"
#include "core/hash.h"

using namespace blanch;

namespace {

// The mean sample weight of the interface from wo (either side), by Monte Carlo with its own
// sampler on an independent random stream (the table is a midpoint quadrature on nodes; these
// directions lie between nodes), and its standard error.
struct Mean {
    double mean, se;
};
Mean mean_weight(const InterfaceAlbedo* table, float roughness, float eta, Vec3 wo, int n) {
    Pcg32 rng(uint64_t(1e4f * (wo.z + 2)) * 7919u + uint64_t(roughness * 100));
    RefractiveExitBxDF inside{roughness, eta};
    inside.interface_albedo = table;
    SubsurfaceEntryBxDF outside;
    outside.roughness = roughness;
    outside.eta = eta;
    outside.refract_at_entry = true;
    outside.broad_weight = 0;
    outside.interface_albedo = table;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        float u1 = rng.next_float(), u0 = rng.next_float();
        Vec2 u(u0, rng.next_float());
        auto s = wo.z > 0 ? outside.sample(wo, u1, u) : inside.sample(wo, u1, u);
        double w = s ? double(s->weight.x) : 0.0;
        sum += w, sum2 += w * w;
    }
    double m = sum / n;
    return {m, std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1))};
}

}  // namespace

// Compensated, the mean weight is 1 within 3 standard errors plus 0.3 % (the table's
// interpolation in μ), from both sides, between the table's nodes, inside and beyond the
// critical angle, for the skin's coat (0.45, η 1.4), the nail's (η 1.55) and a rougher one.
// Uncompensated, the same interface loses several per cent somewhere on each side.
// Catches: no compensation (the single-scattering albedo, 0.9-0.99 at 0.45), a table built
// for the wrong side (inside and outside differ by up to 10 % near grazing), a table indexed by
// the wrong cosine.
TEST(InterfaceAlbedo, CompensatedRoughInterfaceReturnsAllLightFromEitherSide) {
    struct Interface {
        float roughness, eta;
    };
    for (Interface c : {Interface{0.45f, 1.4f}, Interface{0.3f, 1.55f}, Interface{0.8f, 1.4f}}) {
        const InterfaceAlbedo table = InterfaceAlbedo::compute(c.roughness, c.eta);
        double worst_loss[2] = {0, 0};
        for (float mu : {0.07f, 0.23f, 0.41f, 0.62f, 0.79f, 0.97f})
            for (int side = 0; side < 2; ++side) {
                const Vec3 wo(std::sqrt(1 - mu * mu), 0, side == 0 ? mu : -mu);
                Mean m = mean_weight(&table, c.roughness, c.eta, wo, 40000);
                EXPECT_NEAR(m.mean, 1.0, 3 * m.se + 0.003)
                    << "roughness " << c.roughness << " eta " << c.eta << " mu " << mu
                    << (side == 0 ? " outside" : " inside");
                Mean single = mean_weight(nullptr, c.roughness, c.eta, wo, 40000);
                EXPECT_LT(single.mean, 1.0 + 3 * single.se);
                worst_loss[side] = std::max(worst_loss[side], 1 - single.mean);
            }
        for (int side = 0; side < 2; ++side)
            EXPECT_GT(worst_loss[side], 0.02) << "roughness " << c.roughness << " side " << side;
    }
}

// A smooth interface loses nothing: its table is 1 everywhere.
TEST(InterfaceAlbedo, SmoothInterfaceNeedsNoCompensation) {
    const InterfaceAlbedo table = InterfaceAlbedo::compute(0.0f, 1.4f);
    for (float z : {-0.9f, -0.3f, 0.05f, 0.7f})
        EXPECT_EQ(table.compensation(Vec3(std::sqrt(1 - z * z), 0, z)), 1.0f);
}

// Next event estimation evaluates the compensated lobe: its value over the sampling density
// is the sample's weight, so light sampling and the walk's own sampling of the interface
// estimate the same lobe. Catches a compensation applied to samples but not to eval.
TEST(InterfaceAlbedo, CompensatedEvalMatchesSampleWeight) {
    const InterfaceAlbedo table = InterfaceAlbedo::compute(0.45f, 1.4f);
    RefractiveExitBxDF inside{0.45f, 1.4f};
    inside.interface_albedo = &table;
    Pcg32 rng(5);
    int checked = 0;
    for (int i = 0; i < 4000; ++i) {
        float mu = 0.05f + 0.9f * rng.next_float();
        Vec3 wo(std::sqrt(1 - mu * mu), 0, -mu);
        float u1 = rng.next_float(), u0 = rng.next_float();
        auto s = inside.sample(wo, u1, Vec2(u0, rng.next_float()));
        if (!s) continue;
        float f = inside.eval(wo, s->wi).x, p = inside.pdf(wo, s->wi);
        ASSERT_GT(p, 0.0f);
        ASSERT_NEAR(s->weight.x, f / p, 2e-3f * std::max(1.0f, f / p)) << "mu " << mu;
        ++checked;
    }
    EXPECT_GT(checked, 3500);
}
