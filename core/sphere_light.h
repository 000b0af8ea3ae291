// Spherical area light with uniform radiance, sampled by the cone it subtends at the receiver
// (pbrt-v4 Sphere::Sample with a reference point).
#pragma once
#include <memory>

#include "core/frame.h"
#include "core/light.h"

namespace blanch {

class SphereLight final : public Light {
  public:
    /// `spectrum` as for RectLight.
    SphereLight(Vec3 center, float radius_m, Rgb radiance,
                std::shared_ptr<const EmissionSpectrum> spectrum = nullptr)
        : c_(center), r_(radius_m), L_(radiance), spectrum_(std::move(spectrum)) {}
    const EmissionSpectrum* spectrum() const override { return spectrum_.get(); }
    std::optional<LightSample> sample(Vec3 p, Vec2 u) const override {
        Vec3 to_c = c_ - p;
        float d2 = dot(to_c, to_c);
        if (d2 <= r_ * r_) return std::nullopt;  // receivers inside the light see no sample
        float d = std::sqrt(d2);
        float sin2_max = r_ * r_ / d2;
        float cos_max = std::sqrt(std::max(0.0f, 1 - sin2_max));
        float cos_t = 1 - u.x * (1 - cos_max);
        float sin_t = std::sqrt(std::max(0.0f, 1 - cos_t * cos_t));
        float phi = 2 * kPi * u.y;
        Frame f = Frame::from_normal(to_c / d);
        Vec3 wi = f.to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t});
        float t;
        Rgb L;
        if (!intersect(Ray{p, wi}, &t, &L)) t = d * cos_t;  // grazing: numerically at the rim
        return LightSample{L_, wi, t, 1.0f / (2 * kPi * (1 - cos_max))};
    }
    float pdf(Vec3 p, Vec3 wi) const override {
        Vec3 to_c = c_ - p;
        float d2 = dot(to_c, to_c);
        if (d2 <= r_ * r_) return 0;
        float cos_max = std::sqrt(std::max(0.0f, 1 - r_ * r_ / d2));
        if (dot(wi, to_c) < cos_max * std::sqrt(d2)) return 0;
        return 1.0f / (2 * kPi * (1 - cos_max));
    }
    bool intersect(const Ray& r, float* t, Rgb* radiance) const override {
        Vec3 oc = r.o - c_;
        float b = dot(oc, r.d);
        float cc = dot(oc, oc) - r_ * r_;
        float disc = b * b - cc;
        if (disc < 0) return false;
        float s = std::sqrt(disc);
        float t0 = -b - s, t1 = -b + s;
        float th = t0 > r.tmin ? t0 : t1;
        if (!(th > r.tmin && th < r.tmax)) return false;
        *t = th;
        *radiance = L_;
        return true;
    }
    float power(Vec3, float) const override { return 4 * kPi * kPi * r_ * r_ * luminance(L_); }

  private:
    Vec3 c_;
    float r_;
    Rgb L_;
    std::shared_ptr<const EmissionSpectrum> spectrum_;
};

}  // namespace blanch
