// The fitting pipeline of paper section 4, from an example set folder to a FingertipModel:
// read and decode the photos to linear, downsample, mask, register every example to the
// zero-force one, then (fit_model) pigment σh with exposure compensation, quantity changes
// Δq, eigen textures by snapshot PCA, one spline per component, the automatic alpha mask.
// Preparation is separate from the fit so that leave-one-out validation refits many times
// from one preparation.
#pragma once
#include <string>
#include <vector>

#include "core/image.h"
#include "fitting/example_set.h"
#include "fitting/model.h"
#include "fitting/registration.h"

namespace blanch::fitting {

/// The paper's average pigment over three subjects (section 4.2): the direction the first
/// registration pass projects out before σh is known.
constexpr float kPaperSigmaH[3] = {0.19f, 0.77f, 0.61f};

struct FitOptions {
    int resolution = 256;  // longest side of the analysis images (never upsampled)
    int components = 4;    // M, 1..4
    bool register_examples = true;
    bool compensate_exposure = true;
    ForceSource force_source = ForceSource::Auto;
    // Fit the spline over contact state (fitting/contact_spline.h) when the set has contact
    // dimensions and leave-one-out says they help; false: the force-only model.
    bool contact_state = true;
};

/// The candidate contact dimensions of a set (force first; CoP, spread, DIP where every
/// example has them) and each example's point in them, rows in `used` order.
struct ContactPoints {
    std::vector<ContactDim> dims;
    std::vector<std::vector<double>> x;
};
ContactPoints contact_points(const ExampleSet& set, const std::vector<int>& used);

/// The examples at analysis resolution in the reference's frame (registered, clamped, not
/// yet exposure-compensated: exposure is estimated together with σh in fit_model).
struct PreparedSet {
    ExampleSet set;
    int input_width = 0, input_height = 0;
    std::vector<Image> linear;                     // 3 channels, linear RGB, [0] the reference
    std::vector<Image> alpha;                      // −ln(linear)
    Image mask;                                    // 1 channel, 0 or 1: the pixels analysed
    std::vector<RegistrationResult> registration;  // identity for [0] and when off
    double read_seconds = 0, register_seconds = 0;
};

/// Throws InputError naming the file: unreadable image, images of different sizes (the odd
/// one is named against the reference), a mask of another size, an empty mask.
PreparedSet prepare_examples(const ExampleSet& set, const FitOptions& options);

struct FitResult {
    FingertipModel model;
    std::vector<int> used;         // indices into the prepared set, by force
    std::vector<Image> corrected;  // used examples after exposure compensation (linear)
    std::vector<Image> dq;         // Δq_i (1 channel, zero outside the mask)
    double worst_reconstruction_rmse = 0;
    int pigment_iterations = 0;
    double contact_metric_seconds = 0;   // choosing the contact spline's metric by LOO
    int contact_metric_evaluations = 0;  // leave-one-out evaluations the search made
};

/// Fits on every prepared example except `leave_out` (an index > 0, or -1 for none).
FitResult fit_model(const PreparedSet& prepared, const FitOptions& options, int leave_out = -1);

/// Per-example mean squared linear-RGB difference over the mask (paper Figure 11's "absolute
/// error"); `mask` is 1 channel, > 0.5 used.
double masked_mse(const Image& a, const Image& b, const Image& mask);

/// The few lines `blanch fit` prints: σh, variance explained, worst reconstruction error,
/// how much to trust the model (fitting/fit_sanity.h),
/// registration and exposure per example.
std::string fit_summary(const PreparedSet& prepared, const FitResult& fit);

}  // namespace blanch::fitting
