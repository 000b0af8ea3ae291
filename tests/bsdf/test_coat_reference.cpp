// The coated-diffuse lobe (bsdf/coated_diffuse.h) against closed forms, in the limit of a
// smooth coat: Mitsuba's `plastic` (a Lambertian base of albedo ρ under a smooth dielectric
// interface, internal reflections summed, its "nonlinear" form). For light arriving at cos θo:
//   E(θo) = F(θo) + (1 − F(θo)) (1 − F_dr,ext) ρ / (η² (1 − ρ F_dr,int)),
// and averaged over uniform (cosine-weighted) illumination, the hemispherical albedo
//   A = F_dr,ext + (1 − F_dr,ext)(1 − F_dr,int) ρ / (1 − ρ F_dr,int),
// with 1 − F_dr,int = (1 − F_dr,ext) / η². For ρ = 0 that is the Fresnel integral F_dr,ext
// alone: the coat's specular part. F_dr,ext is integrated here from the exact Fresnel
// equations, not taken from the lobe's polynomial fit.
// Catches (docs/testing.md): the internal-reflection series written linearly (ρ / (1 − F_dr,int),
// Mitsuba's `nonlinear = false`), the η² or a Fresnel factor dropped from the diffuse term, a
// coat whose reflectance is not the Fresnel reflectance in the smooth limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bsdf/bxdf.h"
#include "core/hash.h"
#include "core/sampling.h"
#include "support/fresnel_quadrature.h"

using namespace blanch;

namespace {

struct Plastic {
    double eta, fe, fi;
    explicit Plastic(double e)
        : eta(e),
          fe(blanch::testing::fresnel_diffuse_reflectance_by_quadrature(e)),
          fi(1 - (1 - blanch::testing::fresnel_diffuse_reflectance_by_quadrature(e)) / (e * e)) {}
    double directional(double cos_o, double rho) const {
        double f = fresnel_dielectric(float(cos_o), float(eta));
        return f + (1 - f) * (1 - fe) * rho / (eta * eta * (1 - rho * fi));
    }
    double hemispherical(double rho) const {
        return fe + (1 - fe) * (1 - fi) * rho / (1 - rho * fi);
    }
};

// Mean and standard error of E[weight] per channel for a given wo sampler.
template <class Wo>
void estimate(const CoatedDiffuseBxDF& b, Wo wo_of, int n, uint64_t seed, double mean[3],
              double se[3]) {
    double s[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i) {
        Pcg32 rng(hash_ints(seed, i));
        Vec3 wo = wo_of(rng);
        float u1 = rng.next_float();
        auto smp = b.sample(wo, u1, Vec2(rng.next_float(), rng.next_float()));
        if (!smp) continue;
        for (int k = 0; k < 3; ++k) {
            s[k] += smp->weight[k];
            s2[k] += double(smp->weight[k]) * smp->weight[k];
        }
    }
    for (int k = 0; k < 3; ++k) {
        mean[k] = s[k] / n;
        se[k] = std::sqrt(std::max(0.0, s2[k] / n - mean[k] * mean[k]) / n);
    }
}

}  // namespace

// Uniform illumination: wo cosine-distributed (by reciprocity, the albedo under a uniform sky).
// Roughness 0.02 (GGX α = 4e-4) is smooth for this purpose: what the rough coat loses at
// grazing angles (coated_diffuse.h) is below 0.1 % of A here. Tolerance: four standard errors
// plus 2e-3 for the lobe's F_dr fit (~1e-3 in F_dr,ext, ×η² in F_dr,int).
TEST(CoatReference, SmoothLimitMatchesPlasticHemisphericalAlbedo) {
    struct Case {
        Rgb rho;
        float eta;
    };
    for (Case c : {Case{Rgb(0.0f, 0.5f, 1.0f), 1.4f}, Case{Rgb(0.25f, 0.8f, 0.95f), 1.8f},
                   Case{Rgb(0.1f, 0.3f, 0.65f), 1.33f}}) {
        CoatedDiffuseBxDF b{c.rho, 0.02f, c.eta};
        Plastic p(c.eta);
        double mean[3], se[3];
        estimate(
            b,
            [](Pcg32& rng) {
                return sample_cosine_hemisphere({rng.next_float(), rng.next_float()});
            },
            400000, 7, mean, se);
        for (int k = 0; k < 3; ++k) {
            double want = p.hemispherical(c.rho[k]);
            std::printf("  η %.2f ρ %.2f: hemispherical albedo %.4f ± %.4f, plastic %.4f\n", c.eta,
                        c.rho[k], mean[k], se[k], want);
            EXPECT_NEAR(mean[k], want, 4 * se[k] + 2e-3) << "η " << c.eta << " ρ " << c.rho[k];
        }
    }
}

// Directional albedo at fixed angles up to 70°, same smooth coat: E(θo) per channel, ρ = 0
// being the Fresnel reflectance F(θo) itself.
TEST(CoatReference, SmoothLimitMatchesPlasticDirectionalAlbedo) {
    const Rgb rho(0.0f, 0.45f, 0.9f);
    const float eta = 1.4f;
    CoatedDiffuseBxDF b{rho, 0.02f, eta};
    Plastic p(eta);
    for (float deg : {0.0f, 30.0f, 55.0f, 70.0f}) {
        Vec3 wo(std::sin(deg * kPi / 180), 0, std::cos(deg * kPi / 180));
        double mean[3], se[3];
        estimate(
            b, [&](Pcg32&) { return wo; }, 200000, 11 + uint64_t(deg), mean, se);
        for (int k = 0; k < 3; ++k) {
            double want = p.directional(wo.z, rho[k]);
            EXPECT_NEAR(mean[k], want, 4 * se[k] + 2e-3) << "θo " << deg << " ρ " << rho[k];
        }
    }
}
