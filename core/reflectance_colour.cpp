// Colour of a gridded reflectance under D65 (see reflectance_colour.h).
#include "core/reflectance_colour.h"

#include "core/cie_illuminants.h"
#include "core/xyz_srgb.h"

namespace blanch {

namespace {

std::array<std::array<double, 3>, kCieSamples> make_weights() {
    std::array<std::array<double, 3>, kCieSamples> weight{};
    double norm = 0;
    for (int i = 0; i < kCieSamples; ++i) {
        double w = (i == 0 || i == kCieSamples - 1) ? 0.5 : 1.0;
        norm += w * cie_1931_tabulated(i).y * cie_d65_tabulated(i);
    }
    for (int i = 0; i < kCieSamples; ++i) {
        double w = (i == 0 || i == kCieSamples - 1) ? 0.5 : 1.0;
        Rgb c = xyz_to_linear_srgb(cie_1931_tabulated(i) * float(w * cie_d65_tabulated(i) / norm));
        weight[i] = {double(c.x), double(c.y), double(c.z)};
    }
    return weight;
}

}  // namespace

const std::array<std::array<double, 3>, kCieSamples>& d65_reflectance_weights() {
    static const std::array<std::array<double, 3>, kCieSamples> weights = make_weights();
    return weights;
}

Rgb reflectance_colour_d65(const GridSpectrum& reflectance) {
    const auto& w = d65_reflectance_weights();
    double c[3] = {0, 0, 0};
    for (int i = 0; i < kCieSamples; ++i)
        for (int k = 0; k < 3; ++k) c[k] += reflectance[i] * w[i][k];
    return {float(c[0]), float(c[1]), float(c[2])};
}

}  // namespace blanch
