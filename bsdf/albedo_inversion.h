// Albedo inversion for the skin's random-walk subsurface mode: from the diffuse (multiple-
// scattering) albedo A the user sees and a mean free path per RGB channel to the scattering and
// extinction coefficients of an isotropic medium (docs/subsurface.md).
//
// Two published inversions, per channel:
//  * van de Hulst's approximation of the half-space albedo, inverted and fitted by Kulla and
//    Conty ("Revisiting Physically Based Shading at Imageworks", SIGGRAPH 2017 course; reprinted
//    as eq. 53.7 of d'Eon's "A Hitchhiker's Guide to Multiple Scattering", hence the names here):
//    s = 4.09712 + 4.20863 A − sqrt(9.59217 + 41.6808 A + 17.7126 A²), α = 1 − s², σt = 1/mfp.
//  * Chiang, Kutz and Burley 2016, "Practical and Controllable Subsurface Scattering for
//    Production Path Tracing" (Cycles before 2022): α = 1 − exp(A (−5.09406 + A (2.61188 −
//    4.31805 A))), σt = 1 / (d s) with s = 1.9 − A + 3.5 (A − 0.8)².
// Both are fits to the albedo of an index-matched semi-infinite medium under DIFFUSE
// (cosine-weighted) illumination. The van de Hulst / Kulla-Conty one is the default: against the
// exact half-space albedo (Chandrasekhar's H-function) and the walk's own slab test it is within
// 0.2 % for every A, whereas Chiang's falls 3.3 % short at A = 0.9
// (tests/renders/test_random_walk.cpp). It also keeps the job's `mfp_mm` literally a mean free path
// (σt = 1/mfp); Chiang's d is a profile width that shrinks the mean free path by s ∈ [1.03, 4.14].
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace blanch {

enum class AlbedoInversion {
    DEon,        // van de Hulst / Kulla-Conty 2017 (d'Eon's guide eq. 53.7); the default
    Chiang2016,  // Chiang, Kutz, Burley 2016
};

/// Per metre, per RGB channel; σa = σt − σs ≥ 0.
struct SubsurfaceCoefficients {
    Rgb sigma_s;
    Rgb sigma_t;
    Rgb sigma_a() const { return sigma_t - sigma_s; }
};

/// Albedos outside [0, 1] (and NaN, from a broken texture) are clamped into it.
inline float clamp_albedo(float A) {
    return A >= 0.0f ? std::min(A, 1.0f) : 0.0f;
}

/// The van de Hulst / Kulla-Conty single-scattering albedo α for diffuse albedo A (isotropic
/// phase, g = 0).
inline float single_scattering_albedo_deon(float A) {
    A = clamp_albedo(A);
    float s = 4.09712f + 4.20863f * A - std::sqrt(9.59217f + 41.6808f * A + 17.7126f * A * A);
    // At A = 1 float rounding can make s slightly negative; s² stays the right size anyway.
    return std::clamp(1.0f - s * s, 0.0f, 1.0f);
}

/// Chiang et al.'s single-scattering albedo α for diffuse albedo A.
inline float single_scattering_albedo_chiang(float A) {
    A = clamp_albedo(A);
    return std::clamp(1.0f - std::exp(A * (-5.09406f + A * (2.61188f - 4.31805f * A))), 0.0f, 1.0f);
}

/// Chiang et al.'s scale between the user's distance d and the mean free path: σt = 1/(d s).
inline float extinction_scale_chiang(float A) {
    A = clamp_albedo(A);
    return 1.9f - A + 3.5f * (A - 0.8f) * (A - 0.8f);
}

/// One channel's σs and σt per metre from its diffuse albedo and mean free path (mm).
struct ChannelCoefficients {
    float sigma_s, sigma_t;
};
inline ChannelCoefficients channel_coefficients_from_albedo(
    float albedo, float mfp_mm, AlbedoInversion inversion = AlbedoInversion::DEon) {
    // A zero or negative mean free path would give an infinite extinction: clamp it to a
    // micrometre, far below anything a skin job asks for.
    float mfp_m = std::max(mfp_mm, 1e-3f) * 1e-3f;
    float alpha, sigma_t;
    if (inversion == AlbedoInversion::Chiang2016) {
        alpha = single_scattering_albedo_chiang(albedo);
        sigma_t = 1.0f / (mfp_m * extinction_scale_chiang(albedo));
    } else {
        alpha = single_scattering_albedo_deon(albedo);
        sigma_t = 1.0f / mfp_m;
    }
    return {alpha * sigma_t, sigma_t};
}

/// σs and σt per metre from the diffuse albedo and the mean free path in millimetres.
inline SubsurfaceCoefficients coefficients_from_albedo(
    Rgb albedo, Rgb mfp_mm, AlbedoInversion inversion = AlbedoInversion::DEon) {
    SubsurfaceCoefficients c;
    for (int i = 0; i < 3; ++i) {
        ChannelCoefficients k = channel_coefficients_from_albedo(albedo[i], mfp_mm[i], inversion);
        c.sigma_s[i] = k.sigma_s;
        c.sigma_t[i] = k.sigma_t;
    }
    return c;
}

}  // namespace blanch
