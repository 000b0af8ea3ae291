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
//  * Every sample carries BxDFFlags saying which lobe made it (reflection / transmission,
//    diffuse / glossy / specular), as pbrt-v4's BSDFSample does. The integrator routes on the
//    flag (a transmission starts a random walk), never on which side of the geometric surface
//    wi happens to land: where shading and geometric normals differ the two can disagree, and
//    such samples are rejected (Mitsuba's rule: the geometric and shading sides must agree).
//
// BxDFs are small value types; a material builds one per shading point on the stack (see
// bsdf/material.h), so the hot path allocates nothing.
#pragma once
#include <optional>

#include "core/vec.h"

namespace blanch {

/// What kind of scattering a lobe (or a sample of it) does; combinable bits.
enum class BxDFFlags : unsigned {
    None = 0,
    Reflection = 1u << 0,    // wi on wo's side of the surface
    Transmission = 1u << 1,  // wi on the other side (into a medium)
    Diffuse = 1u << 2,
    Glossy = 1u << 3,
    Specular = 1u << 4,  // a delta lobe: no MIS against light sampling
};
constexpr BxDFFlags operator|(BxDFFlags a, BxDFFlags b) {
    return BxDFFlags(unsigned(a) | unsigned(b));
}
constexpr bool has_flag(BxDFFlags set, BxDFFlags bit) {
    return (unsigned(set) & unsigned(bit)) != 0;
}

struct BSDFSample {
    Vec3 wi;        // local frame, unit length
    Rgb weight;     // eval(wo, wi) / pdf
    float pdf = 0;  // solid angle
    BxDFFlags flags = BxDFFlags::Reflection | BxDFFlags::Diffuse;

    bool is_reflection() const { return has_flag(flags, BxDFFlags::Reflection); }
    bool is_transmission() const { return has_flag(flags, BxDFFlags::Transmission); }
    bool is_specular() const { return has_flag(flags, BxDFFlags::Specular); }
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
