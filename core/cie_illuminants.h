// CIE standard illuminants as relative spectral power (100 at 560 nm): D65, average
// daylight, tabulated at 5 nm over 360–830 nm (CIE S 014-2, CIE 015:2004 Table T.1); and A,
// the incandescent lamp, a Planckian radiator given by its defining formula (CIE 015:2004).
#pragma once

namespace blanch {

/// D65 at λ, linearly interpolated between the 5 nm samples; zero outside 360–830 nm.
float cie_d65(float lambda_nm);

/// D65 at the table's i-th wavelength, 360 + 5 i nm (the same grid as the observer).
float cie_d65_tabulated(int i);

/// Illuminant A at λ (any λ > 0).
float cie_illuminant_a(float lambda_nm);

/// D65 and A scaled so that their luminance Y = ∫ S ȳ dλ / ∫ ȳ dλ is 1 (the observer's
/// trapezoid rule on its 5 nm grid): the spectra of a light whose RGB is white.
float cie_d65_unit_luminance(float lambda_nm);
float cie_illuminant_a_unit_luminance(float lambda_nm);

}  // namespace blanch
