// The surface events of the skin's subsurface mode and of the generic medium
// (docs/subsurface.md):
//
//  * SubsurfaceEntryBxDF at the point where light meets the skin: the rough dielectric coat
//    reflects (GGX, visible-normal sampling, as in bsdf/coated_diffuse.h) with probability
//    F(cos θo); otherwise the light enters the skin with weight 1 along a cosine-distributed
//    direction below the surface (wi.z < 0), where the integrator starts a random walk
//    (renders/random_walk.h). Diffuse entry matches the boundary condition the albedo inversion
//    was fitted for.
//  * SubsurfaceExitBxDF where the walk reaches the surface again: the light leaves through the
//    coat with f = (1 − F(cos θi)) cos θi / (π η² (1 − ρ F_dr,int)).
//  * With the exact boundary (WalkBoundary::Exact) the entry is the coat as a dielectric
//    interface: a visible microfacet, then reflection with probability F(wo·m) or refraction
//    through it (smooth: through the surface itself; bsdf/dielectric_transmission.h). Inside,
//    RefractiveExitBxDF is the same interface seen from the medium, which the walk samples at
//    every surface hit and next event estimation evaluates toward the lights.
//
// Together, on a thick flat slab whose walk returns the diffuse albedo ρ, they reproduce the
// coated-diffuse lobe T(θo) T(θi) ρ / (π η² (1 − ρ F_dr,int)) of the shader mode exactly in
// expectation, so what differs between the shader and subsurface images is light transport
// under the skin (bleeding, translucency), not a different surface model. (Tested in
// tests/renders/test_calibration.cpp: shader and subsurface renders of a thick slab in a white
// furnace agree within 1 %.)
//
// The entry says which medium the light enters (its diffuse albedo and mean free paths); the
// integrator turns that into σs, σt with its albedo inversion (renders/integrator_params.h)
// and runs the walk: the walk traces rays, so it is transport, not part of the BxDF.
#pragma once
#include <optional>

#include "bsdf/bsdf.h"
#include "bsdf/coat_lobe.h"
#include "bsdf/dielectric_transmission.h"
#include "bsdf/fresnel.h"
#include "bsdf/interface_albedo.h"
#include "bsdf/microfacet.h"
#include "core/sampling.h"

namespace blanch {

/// The interface's sample as a BSDFSample (flags from the branch and smoothness), its weight
/// times `compensation` (bsdf/interface_albedo.h).
inline std::optional<BSDFSample> to_bsdf_sample(const std::optional<InterfaceSample>& s,
                                                float compensation = 1) {
    if (!s) return std::nullopt;
    BxDFFlags kind = s->refracted ? BxDFFlags::Transmission : BxDFFlags::Reflection;
    return BSDFSample{s->wi, Rgb(s->weight * compensation), s->pdf,
                      kind | (s->smooth ? BxDFFlags::Specular : BxDFFlags::Glossy)};
}

/// The energy compensation 1 / E(μo) of a rough interface, 1 without a table (or smooth).
inline float interface_compensation(const InterfaceAlbedo* table, Vec3 wo) {
    return table ? table->compensation(wo) : 1.0f;
}

/// The rough interface's sampling density (sample_interface) of wi from wo, either branch.
inline float interface_pdf(const GGX& g, float eta, Vec3 wo, Vec3 wi) {
    if (wo.z * wi.z > 0) return rough_interface_reflection_pdf(g, eta, wo, wi);
    auto p = transmission_pair(eta, wo, wi);
    if (!p) return 0.0f;
    return (1 - fresnel_dielectric(p->wo_m, eta)) * rough_transmission_pdf(g, eta, wo, wi);
}

struct SubsurfaceEntryBxDF {
    Rgb albedo{0.8f};  // the medium's diffuse (multiple-scattering) albedo, the exit lobe's ρ
    float roughness = 0.45f;
    float eta = 1.4f;
    Rgb mfp_mm{1.0f};  // the medium's mean free path per channel, millimetres
    // The albedo is a photographed colour calibrated for a semi-infinite skin: the integrator
    // lowers the walk's albedo on thin parts so that they do not count their translucency
    // twice (bsdf/slab_calibration.h). False: the albedo is the walk's as given.
    bool thin_part_calibration = false;
    // The medium given directly (a "medium" material), per metre, with its Henyey–Greenstein
    // mean cosine; when false the integrator derives an isotropic medium from albedo and
    // mfp_mm, and `albedo` is the medium's diffuse albedo either way.
    bool coefficients_given = false;
    Rgb sigma_s{0.0f}, sigma_t{0.0f};
    float g = 0;
    // Exact boundary (set by the integrator for WalkBoundary::Exact): the transmission
    // refracts through the coat; a smooth coat is then a delta lobe in both branches.
    bool refract_at_entry = false;
    // The coat's second, broader specular lobe (bsdf/coat_lobe.h); weight 0: one lobe.
    float broad_roughness = 1.0f;
    float broad_weight = 0.0f;
    // The exact boundary's energy compensation for this roughness and eta (owned by the
    // material; null: none): the refracting entry's lobe and the walk's interface divide by
    // their single-scattering albedo (bsdf/interface_albedo.h).
    const InterfaceAlbedo* interface_albedo = nullptr;

