// Lambertian (ideal diffuse) reflection: f = albedo / π. Two-sided: it reflects into
// whichever hemisphere wo lies in. Interface conventions in bsdf/bsdf.h; sampling is the
// cosine-weighted hemisphere (Malley's method, pbrt-v4 §9.2), so weight = albedo exactly.
#pragma once
#include <optional>

#include "bsdf/bsdf.h"
#include "core/sampling.h"

namespace blanch {

struct LambertBxDF {
    Rgb albedo{0.8f, 0.8f, 0.8f};

    /// f(wo, wi) |cos θi|.
    Rgb eval(Vec3 wo, Vec3 wi) const {
        if (!same_hemisphere(wo, wi)) return Rgb(0.0f);
        return albedo * (kInvPi * abs_cos_theta(wi));
    }

    std::optional<BSDFSample> sample(Vec3 wo, float /*u1*/, Vec2 u2) const {
        if (wo.z == 0) return std::nullopt;
        Vec3 wi = sample_cosine_hemisphere(u2);
        if (!(wi.z > 0)) return std::nullopt;  // on the rim: pdf 0
        float pdf = cosine_hemisphere_pdf(wi.z);
        if (wo.z < 0) wi.z = -wi.z;
        return BSDFSample{wi, albedo, pdf, BxDFFlags::Reflection | BxDFFlags::Diffuse};
    }

    float pdf(Vec3 wo, Vec3 wi) const {
        if (!same_hemisphere(wo, wi)) return 0.0f;
        return cosine_hemisphere_pdf(abs_cos_theta(wi));
    }

    /// Directional-hemispherical reflectance (the same for every wo).
    Rgb albedo_estimate() const { return albedo; }
};

}  // namespace blanch
