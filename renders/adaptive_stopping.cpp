// Adaptive sampling's stopping rule: the two metrics of renders/render_image.h.
#include "renders/adaptive_stopping.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace blanch {

float relative_error(const PixelSums& p, float floor) {
    if (p.n < 2) return std::numeric_limits<float>::infinity();
    float n_even = float((p.n + 1) / 2), n_odd = float(p.n / 2);
    Rgb even = p.L_even / n_even, odd = (p.L - p.L_even) / n_odd, mean = p.L / float(p.n);
    float diff = std::abs(even.x - odd.x) + std::abs(even.y - odd.y) + std::abs(even.z - odd.z);
    return diff / (2 * std::max(mean.x + mean.y + mean.z, floor));
}

float sample_variance(const PixelSums& p) {
    if (p.n < 2) return 0.0f;
    float n_even = float((p.n + 1) / 2), n_odd = float(p.n / 2);
    Rgb d = p.L_even / n_even - (p.L - p.L_even) / n_odd;
    return (d.x * d.x + d.y * d.y + d.z * d.z) / (3.0f * (1.0f / n_even + 1.0f / n_odd));
}

float image_sample_variance(const std::vector<PixelSums>& sums) {
    double total = 0;  // serial: the same whatever the thread count
    for (const PixelSums& p : sums) total += double(sample_variance(p));
    return sums.empty() ? 0.0f : float(total / double(sums.size()));
}

float prior_variance(float image_variance, uint32_t n) {
    return image_variance / float(n + 2);
}

float prior_relative_error(uint32_t n, float brightness, float image_variance, float floor) {
    if (n < 2) return std::numeric_limits<float>::infinity();
    // E|even − odd| = sqrt(2/π) σ sqrt(1/n_even + 1/n_odd) per channel: the error
    // relative_error reads from a pixel of per-sample noise σ.
    const float n_even = float((n + 1) / 2), n_odd = float(n / 2);
    const float sigma = std::sqrt(prior_variance(image_variance, n));
    const float diff = 3 * 0.7978846f * sigma * std::sqrt(1 / n_even + 1 / n_odd);
    return diff / (2 * std::max(brightness, floor));
}

void mark_stopping_pixel_metric(const std::vector<PixelSums>& sums, float floor, float threshold,
                                int width, int height, std::vector<uint8_t>& active,
                                std::vector<float>& error) {
    const size_t n_pixels = sums.size();
    const float image_variance = image_sample_variance(sums);
    tbb::parallel_for(size_t(0), n_pixels, [&](size_t i) {
        error[i] = active[i] ? relative_error(sums[i], floor) : 0.0f;
    });
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const size_t i = size_t(y) * width + x;
            if (!active[i]) continue;
            // The neighbours' errors and brightness, not the pixel's own (see
            // mark_stopping_image_metric): a pixel judged on its own samples stops sooner
            // after a rare hit (its mean is up) and later after none.
            bool go_on = false;
            float brightness = 0;
            int k = 0;
            for (int yy = std::max(0, y - 1); yy <= std::min(height - 1, y + 1); ++yy)
                for (int xx = std::max(0, x - 1); xx <= std::min(width - 1, x + 1); ++xx) {
                    const size_t j = size_t(yy) * width + xx;
                    if (j == i) continue;
                    go_on = go_on || (active[j] && error[j] >= threshold);
                    const PixelSums& p = sums[j];
                    if (p.n > 0) brightness += (p.L.x + p.L.y + p.L.z) / float(p.n);
                    ++k;
                }
            if (k == 0) go_on = error[i] >= threshold;  // a 1x1 image has no neighbours
            brightness = k > 0 ? brightness / float(k) : 0.0f;
            go_on = go_on ||
                    prior_relative_error(sums[i].n, brightness, image_variance, floor) >= threshold;
            if (!go_on) active[i] = 2;
        }
}

void mark_stopping_image_metric(const std::vector<PixelSums>& sums, float brightness,
                                float threshold, int width, int height,
                                std::vector<uint8_t>& active, std::vector<float>& variance,
                                std::vector<float>& sigma) {
    const size_t n_pixels = sums.size();
    tbb::parallel_for(size_t(0), n_pixels,
                      [&](size_t i) { variance[i] = sample_variance(sums[i]); });
    const float image_variance = image_sample_variance(sums);
    constexpr int R = 1;  // 3x3; 5x5 measured no better on the default job
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            const size_t i = size_t(y) * width + x;
            // The neighbours' noise, not the pixel's own: a pixel whose sample count followed
            // its own samples would keep a rare hit at weight 1/n_stop and lose a miss at
            // weight 1/min_spp, a bias low.
            double v = 0;
            int k = 0;
            for (int yy = std::max(0, y - R); yy <= std::min(height - 1, y + R); ++yy)
                for (int xx = std::max(0, x - R); xx <= std::min(width - 1, x + R); ++xx) {
                    const size_t j = size_t(yy) * width + xx;
                    if (j == i && width * height > 1) continue;  // (a 1x1 image: its own)
                    v += variance[j];
                    ++k;
                }
            sigma[i] = float(std::sqrt(v / k));
        }
    });
    double sigma_sum = 0;  // serial: the same whatever the thread count
    for (float s : sigma) sigma_sum += s;
    const double target = double(threshold) * double(brightness);
    const double per_sigma = sigma_sum / (double(n_pixels) * target * target);
    for (size_t i = 0; i < n_pixels; ++i)
        if (active[i]) {
            // The prior raises the pixel's own share only: it is not noise the image has shown,
            // so it does not enter the constant the other pixels' shares are set by.
            const double prior = std::sqrt(prior_variance(image_variance, sums[i].n));
            if (double(sums[i].n) >= per_sigma * std::max(double(sigma[i]), prior)) active[i] = 2;
        }
}

float mean_brightness(const std::vector<PixelSums>& sums) {
    double total = 0;
    for (const PixelSums& p : sums) total += double((p.L.x + p.L.y + p.L.z) / float(p.n));
    return std::max(float(total / double(sums.size())), 1e-8f);
}

uint64_t stop_converged_pixels(const std::vector<PixelSums>& sums, const RenderSettings& rs,
                               float brightness, int end, std::vector<uint8_t>& active,
                               std::vector<float>& scratch_a, std::vector<float>& scratch_b) {
    if (rs.noise_metric == NoiseMetric::Pixel)
        mark_stopping_pixel_metric(sums, 0.1f * brightness, rs.noise_threshold, rs.width, rs.height,
                                   active, scratch_a);
    else
        mark_stopping_image_metric(sums, brightness / 3.0f, rs.noise_threshold, rs.width, rs.height,
                                   active, scratch_a, scratch_b);
    uint64_t skipped = 0;
    for (uint8_t& a : active)
        if (a == 2) {
            a = 0;
            skipped += uint64_t(rs.spp - end);
        }
    return skipped;
}

}  // namespace blanch
