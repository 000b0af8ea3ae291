// The fit against synthetic captures with known truth: σh, the
// span of the eigen textures, zero force, leave-one-out error, registration and exposure.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "fitting/fit.h"
#include "fitting/photo.h"
#include "fitting/pigment.h"
#include "fitting/validate.h"
#include "synth_fixture.h"

using namespace blanch::fitting;
using blanch::Image;
using blanch::Rgb;

namespace {

struct Fitted {
    PreparedSet prepared;
    FitResult fit;
};

Fitted fit_dir(const std::string& dir, int resolution, bool reg = true, bool exposure = true) {
    FitOptions o;
    o.resolution = resolution;
    o.register_examples = reg;
    o.compensate_exposure = exposure;
    Fitted f{prepare_examples(read_example_set(dir), o), {}};
    f.fit = fit_model(f.prepared, o);
    return f;
}

nlohmann::json truth_of(const std::string& dir) {
    return nlohmann::json::parse(blanch::read_text_file(dir + "/truth.json"));
}

Rgb truth_sigma(const std::string& dir) {
    auto s = truth_of(dir)["sigma_h"];
    return Rgb(s[0].get<float>(), s[1].get<float>(), s[2].get<float>());
}

const std::string& noisy_set() {
    static const std::string d = fixture::synth_set("noisy", fixture::small_synth(2, 0.004));
    return d;
}
const Fitted& noisy_fit() {
    static const Fitted f = fit_dir(noisy_set(), 64);
    return f;
}

}  // namespace

TEST(Pigment, WithinOneDegreeWithoutNoise) {
    std::string dir = fixture::synth_set("clean", fixture::small_synth(1, 0.0));
    Fitted f = fit_dir(dir, 64);
    double angle = angle_degrees(f.fit.model.sigma_h, truth_sigma(dir));
    EXPECT_LT(angle, 1.0);
    EXPECT_GT(f.fit.model.sigma_h.x, 0);
    EXPECT_GT(f.fit.model.sigma_h.y, 0);
    EXPECT_GT(f.fit.model.sigma_h.z, 0);
    EXPECT_NEAR(blanch::length(f.fit.model.sigma_h), 1.0, 1e-5);
}

TEST(Pigment, WithinTwoDegreesWithDefaultNoise) {
    EXPECT_LT(angle_degrees(noisy_fit().fit.model.sigma_h, truth_sigma(noisy_set())), 2.0);
}

TEST(Pigment, RegistrationAndExposureCompensationUndoJitterAndDrift) {
    std::string dir = fixture::synth_set("jitter", fixture::small_synth(3, 0.004, 1.5, 0.02));
    Rgb truth = truth_sigma(dir);
    Fitted on = fit_dir(dir, 128, true, true);
    Fitted off = fit_dir(dir, 128, false, false);
    double a_on = angle_degrees(on.fit.model.sigma_h, truth),
           a_off = angle_degrees(off.fit.model.sigma_h, truth);
    EXPECT_LT(a_on, 2.0);
    EXPECT_GT(a_off, a_on + 1.0) << "on " << a_on << " deg, off " << a_off << " deg";
    // Each half on its own helps too.
    Fitted reg_only = fit_dir(dir, 128, true, false);
    EXPECT_GT(angle_degrees(reg_only.fit.model.sigma_h, truth), a_on);

    // The warps and gains found are the ones the generator applied.
    auto t = truth_of(dir);
    for (size_t i = 1; i < on.fit.model.examples.size(); ++i) {
        const ExampleRecord& e = on.fit.model.examples[i];
        auto tt = t["examples"][i]["warp"]["translation_px"];
        EXPECT_NEAR(e.warp.t[0], tt[0].get<double>(), 0.2) << e.image;
        EXPECT_NEAR(e.warp.t[1], tt[1].get<double>(), 0.2) << e.image;
        EXPECT_NEAR(e.exposure_gain, t["examples"][i]["exposure_gain"].get<double>(), 0.004)
            << e.image;
        EXPECT_LT(e.registration_rms_after, 0.6 * e.registration_rms_before) << e.image;
    }
}

// For each non-zero example, the angle (degrees) between its true Δq map and the map's
// projection on span(U) (U orthonormal over the mask), and the squared norms.
struct SpanCheck {
    std::vector<double> angle_deg, norm2, proj2;
};
SpanCheck span_check(const Fitted& f, const std::string& dir) {
    SpanCheck out;
    const FingertipModel& m = f.fit.model;
    const Image& mask = f.prepared.mask;
    for (size_t i = 1; i < m.examples.size(); ++i) {
        std::string stem = m.examples[i].image.substr(0, m.examples[i].image.size() - 4);
        Image truth = blanch::read_image(dir + "/truth/dq_" + stem + ".exr", false);
        truth = downsample(truth, m.width(), m.height());
        double proj[kMaxComponents] = {0, 0, 0, 0}, norm2 = 0;
        for (int p = 0; p < m.width() * m.height(); ++p) {
            if (mask.pixels[p] <= 0.5f) continue;
            double v = truth.pixels[p];
            norm2 += v * v;
            for (int k = 0; k < m.components; ++k) proj[k] += v * m.eigen.pixels[size_t(p) * 4 + k];
        }
        double p2 = 0;
        for (int k = 0; k < m.components; ++k) p2 += proj[k] * proj[k];
        out.angle_deg.push_back(std::acos(std::min(1.0, std::sqrt(p2 / norm2))) * 180 / M_PI);
        out.norm2.push_back(norm2);
        out.proj2.push_back(p2);
    }
    return out;
}

