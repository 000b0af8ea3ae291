// A BxDF's RGB colours lifted to the three wavelengths a spectral path carries in its RGB lanes
// (the path integrator's spectral mode, docs/spectral.md): albedos by Jakob & Hanika's
// reflectance spectra, mean free paths and extinction as unbounded spectra, a medium's
// single-scattering albedo σs/σt as a reflectance (so σs ≤ σt at every wavelength). The BxDFs'
// code is lane-wise, so after the lift each lane is the BxDF at its wavelength. The skin
// material's colours are lifted like any other RGB input: the chromophore skin is
// docs/skin-physics.md's, not this.
#pragma once
#include <type_traits>

#include "bsdf/bxdf.h"
#include "core/rgb_to_spectrum.h"

namespace blanch {

inline void lift_to_wavelengths(BxDF& bxdf, const WavelengthSet<3>& w) {
    std::visit(
        [&](auto& b) {
            using T = std::decay_t<decltype(b)>;
            if constexpr (std::is_same_v<T, CoatedDiffuseBxDF>) {
                b.base_albedo = albedo_at_wavelengths(b.base_albedo, w);
            } else if constexpr (std::is_same_v<T, SubsurfaceEntryBxDF>) {
                b.albedo = albedo_at_wavelengths(b.albedo, w);
                b.mfp_mm = unbounded_at_wavelengths(b.mfp_mm, w);
                if (b.coefficients_given) {
                    Rgb single = b.sigma_s / max(b.sigma_t, Rgb(1e-30f));
                    b.sigma_t = unbounded_at_wavelengths(b.sigma_t, w);
                    b.sigma_s = albedo_at_wavelengths(single, w) * b.sigma_t;
                }
            } else {
                b.albedo = albedo_at_wavelengths(b.albedo, w);
            }
        },
        bxdf);
}

}  // namespace blanch
