// Bump mapping and its shadow-terminator term.
// - The bumped normal is the normal of the displaced surface p + h n (Blinn 1978, "Simulation
//   of wrinkled surfaces"; pbrt-v4's BumpMap takes the same derivative): its tangents are
//   dp/du + (dh/du) n and dp/dv + (dh/dv) n, with dp/du, dp/dv projected into the plane of
//   the smooth shading normal n so that a flat height gives back n exactly. The term in dn/du
//   is dropped: h is a tenth of a millimetre on a finger of several millimetres' radius.
// - The shadowing term of Chiang, Li & Burley 2019, "Taming the shadow terminator" (SIGGRAPH
//   talk): a bumped normal tilted toward a light that the smooth surface barely faces lights
//   facets that the real bumps would shadow, and the terminator turns into a hard, faceted
//   line. With g = (n_s · ωi) / ((n_b · ωi)(n_s · n_b)) (n_s smooth, n_b bumped), the
//   BSDF is multiplied by 1 where g ≥ 1, 0 where g < 0, and -g³ + g² + g between (a microfacet
//   style masking term that is smooth at g = 1). It darkens only directions where the bumped
//   normal faces the light more than the smooth one; it is applied to reflection only, light
//   and BSDF sampling alike, so their MIS weights stay consistent.
#pragma once
#include <cmath>

#include "core/vec.h"

namespace blanch {

/// The normal of p + h n for the smooth unit normal n, position derivatives dpdu, dpdv and
/// height derivatives dhdu, dhdv (same length unit as p), on n's side. n when the tangents
/// are degenerate.
inline Vec3 bumped_normal(Vec3 n, Vec3 dpdu, Vec3 dpdv, float dhdu, float dhdv) {
    Vec3 tu = dpdu - n * dot(n, dpdu), tv = dpdv - n * dot(n, dpdv);
    Vec3 base = cross(tu, tv);
    float side = dot(base, n);
    if (!(std::abs(side) > 0)) return n;
    Vec3 b = cross(tu + n * dhdu, tv + n * dhdv);
    if (side < 0) b = -b;
    float l = length(b);
    return l > 0 ? b / l : n;
}

/// Chiang et al.'s shadowing factor in [0, 1] for light from (or toward) wi, unit, world.
inline float bump_shadowing(Vec3 n_smooth, Vec3 n_bump, Vec3 wi) {
    float cb = dot(n_bump, wi), cn = dot(n_smooth, n_bump);
    if (!(cb > 0) || !(cn > 0)) return 1.0f;  // the BSDF itself is zero or the frame degenerate
    float g = dot(n_smooth, wi) / (cb * cn);
    if (g >= 1) return 1.0f;
    if (!(g > 0)) return 0.0f;
    float g2 = g * g;
    return -g2 * g + g2 + g;
}

}  // namespace blanch
