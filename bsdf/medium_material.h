// `medium`: a homogeneous scattering medium inside a smooth or GGX-rough dielectric boundary
// (wax, silicone, marble, milk; or a published medium to check the random walk against), given
// by its coefficients: σs and σa per millimetre per RGB channel, the Henyey–Greenstein mean
// cosine g, the index of refraction and the interface's roughness. Light enters through the
// entry lobe of bsdf/subsurface_lobes.h and crosses the medium by the integrator's random walk
// (renders/random_walk.h), whose boundary is the job's `walk_boundary`: with `"exact"` the
// interface reflects and refracts as a dielectric (the reference); with `"fast"` the walk is
// index-matched and the exit lobe folds the boundary's internal reflections in with the
// medium's diffuse albedo (below).
//
// The diffuse albedo ρ, the fast exit lobe's and the albedo AOV's, is the half-space's under
// diffuse light for the similarity-reduced single-scattering albedo α' = σs (1 − g) /
// (σs (1 − g) + σa): the A whose d'Eon fit α(A) (bsdf/albedo_inversion.h) is α'.
#pragma once
#include <memory>

#include "bsdf/albedo_inversion.h"
#include "bsdf/material.h"
#include "bsdf/subsurface_lobes.h"

namespace blanch {

struct MediumParams {
    Rgb sigma_s_per_mm{1.0f};
    Rgb sigma_a_per_mm{0.01f};
    float ior = 1.4f;
    float roughness = 0;
    float g = 0;
};

/// The diffuse albedo A with single_scattering_albedo_deon(A) = alpha (bisection: the fit is
/// monotonic in A).
inline float diffuse_albedo_deon(float alpha) {
    float lo = 0, hi = 1;
    for (int i = 0; i < 40; ++i) {
        float mid = 0.5f * (lo + hi);
        (single_scattering_albedo_deon(mid) < alpha ? lo : hi) = mid;
    }
    return 0.5f * (lo + hi);
}

class MediumMaterial final : public Material {
  public:
    explicit MediumMaterial(const MediumParams& p)
        : interface_(
              std::make_shared<InterfaceAlbedo>(InterfaceAlbedo::compute(p.roughness, p.ior))) {
        entry_.interface_albedo = interface_.get();
        entry_.roughness = p.roughness;
        entry_.eta = p.ior;
        entry_.coefficients_given = true;
        entry_.g = p.g;
        for (int c = 0; c < 3; ++c) {
            float ss = p.sigma_s_per_mm[c], sa = p.sigma_a_per_mm[c], st = ss + sa;
            entry_.sigma_s[c] = ss * 1000;
            entry_.sigma_t[c] = st * 1000;
            entry_.mfp_mm[c] = st > 0 ? 1 / st : 1e6f;
            float reduced = ss * (1 - p.g);
            entry_.albedo[c] = reduced + sa > 0 ? diffuse_albedo_deon(reduced / (reduced + sa)) : 0;
        }
    }
    BxDF bxdf(const SurfaceHit&) const override { return entry_; }
    MaterialAovs aovs(const SurfaceHit&) const override {
        return {entry_.albedo, entry_.albedo, 0.0f, -1.0f};
    }
    bool has_subsurface() const override { return true; }
    BxDF subsurface_exit(const SurfaceHit&, const SubsurfaceEntryBxDF& entry) const override {
        return SubsurfaceExitBxDF{entry.albedo, entry.eta};
    }
    const SubsurfaceEntryBxDF& entry() const { return entry_; }

  private:
    std::shared_ptr<const InterfaceAlbedo> interface_;  // the exact walk's boundary compensation
    SubsurfaceEntryBxDF entry_;
};

}  // namespace blanch
