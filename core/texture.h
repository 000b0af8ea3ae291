// Bilinear RGB texture lookup in glTF's uv convention (v = 0 at the top row of the image,
// which is row 0 of core/image.h). Addressing beyond the outer texel centres: Repeat wraps to
// the opposite edge (glTF's default sampler, for tiling images); ClampToEdge holds the edge
// texel, for images that are a frame rather than a tile (the skin's stia atlas and eigen
// textures: a lookup at the fingertip's edge must not read the knuckle's row).
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/image.h"

namespace blanch {

enum class TextureWrap { Repeat, ClampToEdge };

class Texture {
  public:
    Texture() = default;
    explicit Texture(std::shared_ptr<const Image> img, TextureWrap wrap = TextureWrap::Repeat)
        : img_(std::move(img)), wrap_(wrap) {}
    TextureWrap wrap_mode() const { return wrap_; }
    bool valid() const { return img_ && !img_->empty(); }
    int channels() const { return img_ ? img_->channels : 0; }
    const Image& image() const { return *img_; }

    /// Channel c (bilinear) at uv; texel centres at (i + 0.5) / size.
    float sample(Vec2 uv, int c) const {
        float w[4];
        int i[4];
        taps(uv, w, i);
        const float* p = img_->pixels.data();
        int nc = img_->channels;
        return w[0] * p[i[0] * nc + c] + w[1] * p[i[1] * nc + c] + w[2] * p[i[2] * nc + c] +
               w[3] * p[i[3] * nc + c];
    }
    Rgb sample_rgb(Vec2 uv) const {
        if (img_->channels < 3) return Rgb(sample(uv, 0));
        return {sample(uv, 0), sample(uv, 1), sample(uv, 2)};
    }

  private:
    void taps(Vec2 uv, float* w, int* idx) const {
        int W = img_->width, H = img_->height;
        float x = uv.x * float(W) - 0.5f, y = uv.y * float(H) - 0.5f;
        float fx = std::floor(x), fy = std::floor(y);
        float tx = x - fx, ty = y - fy;
        int x0 = address(int(fx), W), x1 = address(int(fx) + 1, W), y0 = address(int(fy), H),
            y1 = address(int(fy) + 1, H);
        w[0] = (1 - tx) * (1 - ty);
        w[1] = tx * (1 - ty);
        w[2] = (1 - tx) * ty;
        w[3] = tx * ty;
        idx[0] = y0 * W + x0;
        idx[1] = y0 * W + x1;
        idx[2] = y1 * W + x0;
        idx[3] = y1 * W + x1;
    }
    int address(int i, int n) const {
        if (wrap_ == TextureWrap::ClampToEdge) return std::clamp(i, 0, n - 1);
        int m = i % n;
        return m < 0 ? m + n : m;
    }
    std::shared_ptr<const Image> img_;
    TextureWrap wrap_ = TextureWrap::Repeat;
};

}  // namespace blanch
