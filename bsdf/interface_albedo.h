// Energy compensation of the rough dielectric interface (bsdf/dielectric_transmission.h). A
// single-scattering GGX interface reflects and refracts less than all the light that meets it:
// what would bounce between microfacets before leaving is lost (Heitz et al. 2016). Without
// absorption a real interface returns everything, reflection plus refraction, so its
// directional albedo E(μ) is 1 from either side; the single-scattering one is 0.9–0.99 at the
// skin's roughness 0.45 and falls toward grazing. A random walk meets the interface at entry, at
// exit and at every internal reflection, so the loss compounds (15 % on a thick slab).
//
// The compensation is albedo scaling: the lobe divided by its own directional albedo,
// f'(wo, wi) = f(wo, wi) / E(μo), with E tabulated per side once per material (Kulla and Conty
// 2017, "Revisiting Physically Based Shading at Imageworks", tabulate E for dielectrics from
// both sides; Cycles' multiscatter GGX glass divides by its tabulated E the same way). It keeps
// the single-scattering split between reflection and refraction and its directions, and makes
// every sample's expected weight 1: energy is exact, the angular spread of the missing
// multiple scattering is the single-scattering lobe's.
//
// E(μ) for wo at μ = |cos θo| on one side: the expected sample weight of sample_interface,
// E_m[F(wo·m) w_r + (1 − F(wo·m)) w_t] over visible normals m, with w = G2/G1(wo) for a
// direction the sampler accepts and 0 otherwise (total internal reflection sends F to 1).
// Midpoint rule on a kU² grid of the visible-normal sampler's inputs, kMu nodes in μ.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

#include "bsdf/dielectric_transmission.h"

namespace blanch {

class InterfaceAlbedo {
  public:
    static constexpr int kMu = 32, kU = 64;

    /// E(μ) of the interface of this roughness and relative index, from outside and inside.
    /// 2 × 32 × 64² evaluations of the interface: tens of milliseconds, once per material.
    static InterfaceAlbedo compute(float roughness, float eta) {
        InterfaceAlbedo t;
        if (is_smooth_interface(roughness)) {
            t.outside_.fill(1.0f);
            t.inside_.fill(1.0f);
            return t;
        }
        const GGX g{GGX::alpha_from_roughness(roughness)};
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < kMu; ++i) {
                const float mu = node(i);
                const Vec3 wo(std::sqrt(std::max(0.0f, 1 - mu * mu)), 0, side == 0 ? mu : -mu);
                double e = 0;
                for (int a = 0; a < kU; ++a)
                    for (int b = 0; b < kU; ++b) {
                        Vec2 u((float(a) + 0.5f) / kU, (float(b) + 0.5f) / kU);
                        e += expected_weight(g, eta, wo, sample_visible_normal(g, wo, u));
                    }
                (side == 0 ? t.outside_ : t.inside_)[size_t(i)] = float(e / (kU * kU));
            }
        return t;
    }

    /// The single-scattering directional albedo for wo (outside for wo.z > 0, inside below),
    /// linear in μ between the nodes, held at the end nodes.
    float albedo(Vec3 wo) const {
        const auto& e = wo.z > 0 ? outside_ : inside_;
        float x = std::abs(wo.z) * kMu - 0.5f;
        if (!(x > 0)) return e[0];
        if (x >= kMu - 1) return e[kMu - 1];
        int i = int(x);
        float f = x - float(i);
        return e[size_t(i)] * (1 - f) + e[size_t(i) + 1] * f;
    }
    /// 1 / E(μo): the factor on the lobe's value and on its samples' weights.
    float compensation(Vec3 wo) const {
        float e = albedo(wo);
        return e > 0 ? 1 / e : 1.0f;
    }

  private:
    static float node(int i) { return (float(i) + 0.5f) / kMu; }

    // Given the visible normal m, the sample's weight averaged over the reflect/refract pick:
    // F(wo·m) G2/G1 for the mirror direction and (1 − F) G2/G1 for the refracted one, each if
    // it leaves on its branch's side, as sample_interface draws them.
    static double expected_weight(const GGX& g, float eta, Vec3 wo, Vec3 m) {
        const float f = fresnel_dielectric(dot(wo, m), eta);
        const float g1 = 1 + g.lambda(wo);
        double w = 0;
        Vec3 wr = reflect(wo, m);
        if (f > 0 && wr.z * wo.z > 0) w += double(f) * g.G2(wo, wr) * g1;
        if (f < 1) {
            auto wt = refract(wo, m, eta);
            if (wt && wt->z * wo.z < 0) w += double(1 - f) * g.G2(wo, *wt) * g1;
        }
        return w;
    }

    std::array<float, kMu> outside_{}, inside_{};
};

}  // namespace blanch
