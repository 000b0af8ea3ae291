// Tile-parallel render loop.
#include "renders/render_image.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/atomic_file.h"
#include "core/cpu_time.h"
#include "core/error.h"
#include "core/filter.h"
#include "core/progress.h"

namespace blanch {

namespace {
constexpr int kTile = 16;
constexpr int kPacket = 16;  // camera rays per Embree packet
const char* const kChannels[] = {"R",        "G",        "B",   "A",      "albedo.R", "albedo.G",
                                 "albedo.B", "N.X",      "N.Y", "N.Z",    "Z",        "shader.R",
                                 "shader.G", "shader.B", "dq",  "finger", "id",       "samples"};
constexpr int kNumChannels = 18;
}  // namespace

double render_memory_bytes(int width, int height, size_t triangles) {
    const double film = double(width) * double(height) * kNumChannels * sizeof(float);
    const double sums = double(width) * double(height) * 22 * sizeof(float);
    return 2 * film + sums + 200.0 * double(triangles);
}

void check_render_memory(double needed, double available) {
    if (available < 0) {
        std::ifstream meminfo("/proc/meminfo");
        std::string key;
        double kb = 0;
        std::string unit;
        while (meminfo >> key >> kb >> unit)
            if (key == "MemAvailable:") {
                available = kb * 1024;
                break;
            }
        if (available < 0) return;  // unknown: no check
    }
    if (needed > available) {
        char what[256];
        std::snprintf(what, sizeof what,
                      "the render needs about %.1f GB (film of 18 float channels, a copy to "
                      "write it, and the BVH), more than the %.1f GB of memory available; lower "
                      "the resolution (--res)",
                      needed / 1e9, available / 1e9);
        throw InputError("", what);
    }
}

std::vector<int> round_ends(int spp, bool progressive, int min_spp) {
    if (!progressive) return {spp};
    std::vector<int> ends;
    int b = std::min(spp, std::max(kPacket, (min_spp + kPacket - 1) / kPacket * kPacket));
    ends.push_back(b);
    while (b < spp) {
        b = std::min(spp, b + std::max(kPacket, b / 4 / kPacket * kPacket));
        ends.push_back(b);
    }
    return ends;
}

double RenderStats::mean_spp() const {
    return width > 0 && height > 0 ? double(samples) / (double(width) * height) : 0.0;
}

namespace {

void write_pixel(const PixelSums& p, float* px) {
    float inv = p.n > 0 ? 1.0f / float(p.n) : 0.0f;
    Rgb c = p.L * inv;
    px[0] = c.x;
    px[1] = c.y;
    px[2] = c.z;
    px[3] = p.alpha * inv;
    float inv_hit = p.alpha > 0 ? 1.0f / p.alpha : 0.0f;
    Rgb a = p.albedo * inv_hit;
    Vec3 n = length(p.normal) > 0 ? normalize(p.normal) : Vec3(0);
    px[4] = a.x;
    px[5] = a.y;
    px[6] = a.z;
    px[7] = n.x;
    px[8] = n.y;
    px[9] = n.z;
    px[10] = p.depth * inv_hit;
    Rgb sa = p.shader * inv_hit;
    px[11] = sa.x;
    px[12] = sa.y;
    px[13] = sa.z;
    px[14] = p.dq * inv_hit;
    px[15] = p.finger;
    px[16] = p.id;
    px[17] = float(p.n);
}

/// Relative error of a pixel's mean from its two interleaved halves (render_image.h).
float relative_error(const PixelSums& p, float floor) {
    if (p.n < 2) return std::numeric_limits<float>::infinity();
    float n_even = float((p.n + 1) / 2), n_odd = float(p.n / 2);
    Rgb even = p.L_even / n_even, odd = (p.L - p.L_even) / n_odd, mean = p.L / float(p.n);
    float diff = std::abs(even.x - odd.x) + std::abs(even.y - odd.y) + std::abs(even.z - odd.z);
    return diff / (2 * std::max(mean.x + mean.y + mean.z, floor));
}

/// A pixel's per-sample variance (channel mean) from its two interleaved halves: their
/// difference has variance sigma^2 (1/n_even + 1/n_odd).
float sample_variance(const PixelSums& p) {
    if (p.n < 2) return 0.0f;
    float n_even = float((p.n + 1) / 2), n_odd = float(p.n / 2);
    Rgb d = p.L_even / n_even - (p.L - p.L_even) / n_odd;
    return (d.x * d.x + d.y * d.y + d.z * d.z) / (3.0f * (1.0f / n_even + 1.0f / n_odd));
}

/// Pixel metric: a pixel goes on while it or one of its 8 neighbours has a relative error at or
/// above the threshold. Marks the pixels that stop with 2.
void mark_stopping_pixel_metric(const std::vector<PixelSums>& sums, float floor, float threshold,
                                int width, int height, std::vector<uint8_t>& active,
                                std::vector<float>& error) {
    const size_t n_pixels = sums.size();
    tbb::parallel_for(size_t(0), n_pixels, [&](size_t i) {
        error[i] = active[i] ? relative_error(sums[i], floor) : 0.0f;
    });
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            size_t i = size_t(y) * width + x;
            if (!active[i]) continue;
            bool go_on = false;
            for (int dy = -1; dy <= 1 && !go_on; ++dy)
                for (int dx = -1; dx <= 1 && !go_on; ++dx) {
                    int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
                    size_t j = size_t(yy) * width + xx;
                    go_on = active[j] && error[j] >= threshold;
                }
            if (!go_on) active[i] = 2;
        }
}

/// Image metric (Neyman allocation): the samples that minimise the image's summed squared
/// error for their number are n_i ∝ sigma_i; the constant that makes that error (T mu)^2 per
/// pixel is sum_j sigma_j / (N (T mu)^2). sigma_i is the pixel's noise averaged over its 3x3
/// neighbourhood (one pixel's two halves are too noisy an estimate alone, and noise varies
/// smoothly), from every pixel's sums, stopped or not. Marks the pixels that have their share
/// with 2.
void mark_stopping_image_metric(const std::vector<PixelSums>& sums, float brightness,
                                float threshold, int width, int height,
                                std::vector<uint8_t>& active, std::vector<float>& variance,
                                std::vector<float>& sigma) {
    const size_t n_pixels = sums.size();
    tbb::parallel_for(size_t(0), n_pixels,
                      [&](size_t i) { variance[i] = sample_variance(sums[i]); });
    constexpr int R = 1;  // 3x3; 5x5 measured no better on the default job
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            double v = 0;
            int k = 0;
            for (int yy = std::max(0, y - R); yy <= std::min(height - 1, y + R); ++yy)
                for (int xx = std::max(0, x - R); xx <= std::min(width - 1, x + R); ++xx, ++k)
                    v += variance[size_t(yy) * width + xx];
            sigma[size_t(y) * width + x] = float(std::sqrt(v / k));
        }
    });
    double sigma_sum = 0;  // serial: the same whatever the thread count
    for (float s : sigma) sigma_sum += s;
    const double target = double(threshold) * double(brightness);
    const double per_sigma = sigma_sum / (double(n_pixels) * target * target);
    for (size_t i = 0; i < n_pixels; ++i)
        if (active[i] && double(sums[i].n) >= per_sigma * double(sigma[i])) active[i] = 2;
}

}  // namespace

