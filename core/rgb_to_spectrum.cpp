// The Jakob & Hanika 2019 table lookup: the largest channel picks the table, z = its value is
// found among the z nodes, x and y are the other channels over z, and the coefficients are
// interpolated trilinearly.
#include "core/rgb_to_spectrum.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rgb_to_spectrum_table.h"

namespace blanch {

SigmoidPolynomial rgb_to_sigmoid_polynomial(Rgb rgb) {
    rgb = clamp(rgb, 0.0f, 1.0f);
    if (rgb.x == rgb.y && rgb.y == rgb.z) {
        // s(c2) = v exactly: c2 = (v − 1/2) / √(v (1 − v)), ±∞ at black and white.
        float v = rgb.x;
        float c2 = (v == 0 || v == 1) ? (v == 0 ? -1 : 1) * std::numeric_limits<float>::infinity()
                                      : float((v - 0.5) / std::sqrt(double(v) * (1 - v)));
        return {0, 0, c2};
    }
    const int res = kRgbToSpectrumResolution;
    int l = 0;
    if (rgb[1] > rgb[l]) l = 1;
    if (rgb[2] > rgb[l]) l = 2;
    float z = rgb[l];
    float x = rgb[(l + 1) % 3] * (res - 1) / z, y = rgb[(l + 2) % 3] * (res - 1) / z;
    int xi = std::min(int(x), res - 2), yi = std::min(int(y), res - 2);
    const float* zn = kRgbToSpectrumZNodes;
    int zi = int(std::upper_bound(zn, zn + res, z) - zn) - 1;
    zi = std::clamp(zi, 0, res - 2);
    float tx = x - xi, ty = y - yi, tz = (z - zn[zi]) / (zn[zi + 1] - zn[zi]);
    float c[3] = {0, 0, 0};
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
                float w = (dz ? tz : 1 - tz) * (dy ? ty : 1 - ty) * (dx ? tx : 1 - tx);
                const float* k =
                    &kRgbToSpectrumCoefficients[3 * rgb_to_spectrum_cell(res, l, zi + dz, yi + dy,
                                                                         xi + dx)];
                for (int i = 0; i < 3; ++i) c[i] += w * k[i];
            }
    return {c[0], c[1], c[2]};
}

}  // namespace blanch
