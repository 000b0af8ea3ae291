// Adaptive and progressive sampling (renders/render_image.h): rounds reproduce the plain
// render bit for bit; with either noise metric, flat background stops at min_spp, the samples
// AOV counts what was taken, the result is unbiased against the fixed-spp render (per-pixel
// t-test over independent renders) and decisions do not depend on the thread count; the image
// metric reaches the RMS error it is asked for, against a converged reference; a time limit or a
// cancel stops with a valid film. Through the binary: --time-limit and SIGINT.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "analytic_scenes.h"
#include "core/image.h"
#include "core/rect_light.h"
#include "renders/render_image.h"
#include "support/cli_run.h"

using namespace blanch;
using namespace blanch::testing;

namespace {

constexpr int kW = 40, kH = 28;

Scene sphere_scene() {
    return lit_sphere_scene(kW, kH, 0.2f);
}

RenderSettings settings(int spp, uint32_t seed, float threshold = 0,
                        NoiseMetric metric = NoiseMetric::Image) {
    RenderSettings rs;
    rs.noise_metric = metric;
    rs.width = kW;
    rs.height = kH;
    rs.spp = spp;
    rs.seed = seed;
    rs.noise_threshold = threshold;
    return rs;
}

RenderResult render(const Scene& s, const RenderSettings& rs, RenderOptions o = {}) {
    o.quiet = true;
    return render_image(s, rs, o);
}

int channel(const Image& film, const std::string& name) {
    auto it = std::find(film.channel_names.begin(), film.channel_names.end(), name);
    return it == film.channel_names.end() ? -1 : int(it - film.channel_names.begin());
}

float at(const Image& film, int c, size_t p) {
    return film.pixels[p * film.channels + size_t(c)];
}

// Thresholds of about the same effect on the sphere scene for the two metrics.
struct MetricCase {
    NoiseMetric metric;
    float threshold;
};

std::string metric_name(const ::testing::TestParamInfo<MetricCase>& info) {
    return info.param.metric == NoiseMetric::Pixel ? "Pixel" : "Image";
}

class AdaptiveMetric : public ::testing::TestWithParam<MetricCase> {
  protected:
    RenderSettings adaptive(int spp, uint32_t seed, float scale = 1) const {
        return settings(spp, seed, GetParam().threshold * scale, GetParam().metric);
    }
};

}  // namespace

INSTANTIATE_TEST_SUITE_P(Metrics, AdaptiveMetric,
                         ::testing::Values(MetricCase{NoiseMetric::Image, 0.02f},
                                           MetricCase{NoiseMetric::Pixel, 0.02f}),
                         metric_name);

TEST(Adaptive, RoundEndsAreMultiplesOf16EndingAtSpp) {
    EXPECT_EQ(round_ends(100, false, 16), std::vector<int>{100});
    for (int spp : {1, 16, 17, 64, 100, 1024}) {
        for (int min_spp : {1, 16, 40}) {
            std::vector<int> e = round_ends(spp, true, min_spp);
            ASSERT_FALSE(e.empty());
            EXPECT_EQ(e.back(), spp);
            EXPECT_EQ(e.front(), std::min(spp, std::max(16, (min_spp + 15) / 16 * 16)));
            for (size_t i = 0; i + 1 < e.size(); ++i) {
                EXPECT_LT(e[i], e[i + 1]);
                EXPECT_EQ(e[i] % 16, 0) << spp << " " << min_spp;
            }
        }
    }
}

// Threshold 0 with rounds (forced by a per-round callback and by a time limit that never
// runs out) takes the same samples in the same packets and order as the plain render.
TEST(Adaptive, RoundsReproduceThePlainRenderBitForBit) {
    Scene s = sphere_scene();
    Image plain = render(s, settings(100, 5)).film;
    RenderOptions with_callback;
    int calls = 0;
    with_callback.on_round = [&](const Image&, int) { ++calls; };
    Image rounds = render(s, settings(100, 5), with_callback).film;
    EXPECT_EQ(calls, int(round_ends(100, true, 16).size()));
    ASSERT_EQ(plain.pixels.size(), rounds.pixels.size());
    EXPECT_EQ(0, std::memcmp(plain.pixels.data(), rounds.pixels.data(),
                             plain.pixels.size() * sizeof(float)));
    RenderOptions timed;
    timed.time_limit_s = 1e6;
    Image t = render(s, settings(100, 5), timed).film;
    EXPECT_EQ(0, std::memcmp(plain.pixels.data(), t.pixels.data(), plain.pixels.size() * 4));
}

