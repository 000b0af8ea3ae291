// First-order regression on features with NL-means weights, the filter of NFOR (Bitterli et
// al. 2016, "Nonlinearly Weighted First-order Regression for Denoising Monte Carlo
// Renderings", section 4; as in tungsten's src/denoiser, Regression.cpp). Around a centre
// pixel c the colour is fitted by weighted least squares as a linear function of
//     x_q = [1, (q - c) / R, f_q - f_c]          (f: the features, any number of channels)
// over the (2R+1)^2 window, each neighbour weighed by its NL-means weight from the guide
// (core/nl_means.h). The fit is collaborative: it predicts every pixel of its window, and a
// pixel's output is the weight-averaged prediction of every window that holds it.
//
// Speed: fits are made at centres on a grid of `stride` pixels (each pixel still gets the
// predictions of about ((2R+1)/stride)^2 fits), and one set of distances serves every
// bandwidth k. The normal equations get a relative ridge (Jacobi-scaled Tikhonov) so that a
// feature constant over the window drops out instead of making them singular.
//
// Deterministic for any thread count: each band of centre rows is computed alone and its
// predictions kept apart; a pixel sums the bands' contributions in band order.
#pragma once
#include <vector>

#include "core/planar_image.h"

namespace blanch {

struct RegressionParams {
    int patch_radius = 3;                  // F of the NL-means weights
    int window_radius = 7;                 // R of the regression window
    int stride = 2;                        // centres every `stride` pixels in x and y
    float variance_scale = 2.0f;           // guide variance multiplier (halves: 2 x the mean's)
    std::vector<float> ks = {0.5f, 1.0f};  // bandwidths: one output per k
    float ridge = 1e-3f;                   // relative to each feature's weighted energy
};

/// Filters the 3-channel `image` by the regression, weights from `guide` and
/// `guide_variance` (3 channels each), on `features` (any channels). All one size. Returns
/// one image per bandwidth in params.ks.
std::vector<PlanarImage> feature_regression(const PlanarImage& image, const PlanarImage& guide,
                                            const PlanarImage& guide_variance,
                                            const PlanarImage& features,
                                            const RegressionParams& params);

}  // namespace blanch
