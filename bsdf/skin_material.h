// `skin`: the paper's hemoglobin model on a coated diffuse skin (section 5, Figure 10).
// At a hit with texture coordinates uv:
//   base = base(uv), stia = stia(uv), U = eigen(stia.st), y = y[stia.i], dq = y·U,
//   α = −ln(base) + dq σh, c = clamp(exp(−α), 0, 1), albedo = mix(base, c, stia.a).
// Modes:
//   naive       the base texture only (the paper's baseline in Figure 11);
//   shader      the Figure 10 albedo on the diffuse base under a rough dielectric coat;
//   subsurface  the same albedo drives a random walk under the coat (bsdf/random_walk.h),
//               with σs, σt from the albedo and the mean free path (bsdf/albedo_inversion.h).
// The per-finger coefficients y are evaluated from the forces once per frame, not per hit.
#pragma once
#include <array>
#include <memory>

#include "bsdf/coated_diffuse.h"
#include "bsdf/material.h"
#include "bsdf/subsurface_lobes.h"
#include "core/texture.h"

namespace blanch {

enum class SkinMode { Naive, Shader, Subsurface };

/// Textures and pigment shared by every frame of a job.
struct SkinTextures {
    Texture base;   // linear RGB albedo on the hand's UV atlas (with the zero-force image pasted)
    Texture stia;   // 4 channels: s, t (into the eigen textures), finger index, alpha
    Texture eigen;  // 4 channels: U0..U3 over the model image
    Rgb sigma_h{0.19f, 0.77f, 0.61f};
};

constexpr int kFingers = 5;  // 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky
using FingerCoefficients = std::array<std::array<float, 4>, kFingers>;

struct SkinParams {
    SkinMode mode = SkinMode::Shader;
    float roughness = 0.45f;
    float ior = 1.4f;
    Rgb mfp_mm{1.0f, 0.35f, 0.2f};
};

/// The model evaluated at one point of the skin.
struct SkinSample {
    Rgb base;           // base(uv)
    Rgb shader_albedo;  // the Figure 10 result
    float dq = 0;       // y·U, 0 outside fingertips
    int finger = -1;    // stia.i where stia.a > 0, else -1
};

class SkinMaterial final : public Material {
  public:
    SkinMaterial(std::shared_ptr<const SkinTextures> tex, const FingerCoefficients& y,
                 const SkinParams& p)
        : tex_(std::move(tex)), y_(y), p_(p) {}

    SkinSample evaluate(Vec2 uv) const;
    /// The albedo the mode shades with: base for naive, the Figure 10 albedo otherwise.
    Rgb albedo(Vec2 uv) const {
        SkinSample s = evaluate(uv);
        return p_.mode == SkinMode::Naive ? s.base : s.shader_albedo;
    }

    BxDF bxdf(const SurfaceHit& hit) const override;
    MaterialAovs aovs(const SurfaceHit& hit) const override;
    bool has_subsurface() const override { return p_.mode == SkinMode::Subsurface; }
    BxDF subsurface_exit(const SurfaceHit& hit, const SubsurfaceEntryBxDF& entry) const override;

  private:
    std::shared_ptr<const SkinTextures> tex_;
    FingerCoefficients y_;
    SkinParams p_;
};

}  // namespace blanch