TEST_P(AdaptiveMetric, FlatBackgroundStopsAtMinSppAndTheSamplesLayerCountsWhatWasTaken) {
    Scene s = sphere_scene();
    RenderSettings rs = adaptive(512, 2);
    RenderResult r = render(s, rs);
    const Image& f = r.film;
    const int samples = channel(f, "samples"), alpha = channel(f, "A");
    ASSERT_GE(samples, 0);
    uint64_t total = 0;
    int background_stopped = 0, background = 0, hit_more = 0;
    const std::vector<int> ends = round_ends(rs.spp, true, rs.min_spp);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            size_t p = size_t(y) * kW + x;
            float n = at(f, samples, p);
            total += uint64_t(n);
            EXPECT_NE(std::find(ends.begin(), ends.end(), int(n)), ends.end()) << n;
            // Background whose whole 3x3 neighbourhood is background: every sample is exactly
            // the environment's radiance, so the two halves agree at once.
            bool flat = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    int xx = std::clamp(x + dx, 0, kW - 1), yy = std::clamp(y + dy, 0, kH - 1);
                    flat = flat && at(f, alpha, size_t(yy) * kW + xx) == 0.0f;
                }
            if (flat) {
                ++background;
                background_stopped += n == 16.0f;
            }
            if (at(f, alpha, p) == 1.0f && n > 16) ++hit_more;
        }
    EXPECT_EQ(total, r.stats.samples);
    ASSERT_GT(background, 100);
    EXPECT_EQ(background_stopped, background);
    EXPECT_GT(hit_more, 50);  // the noisy sphere goes on
    EXPECT_LT(r.stats.mean_spp(), 0.8 * rs.spp);
    // A plain render says spp everywhere.
    Image plain = render(s, settings(32, 2)).film;
    for (size_t p = 0; p < size_t(kW) * kH; ++p) EXPECT_EQ(at(plain, samples, p), 32.0f);
}

TEST_P(AdaptiveMetric, DecisionsDoNotDependOnTheThreadCount) {
    Scene s = sphere_scene();
    RenderOptions one, two;
    one.threads = 1;
    two.threads = 2;
    Image a = render(s, adaptive(256, 9, 1.5f), one).film;
    Image b = render(s, adaptive(256, 9, 1.5f), two).film;
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
}

