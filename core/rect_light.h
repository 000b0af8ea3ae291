// One-sided rectangular area light with uniform radiance. It emits from the side its normal
// points to; `size_m` spans the frame's s and t axes around the normal (core/frame.h).
// Sampled uniformly in the solid angle it subtends (core/spherical_rectangle.h), the default,
// or uniformly by area (pdf = d² / (cos θl A)), kept for comparison: both are unbiased; solid
// angle sampling removes the light's cosine and 1/d² from the estimator's variance, which
// matters for receivers near a large light. Far from the light those factors barely vary over
// it and the spherical rectangle's trigonometry would cost a quarter of the render for no
// gain (measured on the diffuse hand, docs/performance.md), so below an estimated solid angle
// of kAreaSamplingBelowSr the solid-angle mode samples by area too. The choice depends only
// on the receiver, so sample() and pdf() always agree on it.
#pragma once
#include <memory>

#include "core/frame.h"
#include "core/light.h"
#include "core/spherical_rectangle.h"

namespace blanch {

enum class RectSampling { SolidAngle, Area };

/// Receivers that see the light under less than this (estimated as A cos θc / d² to its
/// centre) sample it by area even in solid-angle mode.
constexpr float kAreaSamplingBelowSr = 0.1f;

class RectLight final : public Light {
  public:
    /// `spectrum`: the emission's spectrum in spectral mode (then `radiance` is its colour
    /// times a luminance, EmissionSpectrum::linear_srgb), or null.
    RectLight(Vec3 center, Vec3 normal, Vec2 size_m, Rgb radiance,
              RectSampling sampling = RectSampling::SolidAngle,
              std::shared_ptr<const EmissionSpectrum> spectrum = nullptr)
        : c_(center),
          frame_(Frame::from_normal(normalize(normal))),
          size_(size_m),
          L_(radiance),
          sampling_(sampling),
          spectrum_(std::move(spectrum)) {}
    const EmissionSpectrum* spectrum() const override { return spectrum_.get(); }
    std::optional<LightSample> sample(Vec3 p, Vec2 u) const override {
        if (!(dot(p - c_, frame_.n) > 0)) return std::nullopt;  // behind the emitting side
        double solid_angle = 0;
        Vec3 q;
        if (by_solid_angle(p)) {
            SphericalRectangle sr = spherical(p);
            solid_angle = sr.solid_angle();
            if (solid_angle >= kMinSphericalRectSolidAngle) q = sr.sample(u);
        }
        const bool by_area = !(solid_angle >= kMinSphericalRectSolidAngle);
        if (by_area)
            q = c_ + frame_.s * ((u.x - 0.5f) * size_.x) + frame_.t * ((u.y - 0.5f) * size_.y);
        Vec3 d = q - p;
        float d2 = dot(d, d);
        float dist = std::sqrt(d2);
        if (!(dist > 0)) return std::nullopt;
        Vec3 wi = d / dist;
        float cos_l = -dot(wi, frame_.n);
        if (cos_l <= 0) return std::nullopt;
        float pdf = by_area ? d2 / (cos_l * area()) : float(1.0 / solid_angle);
        return LightSample{L_, wi, dist, pdf};
    }
    float pdf(Vec3 p, Vec3 wi) const override {
        float t;
        Rgb L;
        if (!intersect(Ray{p, wi}, &t, &L)) return 0;
        if (by_solid_angle(p)) {
            double solid_angle = spherical(p).solid_angle();
            if (solid_angle >= kMinSphericalRectSolidAngle) return float(1.0 / solid_angle);
        }
        float cos_l = -dot(wi, frame_.n);
        return cos_l > 0 ? t * t / (cos_l * area()) : 0.0f;
    }
    bool intersect(const Ray& r, float* t, Rgb* radiance) const override {
        float dn = dot(r.d, frame_.n);
        if (dn >= 0) return false;  // parallel or hitting the back: the back does not emit
        float th = dot(c_ - r.o, frame_.n) / dn;
        if (!(th > r.tmin && th < r.tmax)) return false;
        Vec3 q = r.at(th) - c_;
        if (std::abs(dot(q, frame_.s)) > 0.5f * size_.x ||
            std::abs(dot(q, frame_.t)) > 0.5f * size_.y)
            return false;
        *t = th;
        *radiance = L_;
        return true;
    }
    float power(Vec3, float) const override { return kPi * area() * luminance(L_); }
    float area() const { return size_.x * size_.y; }
    RectSampling sampling() const { return sampling_; }

  private:
    bool by_solid_angle(Vec3 p) const {
        if (sampling_ != RectSampling::SolidAngle) return false;
        Vec3 d = p - c_;
        float d2 = dot(d, d);
        return area() * dot(d, frame_.n) > kAreaSamplingBelowSr * d2 * std::sqrt(d2);
    }
    SphericalRectangle spherical(Vec3 p) const {
        Vec3 ex = frame_.s * size_.x, ey = frame_.t * size_.y;
        return SphericalRectangle(p, c_ - 0.5f * ex - 0.5f * ey, ex, ey);
    }
    Vec3 c_;
    Frame frame_;
    Vec2 size_;
    Rgb L_;
    RectSampling sampling_;
    std::shared_ptr<const EmissionSpectrum> spectrum_;
};

}  // namespace blanch
