// Infinite environment light: a constant radiance, or a lat-long (equirectangular) map times
// a scale, importance-sampled by luminance x sin(theta) (pbrt-v4 ImageInfiniteLight).
// Direction convention (Y up): theta = acos(d.y), phi = atan2(d.x, -d.z);
// u = phi / 2pi + 0.5, v = theta / pi, with v = 0 the top row of the image.
#pragma once
#include <memory>

#include "core/distribution.h"
#include "core/image.h"
#include "core/light.h"

namespace blanch {

class EnvironmentLight final : public Light {
  public:
    /// Constant radiance from every direction.
    explicit EnvironmentLight(Rgb radiance);
    /// Lat-long map (linear RGB) times `scale`.
    EnvironmentLight(std::shared_ptr<const Image> map, Rgb scale);

    std::optional<LightSample> sample(Vec3 p, Vec2 u) const override;
    float pdf(Vec3 p, Vec3 wi) const override;
    Rgb environment(Vec3 dir) const override;
    bool is_infinite() const override { return true; }
    bool is_uniform() const override { return !map_; }
    float power(Vec3 scene_center, float scene_radius) const override;

    static Vec2 direction_to_uv(Vec3 d);
    static Vec3 uv_to_direction(Vec2 uv);

  private:
    Rgb lookup(Vec2 uv) const;
    Rgb constant_;
    std::shared_ptr<const Image> map_;
    Rgb scale_{1, 1, 1};
    Distribution2D dist_;
    Rgb average_;
};

}  // namespace blanch