    /// Only the coat reflects at the entry point; light below the surface is not reflected.
    Rgb eval(Vec3 wo, Vec3 wi) const {
        if (!(wo.z > 0 && wi.z > 0) || delta()) return Rgb(0.0f);
        if (refract_at_entry)
            return Rgb(coat(wo, wi) * interface_compensation(interface_albedo, wo));
        return Rgb(coat(wo, wi));
    }
    std::optional<BSDFSample> sample(Vec3 wo, float u1, Vec2 u2) const {
        if (!(wo.z > 0)) return std::nullopt;
        if (refract_at_entry) return interface_sample(wo, u1, u2);
        float p_coat = fresnel_dielectric(wo.z, eta);
        if (u1 < p_coat) {
            Vec3 wi = specular().sample(wo, u1 / p_coat, u2);
            if (!(wi.z > 0)) return std::nullopt;
            float pdf = p_coat * coat_pdf(wo, wi);
            if (!(pdf > 0)) return std::nullopt;
            return BSDFSample{wi, Rgb(coat(wo, wi) / pdf), pdf,
                              BxDFFlags::Reflection | BxDFFlags::Glossy};
        }
        Vec3 wi = sample_cosine_hemisphere(u2);
        float pdf = (1 - p_coat) * cosine_hemisphere_pdf(wi.z);
        if (!(pdf > 0)) return std::nullopt;
        // Transmitted energy 1 − F(cos θo) divided by the probability of choosing it.
        return BSDFSample{Vec3(wi.x, wi.y, -wi.z), Rgb(1.0f), pdf,
                          BxDFFlags::Transmission | BxDFFlags::Diffuse};
    }
    float pdf(Vec3 wo, Vec3 wi) const {
        if (!(wo.z > 0) || delta()) return 0.0f;
        if (refract_at_entry) return interface_pdf(ggx(), eta, wo, wi);
        float p_coat = fresnel_dielectric(wo.z, eta);
        if (wi.z > 0) return p_coat * coat_pdf(wo, wi);
        return (1 - p_coat) * cosine_hemisphere_pdf(-wi.z);
    }
    Rgb albedo_estimate() const { return albedo; }

  private:
    bool delta() const { return refract_at_entry && is_smooth_interface(roughness); }
    std::optional<BSDFSample> interface_sample(Vec3 wo, float u1, Vec2 u2) const {
        return to_bsdf_sample(sample_interface(roughness, eta, wo, u1, u2),
                              interface_compensation(interface_albedo, wo));
    }

    GGX ggx() const { return GGX{GGX::alpha_from_roughness(roughness)}; }
    CoatSpecular specular() const {
        // The exact boundary's interface reflects and refracts through one microfacet lobe.
        return CoatSpecular::from_roughness(roughness, broad_roughness,
                                            refract_at_entry ? 0.0f : broad_weight);
    }
    float coat(Vec3 wo, Vec3 wi) const { return specular().reflection(eta, wo, wi); }
    float coat_pdf(Vec3 wo, Vec3 wi) const { return specular().pdf(wo, wi); }
};

struct SubsurfaceExitBxDF {
    Rgb albedo{0.8f};  // ρ at the exit point: sets the internal-reflection series
    float eta = 1.4f;

    Rgb eval(Vec3, Vec3 wi) const {
        if (!(wi.z > 0)) return Rgb(0.0f);
        return scale() * ((1 - fresnel_dielectric(wi.z, eta)) * wi.z * kInvPi);
    }
    std::optional<BSDFSample> sample(Vec3, float, Vec2 u2) const {
        Vec3 wi = sample_cosine_hemisphere(u2);
        float pdf = cosine_hemisphere_pdf(wi.z);
        if (!(pdf > 0)) return std::nullopt;
        return BSDFSample{wi, scale() * (1 - fresnel_dielectric(wi.z, eta)), pdf,
                          BxDFFlags::Reflection | BxDFFlags::Diffuse};
    }
    float pdf(Vec3, Vec3 wi) const { return wi.z > 0 ? cosine_hemisphere_pdf(wi.z) : 0.0f; }
    Rgb albedo_estimate() const { return albedo; }

    /// 1 / (η² (1 − ρ F_dr,int)): light that reached the surface from inside, after the
    /// coat's internal reflections, compressed by η² on the way out.
    Rgb scale() const {
        float fdr_int = fresnel_diffuse_reflectance(1.0f / eta);
        Rgb rho = clamp(albedo, 0.0f, 1.0f);
        return Rgb(1.0f) / ((Rgb(1.0f) - rho * fdr_int) * (eta * eta));
    }
};

/// The exact boundary's interface seen from inside (wo.z < 0, local frame of the outward
/// normal): the walk samples it at every surface hit (reflection back into the medium,
/// refraction out of it) and next event estimation evaluates its transmission toward lights.
struct RefractiveExitBxDF {
    float roughness = 0.45f;
    float eta = 1.4f;
    Rgb albedo{0.8f};                                   // for the albedo AOV only
    const InterfaceAlbedo* interface_albedo = nullptr;  // energy compensation; null: none

    Rgb eval(Vec3 wo, Vec3 wi) const {
        if (is_smooth_interface(roughness)) return Rgb(0.0f);
        const float c = interface_compensation(interface_albedo, wo);
        if (wo.z * wi.z > 0) return Rgb(c * rough_interface_reflection(ggx(), eta, wo, wi));
        return Rgb(c * rough_transmission(ggx(), eta, wo, wi));
    }
    std::optional<BSDFSample> sample(Vec3 wo, float u1, Vec2 u2) const {
        if (!(wo.z < 0)) return std::nullopt;
        return to_bsdf_sample(sample_interface(roughness, eta, wo, u1, u2),
                              interface_compensation(interface_albedo, wo));
    }
    float pdf(Vec3 wo, Vec3 wi) const {
        if (!(wo.z < 0) || is_smooth_interface(roughness)) return 0.0f;
        return interface_pdf(ggx(), eta, wo, wi);
    }
    Rgb albedo_estimate() const { return albedo; }

  private:
    GGX ggx() const { return GGX{GGX::alpha_from_roughness(roughness)}; }
};

}  // namespace blanch
