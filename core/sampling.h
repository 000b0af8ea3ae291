// Warps from the unit square to common domains, with their densities (pbrt-v4 ch. A.5).
#pragma once
#include <cmath>

#include "core/vec.h"

namespace blanch {

/// Concentric map of the unit square to the unit disk (Shirley and Chiu 1997).
inline Vec2 sample_uniform_disk_concentric(Vec2 u) {
    float ox = 2 * u.x - 1, oy = 2 * u.y - 1;
    if (ox == 0 && oy == 0) return {0, 0};
    float r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = (kPi / 4) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2 - (kPi / 4) * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

/// Cosine-weighted hemisphere around +z; pdf = cos θ / π.
inline Vec3 sample_cosine_hemisphere(Vec2 u) {
    Vec2 d = sample_uniform_disk_concentric(u);
    float z = std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(float cos_theta) {
    return cos_theta * kInvPi;
}

/// Uniform direction on the unit sphere; pdf = 1 / 4π.
inline Vec3 sample_uniform_sphere(Vec2 u) {
    float z = 1 - 2 * u.x;
    float r = std::sqrt(std::max(0.0f, 1 - z * z));
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
constexpr float kUniformSpherePdf = 1.0f / (4.0f * kPi);

/// Uniform point on a triangle as barycentrics (b1, b2) (Heitz 2019 is not needed here).
inline Vec2 sample_uniform_triangle(Vec2 u) {
    float su = std::sqrt(u.x);
    return {1 - su, u.y * su};
}

/// Power heuristic with β = 2 (Veach 1997) for two strategies.
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    return a + b > 0 ? a / (a + b) : 0.0f;
}

}  // namespace blanch
