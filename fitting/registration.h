// Automatic registration of the examples to the zero-force image (the paper warped them by
// hand with Photoshop's Puppet Warp, section 3): a sub-pixel affine warp found by inverse-
// compositional Lucas-Kanade (Gauss-Newton) on a blurred image pyramid over the masked region.
//
// What is matched is not the colour but the part of the absorption α = −ln c orthogonal to
// the hemoglobin pigment σh: by the paper's eq. 3 that part is α_o, the other materials, which
// force does not change. So the blood moving does not pull the warp, and an exposure change
// (α shifted by a constant along (1,1,1)) only adds a constant, projected out per channel.
#pragma once
#include <array>
#include <vector>

#include "core/image.h"
#include "core/vec.h"

namespace blanch::fitting {

/// x' = A (x − c) + c + t in pixel coordinates (pixel centres at i + 0.5), c the image
/// centre: maps a reference pixel to where the same skin is in the example.
struct AffineWarp {
    std::array<double, 4> a{1, 0, 0, 1};  // row-major 2×2
    std::array<double, 2> t{0, 0};
    double cx = 0, cy = 0;
    Vec2 apply(double x, double y) const;
    /// Largest displacement of the four image corners, in pixels: the size of the warp.
    double max_displacement(int width, int height) const;
};

struct RegistrationResult {
    AffineWarp warp;
    double rms_before = 0;  // RMS of the bias-free α_o residual over the mask, identity warp
    double rms_after = 0;   // ... after registration (α units)
    int iterations = 0;
    bool converged = false;
};

/// The two registration channels of a linear RGB image: α projected on an orthonormal basis
/// of the plane orthogonal to sigma_h.
Image registration_channels(const Image& linear, Rgb sigma_h);

/// The reference side of the registration, computed once and shared by every example:
/// the blurred pyramid, its masked pixels, steepest-descent images and Gauss-Newton Hessians
/// (constant in the inverse-compositional algorithm).
class RegistrationTemplate {
  public:
    /// `reference` from registration_channels; `mask` 1 channel, > 0.5 = use.
    RegistrationTemplate(const Image& reference, const Image& mask);
    struct Level {
        Image ref, mask;
        double scale = 1;  // level-0 pixels per level pixel
        std::vector<int> pixels;
        std::vector<std::array<double, 6>> sd;  // per pixel and channel, bias projected out
        std::vector<double> hessian;            // 6×6
    };
    const std::vector<Level>& levels() const { return levels_; }
    int width() const { return levels_[0].ref.width; }
    int height() const { return levels_[0].ref.height; }

  private:
    std::vector<Level> levels_;
};

/// Registers `moving` (from registration_channels) to the template, starting from `initial`,
/// coarse to fine from pyramid level `coarsest` (clamped to the template's levels; the
/// default, all of them). A refinement from a warp already known to be close starts at 0.
RegistrationResult register_affine(const RegistrationTemplate& reference, const Image& moving,
                                   const AffineWarp& initial, int coarsest = 1 << 20);

/// Resamples `img` at warp(x) for every pixel x (Catmull-Rom bicubic, edges clamped), so the
/// result is in the reference's frame.
Image warp_image(const Image& img, const AffineWarp& warp);

}  // namespace blanch::fitting
