// Thickness-aware calibration of the random walk's albedo (docs/rendering.md, "Calibrated
// skin", "Thin parts").
//
// bsdf/coat_calibration.h picks the inner albedo ρ that a *semi-infinite* skin must have to
// reflect the photographed colour. The capture's light box lit real fingers from all sides, so
// the photographed colour of a thin part already holds the light that crossed it from the far
// side. A random walk through a finger of thickness d lit all round returns R(d) + T(d), more
// than the semi-infinite ρ, and the walk would count that translucency twice (+4 % red in a
// white furnace on the default hand, where the red diffusion length is several millimetres).
//
// The correction models a finger locally as a slab of the entry's thickness (EmbreeScene::
// thickness) lit by uniform diffuse light on both sides, with Kubelka–Munk's closed form:
//
//   a = (1 + R∞²) / (2 R∞),  b = (1 − R∞²) / (2 R∞),
//   R + T = (sinh x + b) / (a sinh x + b cosh x),      x = σ_tr d,
//
// which tends to R∞ for a thick slab and to 1 for a vanishing one. KM's decay rate b S is set
// to the diffusion theory's effective attenuation σ_tr = √(3 σa σt) of the walk's own medium
// (isotropic phase), so the slab is as many diffusion lengths thick as the walk sees it. The
// walk's albedo ρ' ≤ ρ is then the one whose slab returns ρ: R_slab+T_slab(ρ', d) = ρ, solved
// per channel by regula falsi (monotonic in ρ'). Thick parts (x > 20) are unchanged, so the
// thick-slab equivalence of the shader and subsurface modes holds exactly.
#pragma once
#include <cmath>

#include "bsdf/albedo_inversion.h"
#include "core/color.h"

namespace blanch {

/// Kubelka–Munk R + T of a slab lit by uniform diffuse light on both sides, for the
/// semi-infinite reflectance r_inf and x = σ_tr · thickness.
inline double km_slab_reflectance_plus_transmittance(double r_inf, double x) {
    if (!(r_inf > 0)) return 0.0;
    if (r_inf >= 1) return 1.0;  // no absorption: everything that enters leaves
    if (x > 20) return r_inf;    // e^-20: beyond float precision
    if (!(x > 0)) return 1.0;
    double a = (1 + r_inf * r_inf) / (2 * r_inf);
    double b = (1 - r_inf * r_inf) / (2 * r_inf);
    double sh = std::sinh(x), ch = std::cosh(x);
    return (sh + b) / (a * sh + b * ch);
}

/// The walk's effective attenuation σ_tr = √(3 σa σt) per metre, for diffuse albedo rho and
/// mean free path mfp_mm (the medium the integrator builds with the same inversion).
inline double walk_effective_attenuation(float rho, float mfp_mm, AlbedoInversion inversion) {
    ChannelCoefficients c = channel_coefficients_from_albedo(rho, mfp_mm, inversion);
    double st = c.sigma_t, sa = std::max(0.0, double(c.sigma_t) - double(c.sigma_s));
    return std::sqrt(3.0 * sa * st);
}

/// What a slab of walk albedo `walk_rho` (the medium the integrator builds from it) and
/// thickness_m returns when lit by uniform diffuse light on both sides: Kubelka–Munk's R + T.
/// It is the albedo the fast walk's exit lobe sums its internal reflections with: light the
/// coat reflects back in comes out again with the slab's return, not the half-space's. walk_rho
/// itself where the thickness is unknown (0) or the slab thick.
inline float slab_return_albedo(float walk_rho, float mfp_mm, float thickness_m,
                                AlbedoInversion inversion) {
    if (!(walk_rho > 0) || !(walk_rho < 1) || !(thickness_m > 0) || !std::isfinite(thickness_m))
        return walk_rho;
    double x = walk_effective_attenuation(walk_rho, mfp_mm, inversion) * thickness_m;
    return float(km_slab_reflectance_plus_transmittance(walk_rho, x));
}

/// The walk albedo that makes a slab of thickness_m, lit on both sides, return `rho` (the
/// semi-infinite calibrated albedo); rho itself where the slab is thick or thickness unknown.
/// Once per walk, so the root is found by the Illinois variant of regula falsi on
/// g(ρ') = R+T(ρ') − ρ over [0, ρ] (g(0) = −ρ, g(ρ) ≥ 0; R+T grows with ρ'): about 4
/// evaluations to 2e-5 of ρ where bisection took 24, at most 12.
inline float slab_calibrated_albedo(float rho, float mfp_mm, float thickness_m,
                                    AlbedoInversion inversion) {
    if (!(rho > 0) || !(rho < 1) || !(thickness_m > 0) || !std::isfinite(thickness_m)) return rho;
    auto g = [&](double r) {
        double x = walk_effective_attenuation(float(r), mfp_mm, inversion) * thickness_m;
        return km_slab_reflectance_plus_transmittance(r, x) - rho;
    };
    double a = 0, ga = -rho, b = rho, gb = g(rho);
    const double tol = 2e-5 * rho;
    if (!(gb > tol)) return rho;  // thick: the slab returns what a half-space does
    double r = b;
    int last = 0;  // which end the previous step replaced: Illinois halves the other's value
    for (int i = 0; i < 12; ++i) {
        r = (a * gb - b * ga) / (gb - ga);
        double gr = g(r);
        if (std::abs(gr) < tol) break;
        if (gr > 0) {
            b = r, gb = gr;
            if (last == 1) ga *= 0.5;
            last = 1;
        } else {
            a = r, ga = gr;
            if (last == -1) gb *= 0.5;
            last = -1;
        }
    }
    return float(r);
}

/// Per channel, of an albedo and the mean free paths: f(rho, mfp_mm, thickness_m, inversion).
template <class PerChannel>
inline Rgb slab_per_channel(PerChannel f, Rgb rho, Rgb mfp_mm, float thickness_m,
                            AlbedoInversion inversion) {
    Rgb out;
    for (int i = 0; i < 3; ++i) out[i] = f(rho[i], mfp_mm[i], thickness_m, inversion);
    return out;
}
inline Rgb slab_calibrated_albedo(Rgb rho, Rgb mfp_mm, float thickness_m,
                                  AlbedoInversion inversion) {
    float (*f)(float, float, float, AlbedoInversion) = slab_calibrated_albedo;
    return slab_per_channel(f, rho, mfp_mm, thickness_m, inversion);
}
inline Rgb slab_return_albedo(Rgb walk_rho, Rgb mfp_mm, float thickness_m,
                              AlbedoInversion inversion) {
    float (*f)(float, float, float, AlbedoInversion) = slab_return_albedo;
    return slab_per_channel(f, walk_rho, mfp_mm, thickness_m, inversion);
}

}  // namespace blanch
