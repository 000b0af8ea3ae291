// The spectral film: a radiance spectrum sampled at a path's wavelengths to linear sRGB through
// the CIE 1931 2° observer, X = ∫ L x̄ dλ / ∫ ȳ dλ estimated by the lane average of
// L(λ) x̄(λ) / pdf(λ) (and Y, Z likewise), then XYZ → linear sRGB (IEC 61966-2-1). With
// illuminants normalised to Y = 1 (core/rgb_to_spectrum.h), a white reflector under D65 reads
// (1, 1, 1).
#pragma once
#include "core/cie_1931_observer.h"
#include "core/sampled_spectrum.h"
#include "core/sampled_wavelengths.h"
#include "core/xyz_srgb.h"

namespace blanch {

/// XYZ of radiance at N wavelengths (any type indexable by lane).
template <int N, class Lanes>
Vec3 lanes_to_xyz(const Lanes& radiance, const WavelengthSet<N>& w) {
    Vec3 xyz;
    for (int i = 0; i < N; ++i)
        if (w.pdf[i] > 0) xyz += cie_1931_xyz(w.lambda_nm[i]) * (radiance[i] / w.pdf[i]);
    return xyz * float(1.0 / (N * cie_1931_y_integral()));
}

inline Vec3 spectrum_to_xyz(const SampledSpectrum& radiance, const SampledWavelengths& w) {
    return lanes_to_xyz<kSpectrumLanes>(radiance, w);
}

inline Rgb spectrum_to_linear_srgb(const SampledSpectrum& radiance, const SampledWavelengths& w) {
    return xyz_to_linear_srgb(spectrum_to_xyz(radiance, w));
}

/// The same for three wavelengths carried in the lanes of an Rgb (the path integrator's
/// spectral mode): lane k is the radiance at w.lambda_nm[k].
inline Rgb lanes_to_linear_srgb(Rgb radiance, const WavelengthSet<3>& w) {
    return xyz_to_linear_srgb(lanes_to_xyz<3>(radiance, w));
}

}  // namespace blanch