// Per pixel: K adaptive renders and K fixed-spp renders with independent seeds give two means
// and their standard errors; Welch's t must stay within the t distribution's tails (p = 0.001
// two-sided, about 4.2 at these degrees of freedom) for all but a few pixels, and the image
// mean of the difference must be zero within 4 standard errors. Stopping on a pixel's own
// samples is biased in principle; this bounds it below the noise.
TEST_P(AdaptiveMetric, UnbiasedAgainstTheFixedSppRenderPerPixel) {
    Scene s = sphere_scene();
    constexpr int K = 8;
    const size_t n = size_t(kW) * kH;
    std::vector<double> sa(n), sa2(n), sf(n), sf2(n);
    for (int k = 0; k < K; ++k) {
        Image a = render(s, adaptive(128, uint32_t(100 + k), 1.5f)).film;
        Image f = render(s, settings(128, uint32_t(200 + k))).film;
        for (size_t p = 0; p < n; ++p) {
            double va = a.pixels[p * a.channels], vf = f.pixels[p * f.channels];
            sa[p] += va;
            sa2[p] += va * va;
            sf[p] += vf;
            sf2[p] += vf * vf;
        }
    }
    int outliers = 0, tested = 0;
    double diff_sum = 0, diff_var = 0;
    for (size_t p = 0; p < n; ++p) {
        double ma = sa[p] / K, mf = sf[p] / K;
        double va = std::max(0.0, (sa2[p] / K - ma * ma) * K / (K - 1));
        double vf = std::max(0.0, (sf2[p] / K - mf * mf) * K / (K - 1));
        double se2 = (va + vf) / K;
        diff_sum += ma - mf;
        diff_var += se2;
        // Noiseless pixels (the background, the unlit sphere under a constant sky) differ only
        // by float rounding of sums over different sample counts.
        if (se2 <= 1e-10 * (ma * ma + mf * mf)) {
            EXPECT_NEAR(ma, mf, 1e-5 * std::max(ma, mf)) << p;
            continue;
        }
        ++tested;
        if (std::abs(ma - mf) / std::sqrt(se2) > 4.2) {
            ++outliers;
            if (getenv("ADAPTIVE_DEBUG"))
                printf("p %zu (%zu,%zu) ma %.5f mf %.5f sa %.5f sf %.5f\n", p, p % kW, p / kW, ma,
                       mf, std::sqrt(va / K), std::sqrt(vf / K));
        }
    }
    ASSERT_GT(tested, 300);
    EXPECT_LE(outliers, std::max(3, tested / 200)) << outliers << " of " << tested;
    EXPECT_LT(std::abs(diff_sum), 4 * std::sqrt(diff_var)) << diff_sum;
}

// The image metric's promise: RMS error over the image at most T x its mean brightness
// (channel means), when spp does not cap it, against a reference of 4096 spp, for two
// thresholds well below the error of min_spp samples everywhere, three seeds each. Only at
// most: the two halves' difference measures the error of half the samples, and the sampler's
// stratification makes the whole mean better than that (here about 3x below T). The claim
// that matters, Neyman's: for the samples it takes, the allocation n_i ∝ σ_i has a lower
// error than uniform sampling at the same mean spp (rounded up, so uniform gets more). And
// the allocation's constant: at half the threshold the pixels take 4x the samples
// (n_i ∝ T^-2), and the error falls.
TEST(Adaptive, ImageMetricStaysWithinTheRmsErrorItIsAskedFor) {
    Scene s = sphere_scene();
    Image ref = render(s, settings(4096, 77)).film;
    const size_t n = size_t(kW) * kH;
    double mu = 0;
    for (size_t p = 0; p < n; ++p)
        for (int c = 0; c < 3; ++c) mu += ref.pixels[p * ref.channels + size_t(c)];
    mu /= 3.0 * double(n);
    ASSERT_GT(mu, 0.01);
    double rel[2] = {0, 0}, spp[2] = {0, 0};
    const float thresholds[2] = {0.006f, 0.003f};
    for (int i = 0; i < 2; ++i) {
        const float t = thresholds[i];
        double mse = 0;
        constexpr int kSeeds = 3;
        for (int k = 0; k < kSeeds; ++k) {
            RenderResult r = render(s, settings(1 << 16, uint32_t(10 + k), t));
            spp[i] += r.stats.mean_spp() / kSeeds;
            for (size_t p = 0; p < n; ++p)
                for (int c = 0; c < 3; ++c) {
                    double d = double(r.film.pixels[p * r.film.channels + size_t(c)]) -
                               ref.pixels[p * ref.channels + size_t(c)];
                    mse += d * d / (3.0 * double(n) * kSeeds);
                }
        }
        rel[i] = std::sqrt(mse) / mu;
        EXPECT_LT(rel[i], t) << "T " << t << " mean spp " << spp[i];
        if (i == 0) {
            const int uniform_spp = int(std::ceil(spp[i]));
            double uniform_mse = 0;
            for (int k = 0; k < kSeeds; ++k) {
                Image u = render(s, settings(uniform_spp, uint32_t(10 + k))).film;
                for (size_t p = 0; p < n; ++p)
                    for (int c = 0; c < 3; ++c) {
                        double d = double(u.pixels[p * u.channels + size_t(c)]) -
                                   ref.pixels[p * ref.channels + size_t(c)];
                        uniform_mse += d * d / (3.0 * double(n) * kSeeds);
                    }
            }
            std::printf("  T %.3f: adaptive %.1f spp RMS %.5f; uniform %d spp RMS %.5f\n", t,
                        spp[i], std::sqrt(mse), uniform_spp, std::sqrt(uniform_mse));
            EXPECT_LT(mse, uniform_mse) << "adaptive " << spp[i] << " spp, uniform " << uniform_spp;
        }
    }
    EXPECT_GT(spp[1] / spp[0], 3.0) << spp[0] << " -> " << spp[1];
    EXPECT_LT(spp[1] / spp[0], 5.0) << spp[0] << " -> " << spp[1];
    EXPECT_LT(rel[1], 0.75 * rel[0]);
}

