// Jakob & Hanika 2019, "A Low-Dimensional Function Space for Efficient Spectral Upsampling":
// a smooth reflectance spectrum S(λ) = s(c0 t² + c1 t + c2) with t = (λ − 360 nm) / 470 nm
// over the rendered range and the sigmoid s(x) = 1/2 + x / (2 √(1 + x²)), which stays in
// (0, 1) for any coefficients (and reaches 0 or 1 at x = ∓∞, a constant black or white).
#pragma once
#include <cmath>

#include "core/sampled_wavelengths.h"

namespace blanch {

inline double sigmoid_of_polynomial(double x) {
    if (std::isinf(x)) return x > 0 ? 1 : 0;
    return 0.5 + x / (2 * std::sqrt(1 + x * x));
}

/// t over the rendered range, 0 at 360 nm and 1 at 830 nm.
constexpr double sigmoid_polynomial_t(double lambda_nm) {
    return (lambda_nm - kLambdaMinNm) / (kLambdaMaxNm - kLambdaMinNm);
}

struct SigmoidPolynomial {
    float c0 = 0, c1 = 0, c2 = 0;

    float operator()(float lambda_nm) const {
        double t = sigmoid_polynomial_t(lambda_nm);
        return float(sigmoid_of_polynomial((double(c0) * t + c1) * t + c2));
    }
};

}  // namespace blanch
