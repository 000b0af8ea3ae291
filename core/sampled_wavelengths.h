// The wavelengths a spectral path carries, 360–830 nm, drawn by importance sampling of the
// visible range: pdf(λ) ∝ sech²(a (λ − λ0)) with a = 0.0072 /nm, λ0 = 538 nm (Radziszewski,
// Boryczko and Alda 2009, the density pbrt-v4 uses), normalised over [360, 830] nm and
// inverted in closed form through tanh. Four wavelengths per path: one uniform number u gives
// the hero wavelength and its three companions at u + k/4 (mod 1), each distributed by the
// pdf on its own, so the four-lane average of f(λ)/pdf(λ) estimates ∫ f dλ with the lanes
// stratified.
#pragma once
#include <cmath>

#include "core/sampled_spectrum.h"

namespace blanch {

constexpr float kLambdaMinNm = 360;
constexpr float kLambdaMaxNm = 830;

namespace visible_pdf {
constexpr double kA = 0.0072, kCentreNm = 538;
/// tanh at both ends of the range and the pdf's normaliser a / (tanh_hi − tanh_lo), once.
struct Constants {
    double tanh_lo, tanh_hi, scale;
};
inline const Constants& constants() {
    static const Constants c = [] {
        double lo = std::tanh(kA * (kLambdaMinNm - kCentreNm));
        double hi = std::tanh(kA * (kLambdaMaxNm - kCentreNm));
        return Constants{lo, hi, kA / (hi - lo)};
    }();
    return c;
}
}  // namespace visible_pdf

/// The density per nm of visible_wavelength(u); zero outside 360–830 nm.
inline float visible_wavelength_pdf(float lambda_nm) {
    using namespace visible_pdf;
    if (!(lambda_nm >= kLambdaMinNm && lambda_nm <= kLambdaMaxNm)) return 0;
    double c = std::cosh(kA * (lambda_nm - kCentreNm));
    return float(constants().scale / (c * c));
}

/// The wavelength at CDF value u ∈ [0, 1), and its density (sech² = 1 − tanh², so the pdf
/// needs no cosh).
inline float visible_wavelength(float u, float* pdf = nullptr) {
    using namespace visible_pdf;
    const Constants& k = constants();
    double t = k.tanh_lo + double(u) * (k.tanh_hi - k.tanh_lo);
    double lambda = kCentreNm + std::atanh(t) / kA;
    if (pdf) *pdf = float(k.scale * (1 - t * t));
    return float(std::fmin(std::fmax(lambda, kLambdaMinNm), kLambdaMaxNm));
}

/// N wavelengths a path carries and the density of each on its own (per nm).
template <int N>
struct WavelengthSet {
    std::array<float, N> lambda_nm{};
    std::array<float, N> pdf{};
};
using SampledWavelengths = WavelengthSet<kSpectrumLanes>;

/// The hero wavelength at u and its companions at u + k/N (mod 1). The spectral core's
/// SampledSpectrum has four lanes; the path integrator carries three in its RGB lanes
/// (docs/spectral.md).
template <int N = kSpectrumLanes>
WavelengthSet<N> sample_visible_wavelengths(float u) {
    WavelengthSet<N> w;
    for (int i = 0; i < N; ++i) {
        float ui = u + float(i) / N;
        if (ui >= 1) ui -= 1;
        w.lambda_nm[i] = visible_wavelength(ui, &w.pdf[i]);
    }
    return w;
}

}  // namespace blanch
