// Validation as the paper's section 6 does it: leave-one-out over every non-zero example
// (refit without it, synthesise at its force, compare with the naive zero-force image; the
// relative error of Figure 11 is MSE(synth, example) / MSE(naive, example) over the mask),
// and, across example sets, the angle between their σh and the Pearson correlation of their
// first eigen textures.
#pragma once
#include <string>
#include <vector>

#include "core/plot.h"
#include "fitting/fit.h"

namespace blanch::fitting {

struct LeaveOneOut {
    std::string image;
    double force_n = 0;
    double mse_model = 0, mse_naive = 0;  // linear RGB, over the analysis mask
    double relative_error = 0;            // mse_model / mse_naive
};

struct SetValidation {
    std::string dir;
    FingertipModel model;  // fitted on every example
    Image analysis_mask;
    std::vector<LeaveOneOut> loo;  // by increasing force
};

/// Registration is done once on the whole set (it only aligns photos); σh, exposure, PCA
/// and splines are refitted without the left-out example, and its exposure is compensated
/// with the refitted σh before it is compared.
SetValidation validate_set(const PreparedSet& prepared, const FitOptions& options);

struct SetComparison {
    int a = 0, b = 0;  // indices of the sets
    double sigma_h_angle_deg = 0;
    double eigen0_pearson = 0;  // over pixels analysed in both (b resampled to a's size)
};
std::vector<SetComparison> compare_sets(const std::vector<SetValidation>& sets);

/// Pearson correlation of two 1-channel images over pixels where both masks are > 0.5.
double masked_pearson(const Image& a, const Image& b, const Image& mask_a, const Image& mask_b);

std::string validation_table(const std::vector<SetValidation>& sets,
                             const std::vector<SetComparison>& pairs);
std::string validation_json(const std::vector<SetValidation>& sets,
                            const std::vector<SetComparison>& pairs);
/// A set's name in legends: the last component of its folder, trailing slashes ignored
/// ("sets/alice/" -> "alice").
std::string set_display_name(const std::string& dir);

/// Relative error against force, one curve per set, with the naive level (1).
PlotSpec validation_plot(const std::vector<SetValidation>& sets);

/// validation_plot written as PNG and an .svg twin.
void write_validation_plot(const std::string& path, const std::vector<SetValidation>& sets);

}  // namespace blanch::fitting
