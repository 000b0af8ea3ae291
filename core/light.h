// The light interface used by next event estimation and by MIS on BSDF-sampled rays.
// Radiance in W m^-2 sr^-1 (linear RGB); pdfs are per unit solid angle at the receiver.
#pragma once
#include <optional>

#include "core/emission_spectrum.h"
#include "core/ray.h"
#include "core/vec.h"

namespace blanch {

struct LightSample {
    Rgb radiance;        // emitted radiance arriving along -wi
    Vec3 wi;             // unit direction from the receiver toward the light
    float dist = 0;      // distance to the sampled point (infinity for environment lights)
    float pdf = 0;       // solid angle; 1 for delta lights, whose `radiance` is then irradiance
    bool delta = false;  // point, spot, directional: no MIS with BSDF sampling
};

class Light {
  public:
    virtual ~Light() = default;
    /// Samples a direction toward the light from receiver point p.
    virtual std::optional<LightSample> sample(Vec3 p, Vec2 u) const = 0;
    /// Solid-angle pdf that sample(p, ...) returns direction wi (hitting the light at distance t).
    virtual float pdf(Vec3 p, Vec3 wi) const = 0;
    /// Finite lights: the nearest hit of a ray on the light, with its emitted radiance toward
    /// the ray origin (zero on the back of one-sided emitters).
    virtual bool intersect(const Ray&, float* /*t*/, Rgb* /*radiance*/) const { return false; }
    /// Infinite lights: radiance arriving from direction dir (escaped rays).
    virtual Rgb environment(Vec3 /*dir*/) const { return Rgb(0); }
    virtual bool is_infinite() const { return false; }
    /// The same radiance from every direction (a constant environment). BSDF sampling alone
    /// estimates such a light with no variance but visibility's, so the integrator leaves it
    /// out of next event estimation, where it would only take light picks from the others.
    virtual bool is_uniform() const { return false; }
    /// Approximate emitted power (W, luminance) for light selection; scene bounds let
    /// infinite lights estimate theirs.
    virtual float power(Vec3 scene_center, float scene_radius) const = 0;
    /// The emission's spectrum for spectral mode, its radiance's RGB then being the spectrum's
    /// colour times a luminance; null: the RGB radiance is lifted as an illuminant.
    virtual const EmissionSpectrum* spectrum() const { return nullptr; }
};

}  // namespace blanch
