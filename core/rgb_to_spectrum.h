// RGB inputs lifted to spectra for spectral rendering, by Jakob & Hanika 2019's table
// (core/rgb_to_spectrum_fit.h, generated at build time): trilinear interpolation of the
// sigmoid-polynomial coefficients over the cell of the linear sRGB colour. Greys are exact
// (a constant spectrum, c0 = c1 = 0). Three kinds, as pbrt-v4 has them:
//  * albedo: a reflectance in [0, 1]³, clamped;
//  * unbounded: any non-negative colour, as scale × spectrum of colour / scale with
//    scale = 2 · max, which keeps the fit in the table's smooth middle;
//  * illuminant: unbounded × D65 scaled to Y = 1, so that an emitter of RGB (1, 1, 1) seen
//    through the spectral film reads (1, 1, 1).
#pragma once
#include "core/cie_illuminants.h"
#include "core/sampled_spectrum.h"
#include "core/sampled_wavelengths.h"
#include "core/sigmoid_polynomial.h"
#include "core/vec.h"

namespace blanch {

/// The table's sigmoid polynomial for a linear sRGB reflectance (clamped to [0, 1]).
SigmoidPolynomial rgb_to_sigmoid_polynomial(Rgb rgb);

struct RgbAlbedoSpectrum {
    SigmoidPolynomial poly;

    explicit RgbAlbedoSpectrum(Rgb rgb) : poly(rgb_to_sigmoid_polynomial(rgb)) {}
    float operator()(float lambda_nm) const { return poly(lambda_nm); }
    SampledSpectrum sample(const SampledWavelengths& w) const {
        SampledSpectrum s;
        for (int i = 0; i < kSpectrumLanes; ++i) s[i] = poly(w.lambda_nm[i]);
        return s;
    }
};

struct RgbUnboundedSpectrum {
    float scale = 0;
    SigmoidPolynomial poly;

    explicit RgbUnboundedSpectrum(Rgb rgb) {
        float m = max_component(rgb);
        scale = m > 0 ? 2 * m : 0;
        poly = rgb_to_sigmoid_polynomial(scale > 0 ? rgb / scale : Rgb{});
    }
    float operator()(float lambda_nm) const { return scale * poly(lambda_nm); }
};

struct RgbIlluminantSpectrum {
    RgbUnboundedSpectrum colour;

    explicit RgbIlluminantSpectrum(Rgb rgb) : colour(rgb) {}
    float operator()(float lambda_nm) const {
        return colour(lambda_nm) * cie_d65_unit_luminance(lambda_nm);
    }
    SampledSpectrum sample(const SampledWavelengths& w) const {
        SampledSpectrum s;
        for (int i = 0; i < kSpectrumLanes; ++i) s[i] = (*this)(w.lambda_nm[i]);
        return s;
    }
};

/// An RGB reflectance and an RGB emission at the three wavelengths of a spectral path, one
/// per lane (the path integrator's spectral mode).
inline Rgb albedo_at_wavelengths(Rgb rgb, const WavelengthSet<3>& w) {
    RgbAlbedoSpectrum s(rgb);
    return {s(w.lambda_nm[0]), s(w.lambda_nm[1]), s(w.lambda_nm[2])};
}
inline Rgb emission_at_wavelengths(Rgb rgb, const WavelengthSet<3>& w) {
    if (is_black(rgb)) return rgb;
    if (rgb.x == rgb.y && rgb.y == rgb.z)  // grey: D65 at Y = rgb, no table lookup
        return Rgb{cie_d65_unit_luminance(w.lambda_nm[0]), cie_d65_unit_luminance(w.lambda_nm[1]),
                   cie_d65_unit_luminance(w.lambda_nm[2])} *
               rgb.x;
    RgbIlluminantSpectrum s(rgb);
    return {s(w.lambda_nm[0]), s(w.lambda_nm[1]), s(w.lambda_nm[2])};
}
/// A non-negative colour that is neither (a mean free path, a coefficient): unbounded.
inline Rgb unbounded_at_wavelengths(Rgb rgb, const WavelengthSet<3>& w) {
    RgbUnboundedSpectrum s(rgb);
    return {s(w.lambda_nm[0]), s(w.lambda_nm[1]), s(w.lambda_nm[2])};
}

}  // namespace blanch
