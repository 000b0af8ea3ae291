// Renders a scene to a film image with AOV layers, in parallel over 16x16 tiles with TBB.
// Each pixel is computed start to finish by one task, its samples in index order, with a
// sampler seeded by (pixel, sample index, seed): the image is bit-identical whatever the
// thread count. Non-finite samples are dropped and counted, never written to the film.
#pragma once
#include <cstdint>

#include "core/image.h"
#include "renders/path_integrator.h"
#include "scenes/scene.h"

namespace blanch {

struct RenderOptions {
    int threads = 0;  // 0: all cores
    bool quiet = false;
    LightStrategy strategy = LightStrategy::Mis;
    std::string label = "render";
};

struct RenderStats {
    double seconds = 0;
    double cpu_seconds = 0;  // CPU time of the render loop, all threads
    uint64_t samples = 0;
    uint64_t rays = 0;
    uint64_t invalid_samples = 0;  // NaN/Inf radiance dropped
    int threads = 0;
};

/// Film channels: R G B A, albedo.R/G/B, N.X/Y/Z, Z (depth, metres; 0 where nothing was hit),
/// and the skin layers: shader.R/G/B (Figure 10 albedo), dq (hemoglobin quantity change),
/// finger (stia finger index of the pixel's first sample, -1 off the fingertips), and id (the
/// object ID of the first sample's first hit: 0 background, 1 hand, 2 held object; ObjectId).
struct RenderResult {
    Image film;
    RenderStats stats;
};

/// Bytes a render of `width` x `height` over `triangles` needs at its peak: the film (17 float
/// channels), a copy of it for writing, and the BVH and mesh (about 200 bytes a triangle).
double render_memory_bytes(int width, int height, size_t triangles);

/// Throws InputError (no file: the job as a whole) when `needed` exceeds `available` bytes,
/// with both figures, before anything is allocated. `available` < 0: MemAvailable from
/// /proc/meminfo (no check when it cannot be read).
void check_render_memory(double needed, double available = -1);

/// Renders the scene; checks the memory estimate first (check_render_memory).
RenderResult render_image(const Scene& scene, const RenderSettings& settings,
                          const RenderOptions& options);

/// Writes the film as an EXR (all layers) and an sRGB PNG preview of the beauty (scaled by
/// 2^exposure_ev) beside it (same stem, .png). The two are a set: both are written to
/// temporaries first and renamed only when both are complete (the PNG first), so a failed
/// preview leaves the previous EXR and PNG in place. Other formats: renders/render_output.h.
void write_render(const std::string& exr_path, const Image& film, double exposure_ev = 0.0);
std::string preview_path_for(const std::string& exr_path);
/// The film's beauty (its first three channels) scaled by 2^exposure_ev.
Image beauty_image(const Image& film, double exposure_ev = 0.0);

}  // namespace blanch
