// The colour of a reflectance spectrum under D65: linear sRGB with white's Y = 1, by the
// trapezoid rule on the CIE observer's 5 nm grid (360–830 nm). Each grid wavelength's weight is
// x̄ȳz̄ · D65 through the sRGB matrix over ∫ ȳ D65; a reflectance of 1 gives (1, 1, 1) within
// 4e-4. The Jakob–Hanika fit (core/rgb_to_spectrum_fit.h) and the pigment prediction
// (renders/pigment_prediction.h) judge spectra with it.
#pragma once
#include <array>

#include "core/cie_1931_observer.h"
#include "core/vec.h"

namespace blanch {

using GridSpectrum = std::array<double, kCieSamples>;  // values at 360 + 5 i nm

/// Per grid wavelength, the linear sRGB a reflectance of 1 there contributes.
const std::array<std::array<double, 3>, kCieSamples>& d65_reflectance_weights();

/// The wavelength of grid sample i, nm.
constexpr double cie_grid_nm(int i) {
    return kCieFirstNm + kCieStepNm * i;
}

Rgb reflectance_colour_d65(const GridSpectrum& reflectance);

}  // namespace blanch
