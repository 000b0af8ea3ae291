// A light's emission spectrum (the job's `"spectrum"` key, docs/spectral.md): CIE D65, CIE
// illuminant A, or a measured table of (nm, value) pairs, linearly interpolated and zero
// outside it (an LED's band). Each is normalised to luminance Y = ∫ S ȳ dλ / ∫ ȳ dλ = 1, so a
// light's `"radiance"` sets its luminance and the spectrum its colour. Spectral mode samples
// the spectrum at the path's wavelengths; RGB mode uses its colour, the normalised spectrum
// through the CIE 1931 2° observer to linear sRGB, so both modes agree on a white surface.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/sampled_wavelengths.h"
#include "core/vec.h"

namespace blanch {

class EmissionSpectrum {
  public:
    enum class Kind { D65, IlluminantA, Table };

    static EmissionSpectrum d65() { return EmissionSpectrum(Kind::D65, {}); }
    static EmissionSpectrum illuminant_a() { return EmissionSpectrum(Kind::IlluminantA, {}); }
    /// A table of (nm, value): at least two rows, wavelengths strictly increasing within
    /// 300–900 nm, values finite and >= 0, some luminance within 360–830 nm. Throws
    /// std::invalid_argument saying which condition fails.
    static EmissionSpectrum table(std::vector<std::pair<float, float>> nm_value);

    Kind kind() const { return kind_; }
    /// The spectrum at λ, at luminance 1.
    float operator()(float lambda_nm) const;
    /// Its three lanes at a spectral path's wavelengths.
    Rgb at(const WavelengthSet<3>& w) const {
        return {(*this)(w.lambda_nm[0]), (*this)(w.lambda_nm[1]), (*this)(w.lambda_nm[2])};
    }
    /// Its colour in linear sRGB at luminance 1, what RGB mode emits. A narrow band can lie
    /// outside the sRGB gamut; its negative components are set to 0 (RGB mode cannot emit
    /// them), so its luminance is then a little above 1.
    Rgb linear_srgb() const { return srgb_; }
    /// The luminance of linear_srgb(): 1, or a little more for a clamped band.
    float linear_srgb_luminance() const { return srgb_luminance_; }

  private:
    EmissionSpectrum(Kind kind, std::vector<std::pair<float, float>> nm_value);
    float raw(float lambda_nm) const;  // before the normalisation
    Kind kind_;
    std::vector<std::pair<float, float>> table_;
    float scale_ = 1;  // 1 / Y of the raw spectrum
    Rgb srgb_;
    float srgb_luminance_ = 0;
};

}  // namespace blanch
