// Renders a scene to a film image with AOV layers, in parallel over 16x16 tiles with TBB.
// Each pixel's samples are taken in index order with a sampler seeded by (pixel, sample
// index, seed), and accumulated in that order: the image is bit-identical whatever the thread
// count. Non-finite samples are dropped and counted, never written to the film.
//
// Rounds: a plain render is one round of `spp` samples. Adaptive sampling
// (RenderSettings::noise_threshold > 0) and progressive rendering (a time limit, a per-round
// callback, a cancel flag: an interrupted render is a whole image) take the samples in rounds of
// multiples of 16 (one camera packet), so the same pixel gets the same packets either way: a
// threshold of 0 gives the plain render bit for bit. After each round every pixel's noise is
// estimated from its even and odd samples (two interleaved half buffers, as Cycles' adaptive
// sampler does), and RenderSettings::noise_metric says what the threshold T bounds:
// - image (default): the image's RMS error relative to its mean brightness mu. Each pixel
//   takes n_i ∝ sigma_i samples (Neyman allocation, the least summed squared error for the
//   samples taken), sigma_i the per-sample noise of its 8 neighbours, with the constant
//   that makes the expected error (T mu)^2 per pixel: a pixel stops once
//   n_i >= sigma_i sum_j sigma_j / (N (T mu)^2). The metric of `bench/equal_error.py`.
// - pixel: the relative error err = Σc |even − odd| / (2 max(Σc mean, floor)), floor = 10 %
//   of mu, so black pixels do not soak up samples; a pixel stops when its 8 neighbours are
//   below T. Dark regions end as clean as bright ones, at more samples.
// Both judge a pixel by its neighbours, not by its own samples, so that its sample count does
// not follow its own samples (which keeps a rare hit at full weight and loses the pixels that
// had none yet: a bias low), and both give every pixel a prior noise (the image's, times the
// rule of succession's 1/(n + 2)), so that a pixel whose neighbourhood has shown nothing yet
// still takes samples while the image does (renders/adaptive_stopping.h).
// Decisions are made between rounds, from the pixels' sums, so they too do not depend on the
// thread count.
//
// Checkpoints: every pixel's sums hold the whole packets it took, in sample order, and each
// pass over a round starts every pixel at its own sample count; so a render stopped anywhere
// and resumed (RenderOptions::resume) adds the same samples in the same order
// (renders/render_checkpoint.h).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/image.h"
#include "renders/image_tiles.h"
#include "renders/path_integrator.h"
#include "renders/render_checkpoint.h"
#include "scenes/scene.h"

