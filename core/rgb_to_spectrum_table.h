// The RGB → spectrum table the build generates (core/generator/, layout in
// core/rgb_to_spectrum_fit.h): defined in a source file written into the build tree.
#pragma once

namespace blanch {

/// Index of the cell (largest channel l, z, y, x) in the coefficient array (times 3 for c0).
constexpr long rgb_to_spectrum_cell(int res, int l, int zi, int yi, int xi) {
    return ((long(l) * res + zi) * res + yi) * res + xi;
}

extern const int kRgbToSpectrumResolution;
extern const float kRgbToSpectrumZNodes[];        // resolution
extern const float kRgbToSpectrumCoefficients[];  // 3 × res³ × 3

}  // namespace blanch
