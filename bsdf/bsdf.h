// The BxDF interface, decided once for every BxDF in blanch:
//
//  * Everything is in the local shading frame: z is the shading normal (Frame::to_local).
//  * Both directions point AWAY from the surface: `wo` toward the viewer (the direction the
//    path came from, reversed), `wi` toward the light / next vertex.
//  * `eval(wo, wi)` returns f(wo, wi) * |cos θi|, i.e. it INCLUDES the cosine foreshortening
//    (Mitsuba 3's convention), so a sample's weight is simply eval / pdf.
//  * `pdf(wo, wi)` is the solid-angle density of `sample` producing wi.
//  * `sample(wo, u1, u2)` returns std::nullopt when no direction is produced (absorbed,
//    below the horizon); otherwise wi, pdf and weight = eval(wo, wi) / pdf(wo, wi).
//  * u1 picks a lobe, u2 the direction within it; both uniform in [0, 1).
//  * Reflection-only BxDFs return 0 from eval/pdf when wo and wi are on opposite sides.
//
// BxDFs are small value types; a material builds one per shading point on the stack (see
// bsdf/material.h), so the hot path allocates nothing.
#pragma once
#include <optional>

#include "core/vec.h"

namespace blanch {

struct BSDFSample {
    Vec3 wi;        // local frame, unit length
    Rgb weight;     // eval(wo, wi) / pdf
    float pdf = 0;  // solid angle
};

/// Local-frame helpers shared by BxDFs.
inline float cos_theta(Vec3 w) {
    return w.z;
}
inline float abs_cos_theta(Vec3 w) {
    return std::abs(w.z);
}
inline bool same_hemisphere(Vec3 a, Vec3 b) {
    return a.z * b.z > 0;
}

}  // namespace blanch
