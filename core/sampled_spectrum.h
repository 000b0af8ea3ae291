// A spectral quantity at the few wavelengths a path carries (hero-wavelength sampling, Wilkie
// et al. 2014, as pbrt-v4 and Mitsuba 3 do): four values, one per wavelength of a
// SampledWavelengths, with lane-wise arithmetic. A small value type.
#pragma once
#include <array>
#include <cmath>

namespace blanch {

constexpr int kSpectrumLanes = 4;

struct SampledSpectrum {
    std::array<float, kSpectrumLanes> v{};

    constexpr SampledSpectrum() = default;
    explicit constexpr SampledSpectrum(float c) : v{c, c, c, c} {}
    constexpr float operator[](int i) const { return v[i]; }
    float& operator[](int i) { return v[i]; }

    SampledSpectrum& operator+=(const SampledSpectrum& b) {
        for (int i = 0; i < kSpectrumLanes; ++i) v[i] += b.v[i];
        return *this;
    }
    SampledSpectrum& operator*=(const SampledSpectrum& b) {
        for (int i = 0; i < kSpectrumLanes; ++i) v[i] *= b.v[i];
        return *this;
    }
    SampledSpectrum& operator*=(float s) {
        for (float& x : v) x *= s;
        return *this;
    }
    float average() const {
        float s = 0;
        for (float x : v) s += x;
        return s / kSpectrumLanes;
    }
    float max_value() const {
        float m = v[0];
        for (float x : v) m = x > m ? x : m;
        return m;
    }
    bool is_black() const {
        for (float x : v)
            if (x != 0) return false;
        return true;
    }
};

inline SampledSpectrum operator+(SampledSpectrum a, const SampledSpectrum& b) {
    return a += b;
}
inline SampledSpectrum operator*(SampledSpectrum a, const SampledSpectrum& b) {
    return a *= b;
}
inline SampledSpectrum operator*(SampledSpectrum a, float s) {
    return a *= s;
}
inline SampledSpectrum exp(const SampledSpectrum& a) {
    SampledSpectrum r;
    for (int i = 0; i < kSpectrumLanes; ++i) r.v[i] = std::exp(a.v[i]);
    return r;
}

}  // namespace blanch
