// Adaptive sampling's stopping rule (renders/adaptive_stopping.h) fed synthetic pixels, with
// the render loop's rounds (round_ends) and no renderer: a noisy half of the image gives it
// budget, and the other half holds pixels whose every sample is c with probability p and 0
// otherwise (Bernoulli(p)·c, a rare bright contribution: a caustic, a small light through a
// gap). Over many independent images the region's mean must be p·c within its standard error:
// a rule that stops a pixel on its own samples keeps a rare hit and loses the pixels that had
// none yet. A region with no contribution at all must still take samples while the image does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "renders/adaptive_stopping.h"
#include "renders/render_image.h"

using namespace blanch;

namespace {

constexpr int kW = 32, kH = 16;

struct Region {
    double p = 0, c = 0;  // right half: Bernoulli(p)·c; left half: uniform in [0, 1)
};

struct Outcome {
    double region_mean = 0;       // over the right half, of each pixel's mean
    double region_spp = 0;        // mean samples a pixel of the right half took
    double noisy_spp = 0;         // of the left half
    uint32_t region_min_spp = 0;  // the fewest any right-half pixel took
};

// One adaptive "render" of the synthetic image through stop_converged_pixels, round by round.
Outcome simulate(const Region& region, NoiseMetric metric, float threshold, uint64_t seed) {
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.spp = 1024;
    rs.min_spp = 16;
    rs.noise_threshold = threshold;
    rs.noise_metric = metric;
    const size_t n = size_t(kW) * kH;
    std::vector<PixelSums> sums(n);
    std::vector<uint8_t> active(n, 1);
    std::vector<float> a(n), b(n);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const std::vector<int> ends = round_ends(rs.spp, true, rs.min_spp);
    float brightness = 0;
    for (size_t r = 0; r < ends.size(); ++r) {
        for (size_t i = 0; i < n; ++i) {
            if (!active[i]) continue;
            const bool bernoulli = int(i % kW) >= kW / 2;
            for (; int(sums[i].n) < ends[r]; ++sums[i].n) {
                const float v =
                    bernoulli ? (u(rng) < region.p ? float(region.c) : 0.0f) : float(u(rng));
                sums[i].L += Rgb(v);
                if (sums[i].n % 2 == 0) sums[i].L_even += Rgb(v);
            }
        }
        if (r + 1 == ends.size()) break;
        if (r == 0) brightness = mean_brightness(sums);
        stop_converged_pixels(sums, rs, brightness, ends[r], active, a, b);
    }
    Outcome o;
    o.region_min_spp = uint32_t(rs.spp);
    for (size_t i = 0; i < n; ++i) {
        const bool bernoulli = int(i % kW) >= kW / 2;
        if (bernoulli) {
            o.region_mean += double(sums[i].L.x) / sums[i].n / (n / 2);
            o.region_spp += double(sums[i].n) / (n / 2);
            o.region_min_spp = std::min(o.region_min_spp, sums[i].n);
        } else {
            o.noisy_spp += double(sums[i].n) / (n / 2);
        }
    }
    return o;
}

struct MetricCase {
    NoiseMetric metric;
    float threshold;
    const char* name;
};

class StoppingRule : public ::testing::TestWithParam<MetricCase> {};

std::string case_name(const ::testing::TestParamInfo<MetricCase>& info) {
    return info.param.name;
}

}  // namespace

// A threshold at which the noisy half takes a few hundred samples a pixel (about 400 with the
// image metric, 230 with the pixel metric) and the region about 490 and 980.
INSTANTIATE_TEST_SUITE_P(Metrics, StoppingRule,
                         ::testing::Values(MetricCase{NoiseMetric::Image, 0.06f, "Image"},
                                           MetricCase{NoiseMetric::Pixel, 0.06f, "Pixel"}),
                         case_name);

// p = 1/256: a 3x3 neighbourhood's 144 samples at min_spp (16) see no hit with probability
// 0.57, so a rule without a prior locks more than half of the region out at 16 samples: the
// region's mean came out 0.0112 for 0.025 with either metric (the neighbourhood rule with the
// pixel's own samples and no prior). The 400 images give a standard error of 0.2–0.4 %.
TEST_P(StoppingRule, BernoulliPixelsKeepTheirExpectedMean) {
    const Region region{1.0 / 256, 6.4};
    constexpr int kImages = 400;
    double sum = 0, sum2 = 0, spp = 0, noisy = 0;
    for (int k = 0; k < kImages; ++k) {
        Outcome o = simulate(region, GetParam().metric, GetParam().threshold, uint64_t(1000 + k));
        sum += o.region_mean;
        sum2 += o.region_mean * o.region_mean;
        spp += o.region_spp / kImages;
        noisy += o.noisy_spp / kImages;
    }
    const double mean = sum / kImages;
    const double se = std::sqrt(std::max(0.0, sum2 / kImages - mean * mean) / (kImages - 1));
    const double expected = region.p * region.c;
    std::printf("  %s: region mean %.5f (expected %.5f, se %.5f) at %.1f spp; noisy half %.1f\n",
                GetParam().name, mean, expected, se, spp, noisy);
    EXPECT_LT(std::abs(mean - expected), 4 * se)
        << "mean " << mean << " expected " << expected << " se " << se;
    EXPECT_GT(noisy, 64) << "the image must have budget for the test to mean anything";
}

// A region that shows nothing (p = 0: every sample 0, both halves identical, σ = 0) keeps
// taking samples while the noisy half does, fewer than the noisy half.
TEST_P(StoppingRule, AFlatRegionIsNotLockedOutWhileTheImageHasBudget) {
    Outcome o = simulate(Region{0, 0}, GetParam().metric, GetParam().threshold, 7);
    EXPECT_GT(o.noisy_spp, 64);
    EXPECT_GT(o.region_min_spp, 16u) << "the flat region stopped at min_spp";
    EXPECT_LT(o.region_spp, o.noisy_spp);
}
