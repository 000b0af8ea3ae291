// The CIE 1931 2° standard observer (CIE 015:2004): colour-matching functions x̄ ȳ z̄ at 5 nm
// from 360 to 830 nm, linearly interpolated in between and zero outside. A spectrum S(λ)
// has tristimulus values X = ∫ S x̄ dλ / ∫ ȳ dλ (and likewise Y, Z), so that S = 1 has Y = 1.
#pragma once
#include "core/vec.h"

namespace blanch {

constexpr float kCieFirstNm = 360;
constexpr float kCieLastNm = 830;
constexpr float kCieStepNm = 5;
constexpr int kCieSamples = 95;

/// x̄ ȳ z̄ at the table's i-th wavelength, 360 + 5 i nm.
Vec3 cie_1931_tabulated(int i);

/// x̄ ȳ z̄ at λ, linearly interpolated; zero outside 360–830 nm.
Vec3 cie_1931_xyz(float lambda_nm);

/// ∫ ȳ dλ over the table (the trapezoid rule on the 5 nm samples), in nm: the normaliser
/// that gives a constant spectrum of 1 a luminance Y of 1.
double cie_1931_y_integral();

}  // namespace blanch
