// F_dr(η) = 2 ∫₀¹ F(μ) μ dμ by Simpson's rule on 20 000 panels from the exact Fresnel equations
// (fresnel_dielectric, itself checked against them in tests/bsdf/test_fresnel.cpp): a reference
// independent of the d'Eon-Irving fit the lobes use and of the calibration's own integration.
#pragma once
#include "bsdf/fresnel.h"

namespace blanch::testing {

inline double fresnel_diffuse_reflectance_by_quadrature(double eta) {
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        double mu = double(i) / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * fresnel_dielectric(float(mu), float(eta)) * mu;
    }
    return 2 * sum / (3.0 * n);
}

}  // namespace blanch::testing
