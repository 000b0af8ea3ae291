// Light emission spectra; see emission_spectrum.h. The normalisation and the colour integrate
// against the observer at 1 nm, fine enough for a band a few nm wide.
#include "core/emission_spectrum.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/cie_1931_observer.h"
#include "core/cie_illuminants.h"
#include "core/xyz_srgb.h"

namespace blanch {

EmissionSpectrum EmissionSpectrum::table(std::vector<std::pair<float, float>> nm_value) {
    if (nm_value.size() < 2)
        throw std::invalid_argument("a spectrum table needs at least two [nm, value] rows");
    for (size_t i = 0; i < nm_value.size(); ++i) {
        const auto [nm, v] = nm_value[i];
        if (!(nm >= 300 && nm <= 900))
            throw std::invalid_argument("wavelengths must be within 300-900 nm");
        if (i > 0 && !(nm > nm_value[i - 1].first))
            throw std::invalid_argument("wavelengths must increase from row to row");
        if (!(v >= 0) || !std::isfinite(v))
            throw std::invalid_argument("values must be finite and >= 0");
    }
    EmissionSpectrum s(Kind::Table, std::move(nm_value));
    if (!(s.scale_ > 0) || !std::isfinite(s.scale_))
        throw std::invalid_argument("the spectrum has no luminance within 360-830 nm");
    return s;
}

EmissionSpectrum::EmissionSpectrum(Kind kind, std::vector<std::pair<float, float>> nm_value)
    : kind_(kind), table_(std::move(nm_value)) {
    // Trapezoid rule at 1 nm: X, Y, Z of the raw spectrum and ∫ ȳ dλ.
    double x = 0, y = 0, z = 0, ybar = 0;
    for (int nm = int(kCieFirstNm); nm <= int(kCieLastNm); ++nm) {
        const double w = nm == int(kCieFirstNm) || nm == int(kCieLastNm) ? 0.5 : 1.0;
        const Vec3 cmf = cie_1931_xyz(float(nm));
        const double s = raw(float(nm)) * w;
        x += cmf.x * s, y += cmf.y * s, z += cmf.z * s, ybar += cmf.y * w;
    }
    scale_ = y > 0 ? float(ybar / y) : 0.0f;
    const Rgb c = y > 0 ? xyz_to_linear_srgb(Vec3(float(x / y), 1.0f, float(z / y))) : Rgb(0.0f);
    srgb_ = Rgb(std::max(c.x, 0.0f), std::max(c.y, 0.0f), std::max(c.z, 0.0f));
    srgb_luminance_ = luminance(srgb_);
}

float EmissionSpectrum::raw(float lambda_nm) const {
    switch (kind_) {
        case Kind::D65:
            return cie_d65(lambda_nm);
        case Kind::IlluminantA:
            return cie_illuminant_a(lambda_nm);
        case Kind::Table:
            break;
    }
    if (!(lambda_nm >= table_.front().first && lambda_nm <= table_.back().first)) return 0;
    auto hi =
        std::lower_bound(table_.begin(), table_.end(), lambda_nm,
                         [](const std::pair<float, float>& r, float l) { return r.first < l; });
    if (hi == table_.begin()) return hi->second;
    auto lo = hi - 1;
    const float t = (lambda_nm - lo->first) / (hi->first - lo->first);
    return lo->second + t * (hi->second - lo->second);
}

float EmissionSpectrum::operator()(float lambda_nm) const {
    return raw(lambda_nm) * scale_;
}

}  // namespace blanch
