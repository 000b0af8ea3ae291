// Splitting and spreading a half buffer's sparse outliers (core/outlier_spread.h).
#include "core/outlier_spread.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/nl_means.h"

namespace blanch {

PlanarImage split_outliers(PlanarImage& half, const PlanarImage& other, float margin) {
    const int w = half.width, h = half.height;
    PlanarImage excess(w, h, half.channels);
    for (int c = 0; c < half.channels; ++c) {
        float* v = half.plane(c);
        const float* o = other.plane(c);
        float* e = excess.plane(c);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float m = 0;
                for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy)
                    for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx)
                        m = std::max(m, o[size_t(yy) * w + xx]);
                const size_t i = size_t(y) * w + x;
                const float bound = (1.0f + margin) * m;
                if (v[i] > bound) {
                    e[i] = v[i] - bound;
                    v[i] = bound;
                }
            }
    }
    return excess;
}

PlanarImage spread_outliers(const PlanarImage& excess, const PlanarImage& guide,
                            const OutlierParams& p) {
    const int w = excess.width, h = excess.height, C = excess.channels, G = guide.channels;
    const int R = p.radius, side = 2 * R + 1;
    PlanarImage out(w, h, C);
    std::vector<float> spatial(size_t(side) * side), weight(size_t(side) * side);
    for (int dy = -R; dy <= R; ++dy)
        for (int dx = -R; dx <= R; ++dx)
            spatial[size_t(dy + R) * side + dx + R] =
                std::exp(-float(dx * dx + dy * dy) / (2 * p.sigma_px * p.sigma_px));
    const float inv_tol2 = 1.0f / (p.tolerance * p.tolerance);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            bool any = false;
            for (int c = 0; c < C; ++c) any = any || excess.plane(c)[i] != 0.0f;
            if (!any) continue;
            float norm2 = 1e-12f;
            for (int g = 0; g < G; ++g) norm2 += guide.plane(g)[i] * guide.plane(g)[i];
            const float inv_norm2 = inv_tol2 / norm2;
            float sum = 0;
            const int y0 = std::max(0, y - R), y1 = std::min(h - 1, y + R);
            const int x0 = std::max(0, x - R), x1 = std::min(w - 1, x + R);
            for (int yy = y0; yy <= y1; ++yy)
                for (int xx = x0; xx <= x1; ++xx) {
                    const size_t q = size_t(yy) * w + xx;
                    float d2 = 0;
                    for (int g = 0; g < G; ++g) {
                        const float d = guide.plane(g)[q] - guide.plane(g)[i];
                        d2 += d * d;
                    }
                    const size_t o = size_t(yy - y + R) * side + (xx - x + R);
                    weight[o] = spatial[o] * exp_nonpositive(-d2 * inv_norm2);
                    sum += weight[o];
                }
            for (int c = 0; c < C; ++c) {
                const float e = excess.plane(c)[i] / sum;
                if (e == 0.0f) continue;
                float* dst = out.plane(c);
                for (int yy = y0; yy <= y1; ++yy)
                    for (int xx = x0; xx <= x1; ++xx)
                        dst[size_t(yy) * w + xx] +=
                            e * weight[size_t(yy - y + R) * side + (xx - x + R)];
            }
        }
    return out;
}

}  // namespace blanch
