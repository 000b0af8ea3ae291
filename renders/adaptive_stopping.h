// Adaptive sampling's stopping rule (renders/render_image.h describes the two metrics): after
// each round, from every pixel's two interleaved half sums, which pixels have had their share
// of samples. Decisions depend only on the sums, never on the thread count.
#pragma once
#include <cstdint>
#include <vector>

#include "renders/render_checkpoint.h"
#include "scenes/job.h"

namespace blanch {

/// Relative error of a pixel's mean from its two interleaved halves:
/// Σc |even − odd| / (2 max(Σc mean, floor)); infinite below two samples.
float relative_error(const PixelSums& p, float floor);

/// A pixel's per-sample variance (channel mean) from its two interleaved halves: their
/// difference has variance σ² (1/n_even + 1/n_odd). 0 below two samples.
float sample_variance(const PixelSums& p);

/// The image's mean per-sample variance over all pixels (a serial sum): the scale of the prior.
float image_sample_variance(const std::vector<PixelSums>& sums);

/// The per-sample variance a pixel is given after `n` samples whatever its own samples show:
/// the image's, times the rule of succession's chance 1/(n + 2) that a pixel whose n samples
/// showed no contribution has one. A pixel whose neighbourhood is flat so far (all zero, say)
/// still takes samples while the image does, fewer as it takes more (about n_typical^(2/3)
/// where a typical pixel takes n_typical), so a rare contribution (a caustic, a long walk, a
/// small light through a gap) is not locked out at min_spp.
float prior_variance(float image_variance, uint32_t n);

/// The relative error (as relative_error reads it) of a pixel of `n` samples at the prior
/// variance, relative to `brightness` (Σc mean, at least `floor`).
float prior_relative_error(uint32_t n, float brightness, float image_variance, float floor);

/// Pixel metric: a pixel goes on while one of its 8 neighbours has a relative error at or above
/// the threshold, or its error at the prior variance and its neighbours' brightness is. Not
/// its own error: its sample count then does not follow its own samples (a rare hit raises
/// its mean and its halves' difference), and its mean stays unbiased; a lone pixel noisier
/// than its neighbours makes them take the samples. Marks the active pixels that stop with 2.
/// `error` is scratch of one float a pixel.
void mark_stopping_pixel_metric(const std::vector<PixelSums>& sums, float floor, float threshold,
                                int width, int height, std::vector<uint8_t>& active,
                                std::vector<float>& error);

/// Image metric (Neyman allocation): the samples that minimise the image's summed squared
/// error for their number are n_i ∝ σ_i; the constant that makes that error (T μ)² per pixel
/// is Σ_j σ_j / (N (T μ)²). σ_i² is the noise of the pixel's 8 neighbours (one pixel's two
/// halves are too noisy an estimate alone, and noise varies smoothly), from every pixel's
/// sums, stopped or not, and at least the prior (prior_variance). Not the pixel's own: its
/// sample count then does not follow its own samples, and its mean stays unbiased. Marks the
/// active pixels that have their share with 2.
/// `variance` and `sigma` are scratch of one float a pixel.
void mark_stopping_image_metric(const std::vector<PixelSums>& sums, float brightness,
                                float threshold, int width, int height,
                                std::vector<uint8_t>& active, std::vector<float>& variance,
                                std::vector<float>& sigma);

/// The image's mean pixel brightness Σc L / n over all pixels (a serial sum, so the same
/// whatever the thread count), at least 1e-8: the scale of both metrics.
float mean_brightness(const std::vector<PixelSums>& sums);

/// After a round that ended at `end` samples (of `spp`): marks the pixels that stop by the
/// settings' metric and clears them from `active`. Returns the samples the stopped pixels
/// skip (spp − end each), for the progress count. `scratch_a` and `scratch_b` are one float a
/// pixel.
uint64_t stop_converged_pixels(const std::vector<PixelSums>& sums, const RenderSettings& rs,
                               float brightness, int end, std::vector<uint8_t>& active,
                               std::vector<float>& scratch_a, std::vector<float>& scratch_b);

}  // namespace blanch
