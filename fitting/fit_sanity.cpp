// The fit's sanity checks (see fit_sanity.h).
#include "fitting/fit_sanity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fitting/pigment.h"

namespace blanch::fitting {

namespace {

std::string format(const char* f, double a, double b = 0, double c = 0) {
    char buf[512];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}

}  // namespace

bool FitSanity::passed() const {
    return std::all_of(checks.begin(), checks.end(), [](const SanityCheck& c) { return c.passed; });
}

std::string FitSanity::summary() const {
    std::string s;
    if (passed()) {
        s = format(
            "trust: good (sigma_h %.1f deg from the nearest hemoglobin estimate, the leading "
            "components explain %.1f%%, the most-changed example has RMS dq %.4f)\n",
            sigma_h_angle_deg, 100 * leading_variance, max_dq_rms);
        return s;
    }
    s = "trust: LOW, do not use this model without looking at the report:\n";
    for (const SanityCheck& c : checks)
        if (!c.passed) s += "  - " + c.message + "\n";
    return s;
}

double sigma_h_angle_to_paper_deg(Rgb sigma_h) {
    double best = angle_degrees(sigma_h, Rgb(kPaperSigmaH[0], kPaperSigmaH[1], kPaperSigmaH[2]));
    for (const auto& p : kPaperSubjectSigmaH)
        best = std::min(best, angle_degrees(sigma_h, Rgb(p[0], p[1], p[2])));
    return std::isfinite(best) ? best : 180.0;
}

FitSanity check_fit(const PreparedSet& ps, const FitResult& fr, const SanityThresholds& t) {
    FitSanity r;
    const FingertipModel& m = fr.model;

    r.sigma_h_angle_deg = sigma_h_angle_to_paper_deg(m.sigma_h);
    SanityCheck sigma{"sigma_h", r.sigma_h_angle_deg <= t.max_sigma_h_angle_deg, ""};
    sigma.message = format(
        "sigma_h is %.1f deg from the nearest of the paper's hemoglobin estimates (limit %.0f "
        "deg): the colour change between the photos does not look like blood moving",
        r.sigma_h_angle_deg, t.max_sigma_h_angle_deg);
    r.checks.push_back(sigma);

    const int lead = std::min(t.leading_components, m.components);
    for (int k = 0; k < lead; ++k) r.leading_variance += m.variance_explained[size_t(k)];
    SanityCheck var{"variance", r.leading_variance >= t.min_leading_variance, ""};
    var.message = format(
        "the first %.0f components explain %.1f%% of the variance (need %.0f%%): the changes "
        "between the examples are not a few smooth patterns, as noise or misaligned photos "
        "would give",
        lead, 100 * r.leading_variance, 100 * t.min_leading_variance);
    r.checks.push_back(var);

    for (const Image& dq : fr.dq) {
        double sum = 0;
        size_t n = 0;
        for (size_t p = 0; p < dq.pixels.size() && p < ps.mask.pixels.size(); ++p)
            if (ps.mask.pixels[p] > 0.5f) sum += double(dq.pixels[p]) * dq.pixels[p], ++n;
        if (n) r.max_dq_rms = std::max(r.max_dq_rms, std::sqrt(sum / double(n)));
    }
    SanityCheck diff{"difference", r.max_dq_rms >= t.min_max_dq_rms, ""};
    diff.message = format(
        "the examples barely differ from the zero-force photo (largest RMS hemoglobin change "
        "%.5f, need %.4f): are they the same photo, or were the forces not applied?",
        r.max_dq_rms, t.min_max_dq_rms);
    r.checks.push_back(diff);
    return r;
}

}  // namespace blanch::fitting
