// Sparse outliers of a Monte Carlo image ("fireflies": a rare path of high weight, a few
// samples in a pixel's hundreds) split off its two half buffers and spread over the pixels
// around them. A regression denoiser keeps most of such a spike where it falls (its guide
// shows it as a pixel unlike its neighbours), and the spikes' energy, which is part of the
// image's expectation, then sits as bright blotches: at 16 spp on the hand most of the
// denoised error was within a pixel of one. The spike's excess is kept, not clamped: it is
// moved to its neighbours with weights that sum to one, so the image's sum is unchanged and
// the result is unbiased wherever the spikes' expected density is smooth over the spread.
//
// A half's value is an outlier where it exceeds (1 + margin) times the other half's largest
// value over the 3x3 pixels around it: the halves are independent, so a real highlight is in
// both and stays; a spike is in one. The excess above that bound is split off.
// (In the spirit of Zirr, Hanika and Dachsbacher 2018, "Re-weighting firefly samples for
// improved finite-sample Monte Carlo estimates", which spreads what a sample adds above a
// robust bound; here the bound comes from the other half buffer.)
//
// Deterministic: the spread visits the source pixels in raster order on one thread.
#pragma once
#include "core/planar_image.h"

namespace blanch {

struct OutlierParams {
    float margin = 0.05f;    // relative margin above the other half's 3x3 maximum
    int radius = 8;          // the spread's window radius, pixels
    float sigma_px = 4.0f;   // its Gaussian falloff with distance, pixels
    float tolerance = 0.2f;  // its e-fold relative colour difference in the guide
};

/// Subtracts from `half` (any channels) its excess over (1 + margin) times the 3x3 maximum of
/// `other`, per channel, and returns that excess.
PlanarImage split_outliers(PlanarImage& half, const PlanarImage& other, float margin);

/// Each pixel's `excess` moved to the pixels of the window around it that the `guide` (as many
/// channels) shows alike: weights exp(-d^2 / (2 sigma^2)) exp(-(|g_q - g_p| / |g_p|)^2 / tol^2),
/// normalised over each source's window, so the image's sum per channel is kept.
PlanarImage spread_outliers(const PlanarImage& excess, const PlanarImage& guide,
                            const OutlierParams& params);

}  // namespace blanch
