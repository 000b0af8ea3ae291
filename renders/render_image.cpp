// Tile-parallel render loop.
#include "renders/render_image.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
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
                                 "shader.G", "shader.B", "dq",  "finger", "id"};
constexpr int kNumChannels = 17;
}  // namespace

double render_memory_bytes(int width, int height, size_t triangles) {
    const double film = double(width) * double(height) * kNumChannels * sizeof(float);
    return 2 * film + 200.0 * double(triangles);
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
                      "the render needs about %.1f GB (film of 17 float channels, a copy to "
                      "write it, and the BVH), more than the %.1f GB of memory available; lower "
                      "the resolution (--res)",
                      needed / 1e9, available / 1e9);
        throw InputError("", what);
    }
}

RenderResult render_image(const Scene& scene, const RenderSettings& rs, const RenderOptions& opt) {
    check_render_memory(
        render_memory_bytes(rs.width, rs.height, scene.geometry->mesh().triangle_count()));
    int threads = opt.threads > 0 ? opt.threads : int(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    RenderResult result;
    result.stats.threads =
        int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    Image& film = result.film;
    film = Image(rs.width, rs.height, kNumChannels);
    film.channel_names.assign(kChannels, kChannels + kNumChannels);

    int tiles_x = (rs.width + kTile - 1) / kTile, tiles_y = (rs.height + kTile - 1) / kTile;
    int n_tiles = tiles_x * tiles_y;
    PathIntegrator integrator(scene, rs.max_depth, opt.strategy, rs.integrator);
    GaussianFilter filter;
    Progress progress(opt.label, uint64_t(n_tiles), "samples", opt.quiet);
    std::atomic<uint64_t> rays{0}, invalid{0};
    double cpu0 = process_cpu_seconds();

    tbb::parallel_for(
        tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& range) {
            EmbreeScene::set_thread_flags();
            Sampler sampler(uint32_t(rs.spp), rs.seed);
            for (int tile = range.begin(); tile != range.end(); ++tile) {
                int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
                int x1 = std::min(x0 + kTile, rs.width), y1 = std::min(y0 + kTile, rs.height);
                uint64_t tile_rays = 0, tile_invalid = 0;
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        Rgb L(0), albedo(0), shader(0);
                        Vec3 normal(0);
                        float depth = 0, alpha = 0, dq = 0, finger = -1, id = kIdBackground;
                        // Camera rays of 16 samples at a time go to Embree as one coherent
                        // packet; each path then continues on its own from its first hit.
                        for (int s0 = 0; s0 < rs.spp; s0 += kPacket) {
                            int n = std::min(kPacket, rs.spp - s0);
                            Ray rays[kPacket];
                            SurfaceHit hits[kPacket];
                            bool found[kPacket];
                            uint32_t resume_dim = 0;
                            for (int k = 0; k < n; ++k) {
                                sampler.start_pixel_sample(uint32_t(x), uint32_t(y),
                                                           uint32_t(s0 + k));
                                Vec2 offset = filter.sample(sampler.get_2d());
                                Vec2 lens =
                                    scene.camera.has_lens() ? sampler.get_2d() : Vec2(0.5f, 0.5f);
                                rays[k] = scene.camera.generate_ray(
                                    Vec2(float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y),
                                    lens);
                                resume_dim = sampler.dimension();
                            }
                            scene.geometry->intersect16(rays, n, hits, found);
                            for (int k = 0; k < n; ++k) {
                                int s = s0 + k;
                                sampler.start_pixel_sample(uint32_t(x), uint32_t(y), uint32_t(s),
                                                           resume_dim);
                                PathSample ps = integrator.li(rays[k], sampler,
                                                              found[k] ? &hits[k] : nullptr, true);
                                tile_rays += ps.rays;
                                if (!is_finite(ps.L)) {
                                    ++tile_invalid;
                                    continue;
                                }
                                L += ps.L;
                                if (s == 0) {
                                    finger = ps.hit ? ps.aovs.finger : -1.0f;
                                    id = float(ps.object_id);
                                }
                                if (ps.hit) {
                                    alpha += 1;
                                    albedo += ps.aovs.albedo;
                                    shader += ps.aovs.shader_albedo;
                                    dq += ps.aovs.dq;
                                    normal += ps.normal;
                                    depth += ps.depth;
                                }
                            }
                        }
                        float inv = 1.0f / float(rs.spp);
                        float* px = &film.pixels[(size_t(y) * rs.width + x) * kNumChannels];
                        Rgb c = L * inv;
                        px[0] = c.x;
                        px[1] = c.y;
                        px[2] = c.z;
                        px[3] = alpha * inv;
                        float inv_hit = alpha > 0 ? 1.0f / alpha : 0.0f;
                        Rgb a = albedo * inv_hit;
                        Vec3 n = length(normal) > 0 ? normalize(normal) : Vec3(0);
                        px[4] = a.x;
                        px[5] = a.y;
                        px[6] = a.z;
                        px[7] = n.x;
                        px[8] = n.y;
                        px[9] = n.z;
                        px[10] = depth * inv_hit;
                        Rgb sa = shader * inv_hit;
                        px[11] = sa.x;
                        px[12] = sa.y;
                        px[13] = sa.z;
                        px[14] = dq * inv_hit;
                        px[15] = finger;
                        px[16] = id;
                    }
                rays += tile_rays;
                invalid += tile_invalid;
                progress.advance(1, uint64_t(x1 - x0) * uint64_t(y1 - y0) * uint64_t(rs.spp));
            }
        });
    progress.finish();
    result.stats.seconds = progress.elapsed_s();
    result.stats.cpu_seconds = process_cpu_seconds() - cpu0;
    result.stats.samples = uint64_t(rs.width) * rs.height * rs.spp;
    result.stats.rays = rays;
    result.stats.invalid_samples = invalid;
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