RenderResult render_image(const Scene& scene, const RenderSettings& rs, const RenderOptions& opt) {
    check_render_memory(
        render_memory_bytes(rs.width, rs.height, scene.geometry->mesh().triangle_count()));
    int threads = opt.threads > 0 ? opt.threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    RenderResult result;
    const uint64_t refused_before = scene.geometry->refused_rays();
    result.stats.threads =
        int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    result.stats.width = rs.width;
    result.stats.height = rs.height;
    Image& film = result.film;
    film = Image(rs.width, rs.height, kNumChannels);
    film.channel_names.assign(kChannels, kChannels + kNumChannels);

    const bool adaptive = rs.noise_threshold > 0;
    const bool checkpointing = bool(opt.on_checkpoint);
    const bool progressive =
        adaptive || opt.time_limit_s > 0 || bool(opt.on_round) || checkpointing || opt.resume;
    const std::vector<int> ends = round_ends(rs.spp, progressive, rs.min_spp);
    const size_t n_pixels = size_t(rs.width) * size_t(rs.height);
    RenderState st;
    if (opt.resume) {
        check_render_state(*opt.resume, rs);
        st = std::move(*opt.resume);
    } else {
        st.width = rs.width;
        st.height = rs.height;
        st.sums.assign(n_pixels, PixelSums{});
        st.active.assign(n_pixels, 1);
    }
    std::vector<PixelSums>& sums = st.sums;
    std::vector<uint8_t>& active = st.active;
    std::vector<float> error(adaptive ? n_pixels : 0), sigma(adaptive ? n_pixels : 0);

    int tiles_x = (rs.width + kTile - 1) / kTile, tiles_y = (rs.height + kTile - 1) / kTile;
    int n_tiles = tiles_x * tiles_y;
    PathIntegrator integrator(scene, rs.max_depth, opt.strategy, rs.integrator);
    GaussianFilter filter;
    Progress progress(opt.label, uint64_t(n_pixels) * uint64_t(rs.spp), "samples", opt.quiet);
    // What a resumed render has done already: each pixel's samples, and those adaptive
    // sampling skipped.
    if (opt.resume) {
        uint64_t done = 0;
        for (size_t i = 0; i < n_pixels; ++i) done += active[i] ? sums[i].n : uint64_t(rs.spp);
        progress.advance(done, 0);
    }
    std::atomic<uint64_t> rays{st.rays}, invalid{st.invalid_samples};
    std::atomic<bool> stopped{false}, pause{false};
    std::atomic<uint64_t> round_samples{0};
    double cpu0 = process_cpu_seconds();
    using Clock = std::chrono::steady_clock;
    Clock::time_point last_checkpoint = Clock::now();
    const auto checkpoint_interval = std::chrono::duration<double>(opt.checkpoint_interval_s);
    auto hand_over = [&] {
        st.rays = rays;
        st.invalid_samples = invalid;
        opt.on_checkpoint(st);
        last_checkpoint = Clock::now();
    };

    for (size_t round = size_t(st.round); round < ends.size(); ++round) {
        st.round = int(round);
        const int end = ends[round];
        round_samples = 0;
        // Passes over the round: more than one when a checkpoint pauses it; each pixel goes on
        // from the samples it has.
        for (;;) {
            pause = false;
            tbb::parallel_for(
                tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& range) {
                    EmbreeScene::set_thread_flags();
                    Sampler sampler(uint32_t(rs.spp), rs.seed);
                    for (int tile = range.begin(); tile != range.end(); ++tile) {
                        // The first round always completes (an image with holes helps no one); a
                        // cancel stops anywhere, at a tile.
                        if ((opt.cancel && opt.cancel->load()) ||
                            (round > 0 && opt.time_limit_s > 0 &&
                             progress.elapsed_s() >= opt.time_limit_s)) {
                            stopped = true;
                            continue;
                        }
                        int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
                        int x1 = std::min(x0 + kTile, rs.width),
                            y1 = std::min(y0 + kTile, rs.height);
                        uint64_t tile_rays = 0, tile_invalid = 0, tile_samples = 0;
                        for (int y = y0; y < y1; ++y)
                            for (int x = x0; x < x1; ++x) {
                                const size_t pi = size_t(y) * rs.width + x;
                                PixelSums& p = sums[pi];
                                const int start = int(p.n);
                                if (!active[pi] || start >= end) continue;
                                // Camera rays of 16 samples at a time go to Embree as one coherent
                                // packet; each path then continues on its own from its first hit.
                                int taken = end;
                                for (int s0 = start; s0 < end; s0 += kPacket) {
                                    if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) {
                                        taken = s0;  // the pixel keeps the packets it finished
                                        stopped = true;
                                        break;
                                    }
                                    if (pause.load(std::memory_order_relaxed)) {
                                        taken = s0;  // a checkpoint: the next pass goes on here
                                        break;
                                    }
                                    int n = std::min(kPacket, end - s0);
                                    Ray rays_[kPacket];
                                    SurfaceHit hits[kPacket];
                                    bool found[kPacket];
                                    uint32_t resume_dim = 0;
                                    for (int k = 0; k < n; ++k) {
                                        sampler.start_pixel_sample(uint32_t(x), uint32_t(y),
                                                                   uint32_t(s0 + k));
                                        Vec2 offset = filter.sample(sampler.get_2d());
                                        Vec2 lens = scene.camera.has_lens() ? sampler.get_2d()
                                                                            : Vec2(0.5f, 0.5f);
                                        rays_[k] = scene.camera.generate_ray(
                                            Vec2(float(x) + 0.5f + offset.x,
                                                 float(y) + 0.5f + offset.y),
                                            lens);
                                        resume_dim = sampler.dimension();
                                    }
                                    scene.geometry->intersect16(rays_, n, hits, found);
                                    for (int k = 0; k < n; ++k) {
                                        int s = s0 + k;
                                        sampler.start_pixel_sample(uint32_t(x), uint32_t(y),
                                                                   uint32_t(s), resume_dim);
                                        PathSample ps = integrator.li(
                                            rays_[k], sampler, found[k] ? &hits[k] : nullptr, true);
                                        tile_rays += ps.rays;
                                        if (!is_finite(ps.L)) {
                                            ++tile_invalid;
                                            continue;
                                        }
                                        p.L += ps.L;
                                        if ((s & 1) == 0) p.L_even += ps.L;
                                        if (s == 0) {
                                            p.finger = ps.hit ? ps.aovs.finger : -1.0f;
                                            p.id = float(ps.object_id);
                                        }
                                        if (ps.hit) {
                                            p.alpha += 1;
                                            p.albedo += ps.aovs.albedo;
                                            p.shader += ps.aovs.shader_albedo;
                                            p.dq += ps.aovs.dq;
                                            p.normal += ps.normal;
                                            p.depth += ps.depth;
                                        }
                                    }
                                    // After a packet, so that every pass makes progress.
                                    if (checkpointing &&
                                        Clock::now() - last_checkpoint >= checkpoint_interval)
                                        pause = true;
                                }
                                p.n = uint32_t(taken);
                                tile_samples += uint64_t(taken - start);
                            }
                        rays += tile_rays;
                        invalid += tile_invalid;
                        round_samples += tile_samples;
                        progress.advance(tile_samples, tile_samples);
                    }
                });
            if (stopped || !pause) break;
            hand_over();
        }
        ++result.stats.rounds;
        const bool last = round + 1 == ends.size() || stopped;
        if (adaptive && !last) {
            if (round == 0) {
                // The image's mean pixel brightness (a serial sum, so the same whatever the
                // thread count), the scale of both metrics.
                double total = 0;
                for (const PixelSums& p : sums)
                    total += double((p.L.x + p.L.y + p.L.z) / float(p.n));
                st.brightness = std::max(float(total / double(n_pixels)), 1e-8f);
            }
            if (rs.noise_metric == NoiseMetric::Pixel)
                mark_stopping_pixel_metric(sums, 0.1f * st.brightness, rs.noise_threshold, rs.width,
                                           rs.height, active, error);
            else
                mark_stopping_image_metric(sums, st.brightness / 3.0f, rs.noise_threshold, rs.width,
                                           rs.height, active, error, sigma);
            uint64_t skipped = 0;
            for (uint8_t& a : active)
                if (a == 2) {
                    a = 0;
                    skipped += uint64_t(rs.spp - end);
                }
            progress.advance(skipped, 0);
        }
        if (opt.on_round || last) {
            tbb::parallel_for(size_t(0), n_pixels, [&](size_t i) {
                write_pixel(sums[i], &film.pixels[i * kNumChannels]);
            });
            // A round the time limit skipped entirely has nothing new to show.
            if (opt.on_round && round_samples > 0) opt.on_round(film, int(round));
        }
        if (last) break;
    }
    if (stopped && checkpointing) hand_over();
    progress.finish();
    result.stats.stopped_early = stopped;
    result.stats.seconds = progress.elapsed_s();
    result.stats.cpu_seconds = process_cpu_seconds() - cpu0;
    uint64_t samples = 0;
    for (const PixelSums& p : sums) samples += p.n;
    result.stats.samples = samples;
    result.stats.rays = rays;
    result.stats.invalid_samples = invalid;
    result.stats.refused_rays = scene.geometry->refused_rays() - refused_before;
    return result;
}

std::string preview_path_for(const std::string& exr_path) {
    return std::filesystem::path(exr_path).replace_extension(".png").string();
}

Image beauty_image(const Image& film, double exposure_ev) {
    const float scale = float(std::exp2(exposure_ev));
    Image beauty(film.width, film.height, 3);
    for (size_t p = 0; p < size_t(film.width) * film.height; ++p)
        for (int c = 0; c < 3; ++c)
            beauty.pixels[p * 3 + c] = film.pixels[p * film.channels + c] * scale;
    return beauty;
}

void write_render(const std::string& exr_path, const Image& film, double exposure_ev) {
    namespace fs = std::filesystem;
    const std::string png = preview_path_for(exr_path);
    const std::string tmp_exr = temporary_path_for(exr_path), tmp_png = temporary_path_for(png);
    try {
        write_exr(tmp_exr, film);
        write_png(tmp_png, beauty_image(film, exposure_ev));
        fs::rename(tmp_png, png);
        fs::rename(tmp_exr, exr_path);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp_exr, ec);
        fs::remove(tmp_png, ec);
        throw;
    }
}

}  // namespace blanch
