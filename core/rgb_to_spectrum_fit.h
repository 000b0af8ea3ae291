// The optimisation behind Jakob & Hanika 2019's RGB → spectrum table: for a target linear sRGB
// reflectance, the sigmoid polynomial (core/sigmoid_polynomial.h) whose colour under D65
// through the CIE 1931 observer (on the observer's 5 nm grid, trapezoid rule) equals it,
// by Levenberg–Marquardt on the three coefficients with the analytic Jacobian; and the table
// over the RGB cube that the build generates with it (core/generator/).
//
// The table follows the paper's layout: for each largest channel l, a res³ grid over
// (z, x, y) where z = rgb[l] on nodes that cluster near 0 and 1 (smoothstep of smoothstep)
// and x, y = the other two channels divided by z, uniform on [0, 1]. Fits run along z from
// z = 1/5 outwards, each starting from its neighbour's solution (the paper's continuation).
#pragma once
#include <vector>

#include "core/rgb_to_spectrum_table.h"
#include "core/sigmoid_polynomial.h"
#include "core/vec.h"

namespace blanch {

/// The colour of a sigmoid-polynomial reflectance under D65 (Y of white = 1), linear sRGB.
Rgb sigmoid_polynomial_to_linear_srgb(const SigmoidPolynomial& p);

struct SpectrumFit {
    SigmoidPolynomial poly;
    double residual = 0;  // largest |Δ| of the three channels, linear sRGB
    int iterations = 0;
};

/// The sigmoid polynomial whose colour is `target` (linear sRGB in [0, 1]), from `start`.
SpectrumFit fit_sigmoid_polynomial(Rgb target, SigmoidPolynomial start, int max_iterations = 200);

/// res z nodes on [0, 1]: smoothstep(smoothstep(k / (res − 1))).
std::vector<float> rgb_to_spectrum_z_nodes(int res);

struct RgbToSpectrumTableData {
    int resolution = 0;
    std::vector<float> z_nodes;       // res
    std::vector<float> coefficients;  // 3 × res (z) × res (y) × res (x) × 3 (c0, c1, c2)
    double worst_residual = 0;        // the largest fit residual over the grid
};

RgbToSpectrumTableData build_rgb_to_spectrum_table(int resolution);

}  // namespace blanch
