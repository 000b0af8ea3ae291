// A light moved rigidly: x ↦ to + r (x − from). Every query is answered by the original light
// in its own frame (receiver and rays moved back, directions rotated back, sampled directions
// rotated forward); a rigid motion keeps distances, solid angles and pdfs, so this is exact
// for any light type, environment maps included. Used by turntables whose lights travel with
// the camera.
#pragma once
#include <memory>

#include "core/light.h"
#include "core/transform.h"

namespace blanch {

struct RigidMotion {
    Quat rotation;
    Vec3 from{0.0f}, to{0.0f};  // x ↦ to + rotation(x − from)
    Vec3 apply(Vec3 x) const { return to + rotation.rotate(x - from); }
    Vec3 apply_inverse(Vec3 x) const { return from + rotation.conjugate().rotate(x - to); }
};

class MovedLight final : public Light {
  public:
    MovedLight(std::shared_ptr<const Light> light, RigidMotion motion)
        : light_(std::move(light)), m_(motion) {}
    std::optional<LightSample> sample(Vec3 p, Vec2 u) const override {
        auto s = light_->sample(m_.apply_inverse(p), u);
        if (s) s->wi = m_.rotation.rotate(s->wi);
        return s;
    }
    float pdf(Vec3 p, Vec3 wi) const override { return light_->pdf(m_.apply_inverse(p), back(wi)); }
    bool intersect(const Ray& r, float* t, Rgb* radiance) const override {
        Ray local = r;
        local.o = m_.apply_inverse(r.o);
        local.d = back(r.d);
        return light_->intersect(local, t, radiance);
    }
    Rgb environment(Vec3 dir) const override { return light_->environment(back(dir)); }
    bool is_infinite() const override { return light_->is_infinite(); }
    bool is_uniform() const override { return light_->is_uniform(); }
    float power(Vec3 scene_center, float scene_radius) const override {
        return light_->power(m_.apply_inverse(scene_center), scene_radius);
    }

  private:
    Vec3 back(Vec3 d) const { return m_.rotation.conjugate().rotate(d); }
    std::shared_ptr<const Light> light_;
    RigidMotion m_;
};

}  // namespace blanch