namespace blanch {

struct RenderOptions {
    int threads = 0;  // 0: all cores
    bool quiet = false;
    LightStrategy strategy = LightStrategy::Mis;
    std::string label = "render";
    /// > 0: render progressive rounds and stop after the round (or, in the first round, the
    /// tile) during which this many seconds have passed; the film holds what was done.
    double time_limit_s = 0;
    /// Set from another thread (a signal handler) to stop the render: at the next camera
    /// packet once the first round is complete, so that every pixel holds at least the rounds
    /// completed before it and the image is whole. A render given a cancel flag renders
    /// progressive rounds (which, uncancelled, give the plain render bit for bit).
    const std::atomic<bool>* cancel = nullptr;
    /// Set to stop at the next camera packet even in the first round (the caller discards the
    /// film: the Python module's KeyboardInterrupt). The pixels not reached keep no samples.
    const std::atomic<bool>* abort = nullptr;
    /// Counts the render's progress as its progress bar does (samples taken, and those a
    /// resumed or adaptive render will not take), out of width x height x spp, for a caller
    /// polling from another thread (the Python module's progress callable).
    std::atomic<uint64_t>* samples_done = nullptr;
    /// Called with the film after every completed round of a progressive render.
    std::function<void(const Image& film, int round)> on_round;
    /// Checkpoints (renders/render_checkpoint.h). Called with the render's state when the
    /// render stops early (a cancel or the time limit), and between two passes every
    /// checkpoint_interval_s seconds: the workers stop at their next packet boundary, the
    /// state is handed over, and the round goes on where each pixel stopped (<= 0: after
    /// every packet, for tests). Forces progressive rounds (which a threshold of 0 renders
    /// as the plain render, bit for bit).
    std::function<void(const RenderState& state)> on_checkpoint;
    double checkpoint_interval_s = 60;
    /// A state to resume from (a checkpoint, or one handed to on_checkpoint): the render
    /// takes it over (moves from it) and goes on where it stopped; the image is the one an
    /// uninterrupted render gives, bit for bit. Checked against the settings first
    /// (check_render_state; std::invalid_argument if it does not fit). Forces progressive
    /// rounds.
    RenderState* resume = nullptr;
    /// Render only these pixels of the image (a tile, renders/image_tiles.h); width 0: the
    /// whole image. The film is the rectangle's size and each of its pixels takes the samples
    /// the whole render gives it (seeded by its place in the image), so with a fixed sample
    /// count it is that pixel bit for bit. Adaptive sampling's statistics (the brightness, the
    /// image metric's sum, the 3x3 neighbourhoods) are the rectangle's own. With
    /// RenderSettings::denoise the film keeps its half buffers undenoised: the merged image is
    /// denoised (blanch merge). Not with resume or checkpoints.
    PixelRect crop;
};

struct RenderStats {
    double seconds = 0;
    double cpu_seconds = 0;  // CPU time of the render loop, all threads
    uint64_t samples = 0;
    uint64_t rays = 0;
    uint64_t invalid_samples = 0;  // NaN/Inf radiance dropped
    uint64_t refused_rays = 0;     // non-finite rays Embree was never given (EmbreeScene guard)
    int threads = 0;
    int rounds = 0;
    double denoise_seconds = 0;  // of `seconds`: the denoiser's (RenderSettings::denoise)
    bool stopped_early = false;  // by the time limit or a cancel, before every sample was taken
    double mean_spp() const;
    int width = 0, height = 0;
};

/// Film channels: R G B A, albedo.R/G/B, N.X/Y/Z, Z (depth, metres; 0 where nothing was hit),
/// and the skin layers: shader.R/G/B (Figure 10 albedo), dq (hemoglobin quantity change),
/// finger (stia finger index of the pixel's first sample, -1 off the fingertips), and id (the
/// object ID of the first sample's first hit: 0 background, 1 hand, 2 held object; ObjectId),
/// and samples (the samples the pixel took: spp, or fewer where adaptive sampling stopped it
/// or a time limit ran out). With RenderSettings::denoise: the half buffers even.* and odd.*
/// (core/film_denoise.h) after them, R G B the denoised beauty and noisy.R/G/B the raw one
/// (the films a progressive render hands out per round stay raw).
struct RenderResult {
    Image film;
    RenderStats stats;
};

/// Bytes a render of `width` x `height` over `triangles` needs at its peak: the film (18 float
/// channels, 46 when denoising), a copy of it for writing, the per-pixel sums (33 floats), the
/// active mask and the adaptive sampler's two floats a pixel, the denoiser's buffers (about
/// 120 floats a pixel), the checkpoint built in memory before it is written (`checkpoint`:
/// checkpoint_bytes) and the BVH and mesh (about 200 bytes a triangle).
double render_memory_bytes(int width, int height, size_t triangles, bool denoise = false,
                           bool checkpoint = false);

/// Throws InputError (no file: the job as a whole) when `needed` exceeds `available` bytes,
/// with both figures, before anything is allocated. `available` < 0: MemAvailable from
/// /proc/meminfo (no check when it cannot be read).
void check_render_memory(double needed, double available = -1);

/// The sample counts at which the rounds of a render end (the last is spp): {spp} for a plain
/// render; for a progressive one first min(spp, min_spp rounded up to 16), then steps of a
/// quarter of the samples so far, in multiples of 16.
std::vector<int> round_ends(int spp, bool progressive, int min_spp);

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
