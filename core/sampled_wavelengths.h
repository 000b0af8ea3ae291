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
inline double tanh_lo() {
    return std::tanh(kA * (kLambdaMinNm - kCentreNm));
}
inline double tanh_hi() {
    return std::tanh(kA * (kLambdaMaxNm - kCentreNm));
}
}  // namespace visible_pdf

/// The density per nm of visible_wavelength(u); zero outside 360–830 nm.
inline float visible_wavelength_pdf(float lambda_nm) {
    using namespace visible_pdf;
    if (!(lambda_nm >= kLambdaMinNm && lambda_nm <= kLambdaMaxNm)) return 0;
    double c = std::cosh(kA * (lambda_nm - kCentreNm));
    return float(kA / (tanh_hi() - tanh_lo()) / (c * c));
}

/// The wavelength at CDF value u ∈ [0, 1).
inline float visible_wavelength(float u) {
    using namespace visible_pdf;
    double t = tanh_lo() + double(u) * (tanh_hi() - tanh_lo());
    double lambda = kCentreNm + std::atanh(t) / kA;
    return float(std::fmin(std::fmax(lambda, kLambdaMinNm), kLambdaMaxNm));
}

struct SampledWavelengths {
    std::array<float, kSpectrumLanes> lambda_nm{};
    std::array<float, kSpectrumLanes> pdf{};  // per nm, of each lane on its own
};

/// The hero wavelength at u and its companions at u + k/4 (mod 1).
inline SampledWavelengths sample_visible_wavelengths(float u) {
    SampledWavelengths w;
    for (int i = 0; i < kSpectrumLanes; ++i) {
        float ui = u + float(i) / kSpectrumLanes;
        if (ui >= 1) ui -= 1;
        w.lambda_nm[i] = visible_wavelength(ui);
        w.pdf[i] = visible_wavelength_pdf(w.lambda_nm[i]);
    }
    return w;
}

}  // namespace blanch