TEST(EigenTextures, SpanHoldsTheTrueQuantityChangesWithoutNoise) {
    std::string dir = fixture::synth_set("clean", fixture::small_synth(1, 0.0));
    SpanCheck c = span_check(fit_dir(dir, 64), dir);
    for (size_t i = 0; i < c.angle_deg.size(); ++i)
        EXPECT_LT(c.angle_deg[i], 2.0) << "example " << i + 1;
}

TEST(EigenTextures, SpanHoldsTheTrueQuantityChanges) {
    // With noise the weak components' eigen textures are noisy, so the smallest change (the
    // lowest force) loses most; the maps' energy as a whole must still be in the span.
    const Fitted& f = noisy_fit();
    const FingertipModel& m = f.fit.model;
    SpanCheck c = span_check(f, noisy_set());
    double n2 = 0, p2 = 0;
    for (size_t i = 0; i < c.angle_deg.size(); ++i) {
        EXPECT_LT(c.angle_deg[i], 8.0) << "example " << i + 1;
        n2 += c.norm2[i];
        p2 += c.proj2[i];
    }
    EXPECT_GT(p2 / n2, 0.995);
    EXPECT_LT(c.angle_deg.back(), 3.0);  // the largest change
    // Unit length over the pixels and mutually orthogonal.
    for (int a = 0; a < m.components; ++a)
        for (int b = 0; b < m.components; ++b) {
            double d = 0;
            for (int p = 0; p < m.width() * m.height(); ++p)
                d += double(m.eigen.pixels[size_t(p) * 4 + a]) * m.eigen.pixels[size_t(p) * 4 + b];
            EXPECT_NEAR(d, a == b ? 1.0 : 0.0, 1e-4);
        }
    // The automatic mask is Σ|U_k| normalised.
    float mx = *std::max_element(m.mask.pixels.begin(), m.mask.pixels.end());
    EXPECT_FLOAT_EQ(mx, 1.0f);
}

// The quantity change is measured from the reference (0 N) example, so that example's own
// coefficients are zero, and the spline leaves zero continuously as the force rises: at a force
// eps above the reference the coefficients are within 10x the steepest secant slope times eps
// (a spline through (0, 0) with a finite slope). Fails if the reference is not subtracted, or
// if the spline jumps as force leaves the reference (a smoothed fit not passing through zero).
TEST(Model, CoefficientsLeaveZeroContinuouslyAtTheReference) {
    const FingertipModel& m = noisy_fit().fit.model;
    for (int k = 0; k < kMaxComponents; ++k) EXPECT_EQ(m.examples[0].coefficients[k], 0.0);
    double slope = 0;
    for (size_t i = 1; i < m.examples.size(); ++i)
        for (int k = 0; k < m.components; ++k)
            slope = std::max(slope, std::abs(m.examples[i].coefficients[k]) /
                                        (m.examples[i].force_n - m.examples[0].force_n));
    ASSERT_GT(slope, 0.0);
    for (double eps : {1e-2, 1e-4, 1e-6}) {
        auto y = m.coefficients(m.examples[0].force_n + eps);
        for (int k = 0; k < m.components; ++k)
            EXPECT_LE(std::abs(y[k]), 10 * slope * eps) << "component " << k << " at +" << eps;
    }
    // And the synthesis at the reference is the base image.
    Image s = m.synthesize(m.examples[0].force_n);
    for (size_t i = 0; i < s.pixels.size(); i += 97)
        EXPECT_NEAR(s.pixels[i], m.base.pixels[i], 1e-6);
}

TEST(Model, SplineReproducesEveryExample) {
    const FingertipModel& m = noisy_fit().fit.model;
    for (const ExampleRecord& e : m.examples) {
        auto y = m.coefficients(e.force_n);
        for (int k = 0; k < m.components; ++k)
            EXPECT_NEAR(y[k], e.coefficients[k], 1e-5 * (1 + std::abs(e.coefficients[k])));
    }
    // Whitening grows with force: the first coefficient is monotone over the examples here.
    for (size_t i = 1; i < m.examples.size(); ++i)
        EXPECT_GT(m.examples[i].coefficients[0], m.examples[i - 1].coefficients[0]);
}

TEST(Validation, LeaveOneOutBeatsTheNaiveImage) {
    FitOptions o;
    o.resolution = 64;
    SetValidation v = validate_set(noisy_fit().prepared, o);
    ASSERT_EQ(v.loo.size(), 9u);
    for (const LeaveOneOut& r : v.loo)
        EXPECT_LT(r.relative_error, 1.0) << r.image << " at " << r.force_n << " N";
    const LeaveOneOut& interior = v.loo[v.loo.size() - 2];  // the largest force not at the end
    EXPECT_LT(interior.relative_error, 0.3) << interior.force_n << " N";
}

TEST(Validation, TwoSubjectsPigmentsDifferAsThePapersDo) {
    std::string a = fixture::synth_set("clean", fixture::small_synth(1, 0.0));
    std::string b = fixture::synth_set("subject3", fixture::small_synth(3, 0.0));
    FitOptions o;
    o.resolution = 64;
    std::vector<SetValidation> sets;
    for (const std::string& d : {a, b}) {
        SetValidation s;
        PreparedSet ps = prepare_examples(read_example_set(d), o);
        s.dir = d;
        s.model = fit_model(ps, o).model;
        s.analysis_mask = ps.mask;
        sets.push_back(s);
    }
    auto pairs = compare_sets(sets);
    ASSERT_EQ(pairs.size(), 1u);
    double truth = angle_degrees(truth_sigma(a), truth_sigma(b));  // ≈ 4.9°, paper: < 5°
    EXPECT_NEAR(pairs[0].sigma_h_angle_deg, truth, 1.0);
    EXPECT_GT(pairs[0].eigen0_pearson, 0.5);
}