TEST(Adaptive, ATimeLimitOrACancelStopsWithAValidFilm) {
    Scene s = sphere_scene();
    RenderOptions timed;
    timed.time_limit_s = 1e-9;  // spent before the second round: the first always completes
    int calls = 0;
    timed.on_round = [&](const Image&, int) { ++calls; };
    RenderResult r = render(s, settings(1024, 1), timed);
    EXPECT_TRUE(r.stats.stopped_early);
    EXPECT_EQ(calls, 1);
    const int samples = channel(r.film, "samples");
    for (size_t p = 0; p < size_t(kW) * kH; ++p) EXPECT_EQ(at(r.film, samples, p), 16.0f);
    std::atomic<bool> stop{true};
    RenderOptions aborted;
    aborted.abort = &stop;
    RenderResult c = render(s, settings(64, 1), aborted);
    EXPECT_TRUE(c.stats.stopped_early);
    EXPECT_EQ(c.stats.samples, 0u);
    for (float v : c.film.pixels) EXPECT_TRUE(std::isfinite(v));
    // A cancel (Ctrl-C) lets the first round complete: every pixel has its 16 samples, and
    // says so.
    RenderOptions cancelled;
    cancelled.cancel = &stop;
    RenderResult k = render(s, settings(64, 1), cancelled);
    EXPECT_TRUE(k.stats.stopped_early);
    EXPECT_EQ(k.stats.samples, uint64_t(16) * kW * kH);
    for (size_t p = 0; p < size_t(kW) * kH; ++p) EXPECT_EQ(at(k.film, samples, p), 16.0f);
}

// Through the binary: --time-limit ends a render of a million spp in time with the samples
// taken; SIGINT ends one with exit code 130 (from its handler) and writes what was done.
TEST(AdaptiveCli, TimeLimitAndInterruptWriteTheSamplesTaken) {
    namespace fs = std::filesystem;
    fs::path d = fs::temp_directory_path() / ("blanch_adaptive_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    const std::string job = " --res 24x16 --spp 1048576 --threads 2 ";
    CliResult r = run_blanch("render -q" + job + "--time-limit 1 -o " + (d / "t.exr").string());
    ASSERT_EQ(r.code, 0) << r.err;
    Image t = read_image((d / "t.exr").string(), false);
    int samples = channel(t, "samples");
    ASSERT_GE(samples, 0);
    for (size_t p = 0; p < size_t(t.width) * t.height; ++p) {
        EXPECT_GE(at(t, samples, p), 16.0f);
        EXPECT_LT(at(t, samples, p), 1048576.0f);
    }
    // SIGINT once the first round is on disk (a time limit that never runs out writes the
    // output after every round), so it lands in the render however loaded the machine is;
    // the image is then rewritten with what was done.
    pid_t pid = start_blanch("render -q" + job + "--time-limit 1e6 -o " + (d / "i.exr").string() +
                             " 2>/dev/null");
    ASSERT_GT(pid, 0);
    const bool under_way = wait_for_file(d / "i.exr");
    const int code = signal_and_wait(pid, SIGINT);  // -1: killed, no handler ran
    ASSERT_TRUE(under_way);
    EXPECT_EQ(code, 130);
    Image i = read_image((d / "i.exr").string(), false);
    for (float v : i.pixels) EXPECT_TRUE(std::isfinite(v));
    fs::remove_all(d);
}
