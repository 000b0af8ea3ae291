// How much to trust a fitted model: checks that catch junk input (`blanch fit` on noise
// photos with made-up forces, or on identical photos), each with a reason a person can act
// on. σh must be hemoglobin-like: within 25° of one of the paper's three subjects' σh
// (section 6) or their average; the first components must explain most of the variance of
// the quantity changes (a real blood change is a few smooth patterns, noise spreads evenly);
// the examples must differ from the zero-force one by more than a trace of Δq.
#pragma once
#include <string>
#include <vector>

#include "fitting/fit.h"

namespace blanch::fitting {

/// The paper's per-subject σh estimates (section 6), unit length up to rounding.
constexpr float kPaperSubjectSigmaH[3][3] = {
    {0.1584f, 0.7786f, 0.6072f}, {0.1905f, 0.7810f, 0.5948f}, {0.2386f, 0.7513f, 0.6153f}};

struct SanityThresholds {
    double max_sigma_h_angle_deg = 25;   // from the nearest of the paper's σh
    int leading_components = 2;          // the "first components"
    double min_leading_variance = 0.75;  // fraction they must explain
    double min_max_dq_rms = 0.003;       // RMS Δq over the mask of the most-changed example
};

struct SanityCheck {
    std::string name;  // "sigma_h", "variance", "difference"
    bool passed = true;
    std::string message;  // a sentence saying what was measured and, if failed, why it matters
};

struct FitSanity {
    double sigma_h_angle_deg = 0;  // to the nearest paper σh
    double leading_variance = 0;   // fraction explained by the leading components
    double max_dq_rms = 0;
    std::vector<SanityCheck> checks;
    bool passed() const;
    /// "trust: good ..." or "trust: LOW ..." with the failed checks' reasons.
    std::string summary() const;
};

/// Angle in degrees from `sigma_h` to the nearest of the paper's subject σh and their average.
double sigma_h_angle_to_paper_deg(Rgb sigma_h);

FitSanity check_fit(const PreparedSet& prepared, const FitResult& fit,
                    const SanityThresholds& thresholds = {});

}  // namespace blanch::fitting
