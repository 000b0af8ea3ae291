// The appearance model over contact state: the N-D polyharmonic spline (exact at
// λ = 0, the force spline over force alone), its closed-form leave-one-out residuals against
// brute-force refits, the pressure grid's CoP and spread against their closed forms, and on
// synthetic captures: a capture varying the CoP gets a contact-state model whose leave-one-out
// error beats the force-only model at every off-centre example and whose metric recovers the
// generating length scales within a factor of 2 (CoP axes, DIP and spread; all four together
// with 60 examples); a force-only capture gets today's model; validation ablates each contact
// dimension (alone with the force, all together) and plots the error against each.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "fitting/contact_ablation.h"
#include "fitting/contact_metric.h"
#include "fitting/contact_spline.h"
#include "fitting/example_set.h"
#include "fitting/fit.h"
#include "fitting/model.h"
#include "fitting/pressure.h"
#include "fitting/spline.h"
#include "fitting/validate.h"
#include "synth_fixture.h"

using namespace blanch;
using namespace blanch::fitting;
namespace fs = std::filesystem;

namespace {

const std::vector<double> kForces = {0, 0.41, 1.15, 2.12, 3.26, 4.55, 5.99, 7.55, 9.22, 11};

/// A smooth test function of (force, cop_x, cop_y), one per component.
Coefficients field(const std::vector<double>& x) {
    double f = x[0], cx = x.size() > 1 ? x[1] : 0, cy = x.size() > 2 ? x[2] : 0;
    double a = 1 - std::exp(-f / 2.5);
    return {-3 * a * std::exp(-0.02 * (cx - 1) * (cx - 1)), a * (0.3 * cy + 0.1 * cx),
            0.5 * std::sin(0.3 * f) + 0.05 * cx * cy, 0.01 * f * f};
}

std::vector<std::vector<double>> scattered(int n, int d) {
    std::vector<std::vector<double>> x;
    for (int i = 0; i < n; ++i) {
        std::vector<double> p = {i == 0 ? 0.0 : 11.0 * std::pow(double(i) / (n - 1), 1.5)};
        for (int k = 1; k < d; ++k) p.push_back(4 * std::sin(1.7 * i * k + 0.3 * k));
        x.push_back(p);
    }
    return x;
}

/// The learned ratio s_a / s_b within a factor of 2 of the generating one.
void expect_scale_ratio(const ContactSpline& c, const nlohmann::json& truth, ContactDim a,
                        ContactDim b) {
    const auto& ls = truth["contact"]["length_scales"];
    auto at = [&](ContactDim d) {
        for (size_t k = 0; k < c.dims.size(); ++k)
            if (c.dims[k] == d) return c.scales[k];
        ADD_FAILURE() << contact_dim_name(d) << " not among the model's dimensions";
        return 1.0;
    };
    double generating =
        ls[contact_dim_name(a)].get<double>() / ls[contact_dim_name(b)].get<double>();
    double learned = at(a) / at(b);
    EXPECT_LT(learned, 2 * generating) << contact_dim_name(a) << " / " << contact_dim_name(b);
    EXPECT_GT(learned, 0.5 * generating) << contact_dim_name(a) << " / " << contact_dim_name(b);
}

SynthOptions contact_synth(bool cop) {
    SynthOptions o;
    o.width = o.height = 128;
    o.count = 30;
    o.seed = 3;
    o.vary_cop = cop;
    return o;
}

/// The fit of a synthetic contact capture at 128² (made once under `name`) and its truth.
struct SynthFit {
    FitResult fit;
    nlohmann::json truth;
};
SynthFit fit_synth(const std::string& name, const SynthOptions& so) {
    std::string dir = fixture::synth_set(name, so);
    FitOptions o;
    o.resolution = 128;
    SynthFit r{fit_model(prepare_examples(read_example_set(dir), o), o),
               nlohmann::json::parse(blanch::read_text_file(dir + "/truth.json"))};
    return r;
}

}  // namespace

TEST(ContactSpline, OverForceAloneIsTheForceSplineToFloatPrecision) {
    std::vector<std::vector<double>> x;
    std::vector<Coefficients> y;
    for (double f : kForces) {
        x.push_back({f});
        y.push_back(field({f}));
    }
    for (double scale : {1.0, 0.37, 8.0}) {
        ContactSpline c = ContactSpline::fit({ContactDim::Force}, x, y, {scale}, 0.0);
        for (int k = 0; k < kComponents; ++k) {
            std::vector<double> yk;
            for (const Coefficients& v : y) yk.push_back(v[k]);
            PolyharmonicSpline s = PolyharmonicSpline::fit(kForces, yk);
            for (double f = -1; f < 13; f += 0.1) {
                double a = c(std::vector<double>{f})[k], b = s(f);
                EXPECT_NEAR(a, b, 1e-6 * (1 + std::abs(b))) << "scale " << scale << " at " << f;
                EXPECT_EQ(float(a), float(b)) << "scale " << scale << " at " << f << " N";
            }
        }
    }
}

// At λ = 0 the spline interpolates its examples of a curved field in three contact
// dimensions; at λ > 0 it no longer does (it smooths). Fails if the kernel block, the tail or
// the metric of the fit and of the evaluation disagree, or if λ is ignored. (Away from the
// examples: ReproducesAnAffineChangeOutsideTheExamplesHull; at the reference:
// ContinuousAtTheReferenceForceWhenSmoothing.)
TEST(ContactSpline, InterpolatesItsExamplesAtLambdaZeroAndSmoothsAboveIt) {
    const std::vector<ContactDim> dims = {ContactDim::Force, ContactDim::CopX, ContactDim::CopY};
    const std::vector<double> scales = {1.0, 2.0, 1.5};
    auto x = scattered(20, 3);
    std::vector<Coefficients> y;
    for (const auto& p : x) y.push_back(field(p));
    ContactSpline c = ContactSpline::fit(dims, x, y, scales, 0.0);
    for (size_t i = 0; i < x.size(); ++i)
        for (int k = 0; k < kComponents; ++k)
            EXPECT_NEAR(c.evaluate_unclamped(x[i])[k], y[i][k], 1e-9 * (1 + std::abs(y[i][k])));
    // With λ > 0 it smooths a curved field: no longer exact at the examples.
    ContactSpline r = ContactSpline::fit(dims, x, y, scales, 10.0);
    double worst = 0;
    for (size_t i = 1; i < x.size(); ++i)
        worst = std::max(worst, std::abs(r.evaluate_unclamped(x[i])[0] - y[i][0]));
    EXPECT_GT(worst, 1e-4);
}

TEST(ContactSpline, ContinuousAtTheReferenceForceWhenSmoothing) {
    // A change that is zero at the reference (0 N), as the fit's PCA coefficients are.
    auto x = scattered(20, 3);
    std::vector<Coefficients> y;
    for (const auto& p : x) {
        Coefficients v = field(p);
        for (double& c : v) c *= 1 - std::exp(-p[0] / 2.5);
        y.push_back(v);
    }
    const std::vector<ContactDim> dims = {ContactDim::Force, ContactDim::CopX, ContactDim::CopY};
    for (double lambda : {0.5, 10.0})
        for (double gate : {0.0, 2.0}) {
            ContactSpline c = ContactSpline::fit(dims, x, y, {1.0, 2.0, 1.5}, lambda, gate);
            // The reference is not smoothed away: the spline passes through it.
            for (int k = 0; k < kComponents; ++k)
                EXPECT_NEAR(c.evaluate_unclamped(x[0])[k], 0.0, 1e-9) << lambda << " " << gate;
            // Leaving the reference force, at the reference's CoP and elsewhere, y starts from
            // zero: within the spline's slope times 1e-6 N.
            for (const std::vector<double>& cop :
                 {std::vector<double>{x[0][1], x[0][2]}, std::vector<double>{3.0, -2.0},
                  std::vector<double>{-1.0, 1.5}}) {
                const Coefficients at = c(std::vector<double>{1e-6, cop[0], cop[1]});
                for (int k = 0; k < kComponents; ++k)
                    EXPECT_NEAR(at[k], 0.0, 1e-4)
                        << "lambda " << lambda << " gate " << gate << " cop " << cop[0] << ","
                        << cop[1] << " component " << k;
            }
        }
}

TEST(ContactSpline, ReproducesAnAffineChangeOutsideTheExamplesHull) {
    // The CoP moves with the force in these examples (cop_x ≈ 0.4 F), so their hull is a thin
    // band; the corners (high force, low cop_x) and (low force, high cop_x) are inside the
    // bounding box, far outside the hull. A change affine in the metric coordinates, zero at
    // 0 N, is reproduced there exactly, smoothed or not (the affine part carries it).
    std::vector<std::vector<double>> x;
    for (int i = 0; i < 12; ++i) {
        const double f = 11.0 * i / 11;
        x.push_back({f, 0.4 * f + 0.3 * std::sin(2.1 * i)});
    }
    const std::vector<double> scales = {1.5, 0.8};
    const double gate = 2.0;
    const std::vector<double> centre = contact_centre(x);
    auto change = [&](const std::vector<double>& p) {
        const std::vector<double> z = contact_metric_point(p, scales, gate, centre);
        return Coefficients{0.7 * z[0] - 0.2 * z[1], 0.1 * z[0] + 0.5 * z[1], -0.3 * z[1],
                            0.05 * z[0]};
    };
    std::vector<Coefficients> y;
    for (const auto& p : x) y.push_back(change(p));
    for (double lambda : {0.0, 5.0}) {
        ContactSpline c =
            ContactSpline::fit({ContactDim::Force, ContactDim::CopX}, x, y, scales, lambda, gate);
        for (const std::vector<double>& p :
             {std::vector<double>{10.5, 0.0}, std::vector<double>{1.0, 4.0},
              std::vector<double>{6.0, 0.1}, std::vector<double>{0.5, 4.2}}) {
            const Coefficients want = change(p), got = c(p);
            for (int k = 0; k < kComponents; ++k)
                EXPECT_NEAR(got[k], want[k], 1e-8)
                    << "lambda " << lambda << " at " << p[0] << " N, cop_x " << p[1];
        }
    }
}

TEST(ContactSpline, ClosedFormLeaveOneOutEqualsRefittingWithoutTheExample) {
    auto x = scattered(16, 3);
    std::vector<Coefficients> y;
    for (const auto& p : x) y.push_back(field(p));
    const std::vector<ContactDim> dims = {ContactDim::Force, ContactDim::CopX, ContactDim::CopY};
    for (double lambda : {0.0, 0.5}) {
        std::vector<double> loo = contact_loo_errors(x, y, {1.0, 3.0, 2.0}, lambda);
        EXPECT_EQ(loo[0], 0.0);  // the reference is never left out
        for (size_t i = 1; i < x.size(); ++i) {
            auto xs = x;
            auto ys = y;
            xs.erase(xs.begin() + long(i));
            ys.erase(ys.begin() + long(i));
            ContactSpline c = ContactSpline::fit(dims, xs, ys, {1.0, 3.0, 2.0}, lambda);
            Coefficients p = c.evaluate_unclamped(x[i]);
            double e2 = 0;
            for (int k = 0; k < kComponents; ++k) e2 += (p[k] - y[i][k]) * (p[k] - y[i][k]);
            EXPECT_NEAR(loo[i], e2, 1e-8 * (1 + e2)) << "example " << i << " lambda " << lambda;
        }
    }
}

TEST(ContactPressure, SpreadAndCopMatchTheClosedForm) {
    const double p = kTaxelPitchMm;
    PressureGrid one;
    one.pressure_kpa[1][2] = 50;
    ContactForce f1 = force_from_pressure(one);
    EXPECT_NEAR(f1.cop_x_mm, 0.5 * p, 1e-12);
    EXPECT_NEAR(f1.cop_y_mm, -0.5 * p, 1e-12);
    EXPECT_NEAR(f1.spread_mm, 0.0, 1e-12);  // one taxel: a point contact
    PressureGrid two;                       // two equal neighbours: each half a pitch from the CoP
    two.pressure_kpa[2][0] = two.pressure_kpa[2][1] = 20;
    ContactForce f2 = force_from_pressure(two);
    EXPECT_NEAR(f2.cop_x_mm, -1.0 * p, 1e-12);
    EXPECT_NEAR(f2.spread_mm, 0.5 * p, 1e-12);
    PressureGrid flat;  // uniform: per axis the variance of {-1.5, -.5, .5, 1.5} pitches, 1.25
    for (auto& row : flat.pressure_kpa) row.fill(7);
    EXPECT_NEAR(force_from_pressure(flat).spread_mm, std::sqrt(2.5) * p, 1e-12);
    PressureGrid corners;  // 3:1 on opposite corners
    corners.pressure_kpa[0][0] = 30;
    corners.pressure_kpa[3][3] = 10;
    ContactForce fc = force_from_pressure(corners);
    const double diag = 3 * std::sqrt(2.0) * p;  // corner to corner
    EXPECT_NEAR(fc.cop_x_mm, (-1.5 * 30 + 1.5 * 10) / 40 * p, 1e-12);
    EXPECT_NEAR(fc.spread_mm, diag * std::sqrt(0.75 * 0.25), 1e-9);
}

TEST(ContactPressure, ForcesCsvContactColumnsAreReadAndChecked) {
    std::string dir = fixture::synth_set("contact_cop", contact_synth(true));
    ExampleSet from_csv = read_example_set(dir, ForceSource::Csv);
    ExampleSet from_grids = read_example_set(dir, ForceSource::Pressure);
    ASSERT_EQ(from_csv.examples.size(), from_grids.examples.size());
    for (size_t i = 0; i < from_csv.examples.size(); ++i) {
        const Example &a = from_csv.examples[i], &b = from_grids.examples[i];
        // The grids give the spread too; a set varying only the CoP does not list it.
        EXPECT_TRUE(a.has_cop && !a.has_spread && b.has_spread);
        EXPECT_GT(b.spread_mm, i == 0 ? -1.0 : 1.0);
        EXPECT_NEAR(a.cop_x_mm, b.cop_x_mm, 1e-3);
        EXPECT_NEAR(a.cop_y_mm, b.cop_y_mm, 1e-3);
    }
    // Out of range or half a CoP: an error naming the file and line.
    fs::path bad = fixture::scratch_dir() / "contact_bad";
    fs::remove_all(bad);
    fs::copy(dir, bad, fs::copy_options::recursive);
    const std::string csv = (bad / "forces.csv").string();
    blanch::write_text_file(csv,
                            "image,force_n,cop_x_mm,cop_y_mm\nex00.png,0,0,0\n"
                            "ex01.png,1,0,35\n");
    try {
        read_example_set(bad.string(), ForceSource::Csv);
        FAIL() << "cop 35 mm accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), csv);
        EXPECT_EQ(e.line(), 3);
    }
    blanch::write_text_file(csv, "image,force_n,cop_x_mm\nex00.png,0,0\nex01.png,1,2\n");
    EXPECT_THROW(read_example_set(bad.string(), ForceSource::Csv), InputError);
    blanch::write_text_file(csv, "image,force_n,dip_deg\nex00.png,0,0\nex01.png,1,200\n");
    EXPECT_THROW(read_example_set(bad.string(), ForceSource::Csv), InputError);
}

TEST(ContactModel, VaryingCopBeatsForceOnlyAtEveryOffCentreExampleAndRecoversTheScales) {
    std::string dir = fixture::synth_set("contact_cop", contact_synth(true));
    FitOptions o;
    o.resolution = 128;
    PreparedSet ps = prepare_examples(read_example_set(dir), o);
    FitResult fit = fit_model(ps, o);
    ASSERT_TRUE(fit.model.contact.has_value());
    const ContactSpline& c = fit.model.contact->spline;
    ASSERT_EQ(c.dims.size(), 3u);
    EXPECT_EQ(c.dims[1], ContactDim::CopX);
    EXPECT_EQ(c.dims[2], ContactDim::CopY);

    // Per example, the closed-form leave-one-out error of both models.
    ContactPoints cp = contact_points(ps.set, fit.used);
    std::vector<Coefficients> y;
    for (const ExampleRecord& e : fit.model.examples) {
        Coefficients v{};
        for (int k = 0; k < kComponents; ++k) v[k] = e.coefficients[k];
        y.push_back(v);
    }
    std::vector<std::vector<double>> x1;
    for (const auto& p : cp.x) x1.push_back({p[0]});
    std::vector<double> contact = contact_loo_errors(cp.x, y, c.scales, c.lambda, c.gate_n);
    std::vector<double> force_only = contact_loo_errors(x1, y, {1.0}, 0.0);
    int off_centre = 0;
    for (size_t i = 1; i < cp.x.size(); ++i) {
        if (std::hypot(cp.x[i][1], cp.x[i][2]) < 1.0) continue;  // within 1 mm of the centre
        ++off_centre;
        EXPECT_LT(contact[i], force_only[i])
            << "example " << i << " at " << cp.x[i][0] << " N, cop (" << cp.x[i][1] << ", "
            << cp.x[i][2] << ") mm";
    }
    EXPECT_GT(off_centre, 20);

    // The learned scales against the generating ones (truth.json). A metric is defined up to a
    // common factor (contact_metric.h), and the force enters the generating model through
    // saturating profiles, not a length, so the scales are compared as ratios between the
    // contact dimensions: here cop_x to cop_y (the distal whitening's widths across and along).
    auto truth = nlohmann::json::parse(blanch::read_text_file(dir + "/truth.json"));
    expect_scale_ratio(c, truth, ContactDim::CopX, ContactDim::CopY);
    // Rendering at a contact state: the spline, not the force spline; absent fields default.
    ContactState s;
    s.force_n = 8;
    s.cop_mm = {3, -2};
    s.fields = kContactForce | kContactCop;
    auto yc = fit.model.coefficients(s);
    auto yf = fit.model.coefficients(8.0);
    EXPECT_NE(yc, yf);
    ContactState zero;
    zero.cop_mm = {3, -2};
    zero.fields = kContactCop;
    EXPECT_EQ(fit.model.coefficients(zero), (std::array<float, kMaxComponents>{}));

    // model.json keeps it (version 2); the loaded model evaluates the same.
    std::string out = (fixture::scratch_dir() / "contact_model").string();
    save_model(fit.model, out);
    FingertipModel m = load_model(out);
    ASSERT_TRUE(m.contact.has_value());
    EXPECT_EQ(m.contact->spline.dims, c.dims);
    EXPECT_EQ(m.coefficients(s), yc);
}

/// The force-only synthetic capture with a forces.csv of image,force_n alone.
std::string force_only_set() {
    std::string made = fixture::synth_set("contact_force_only", contact_synth(false));
    fs::path dir = fixture::scratch_dir() / "contact_force_only_csv";
    if (!fs::exists(dir)) {
        fs::copy(made, dir, fs::copy_options::recursive);
        ExampleSet set = read_example_set(made, ForceSource::Csv);
        std::string csv = "image,force_n\n";
        char line[96];
        for (const Example& e : set.examples) {
            std::snprintf(line, sizeof line, "%s,%.9g\n", e.image_name.c_str(), e.force_n);
            csv += line;
        }
        blanch::write_text_file((dir / "forces.csv").string(), csv);
    }
    return dir.string();
}

TEST(ContactModel, VaryingDipOrSpreadRecoversItsScaleAgainstTheCops) {
    // DIP flexion and the CoP along the pad shift the same pattern along the finger, by
    // kSynthDipGain per degree and kSynthCopGain per mm: their scales' ratio is the gains'.
    // The spread narrows the patterns (docs/synth.md); its generating scale is the spread
    // change that alters the profile as much as a one-sigma shift.
    for (ContactDim d : {ContactDim::Dip, ContactDim::Spread}) {
        SynthOptions so = contact_synth(true);
        so.vary_dip = d == ContactDim::Dip;
        so.vary_spread = d == ContactDim::Spread;
        SynthFit r = fit_synth(so.vary_dip ? "contact_cop_dip" : "contact_cop_spread", so);
        ASSERT_TRUE(r.fit.model.contact.has_value()) << contact_dim_name(d);
        expect_scale_ratio(r.fit.model.contact->spline, r.truth, d, ContactDim::CopY);
        EXPECT_LT(r.fit.model.contact->loo, 0.1 * r.fit.model.contact->force_only_loo)
            << contact_dim_name(d);
    }
}

TEST(ContactModel, ForceOnlyCaptureGivesTodaysModel) {
    std::string dir = force_only_set();
    FitOptions o;
    o.resolution = 64;
    PreparedSet ps = prepare_examples(read_example_set(dir), o);
    FitResult with = fit_model(ps, o);
    o.contact_state = false;
    FitResult without = fit_model(ps, o);
    EXPECT_FALSE(with.model.contact.has_value());
    for (double f = -1; f < 13; f += 0.25) {
        EXPECT_EQ(with.model.coefficients(f), without.model.coefficients(f)) << f;
        ContactState s;
        s.force_n = f;
        s.cop_mm = {2, 2};
        s.fields = kContactForce | kContactCop;
        EXPECT_EQ(with.model.coefficients(s), without.model.coefficients(f)) << f;
    }
}

TEST(ContactModel, VersionOneModelFilesStillLoad) {
    std::string dir = force_only_set();
    FitOptions o;
    o.resolution = 64;
    FitResult fit = fit_model(prepare_examples(read_example_set(dir), o), o);
    std::string out = (fixture::scratch_dir() / "contact_v1").string();
    save_model(fit.model, out);
    auto j = nlohmann::json::parse(blanch::read_text_file(out + "/model.json"));
    j["version"] = 1;
    blanch::write_text_file(out + "/model.json", j.dump(2));
    FingertipModel m = load_model(out);
    EXPECT_FALSE(m.contact.has_value());
    EXPECT_EQ(m.coefficients(6.0), fit.model.coefficients(6.0));
    j["version"] = 3;
    blanch::write_text_file(out + "/model.json", j.dump(2));
    EXPECT_THROW(load_model(out), InputError);
}

TEST(ContactModel, ValidationComparesContactStateWithForceAloneOnTheSameExamples) {
    std::string dir = fixture::synth_set("contact_cop", contact_synth(true));
    FitOptions o;
    o.resolution = 64;
    SetValidation v = validate_set(prepare_examples(read_example_set(dir), o), o);
    double force_only = 0, contact = 0;
    for (const LeaveOneOut& r : v.loo) {
        EXPECT_TRUE(r.has_contact) << r.image;
        EXPECT_TRUE(r.contact.has(kContactCop));
        force_only += r.relative_error;
        contact += r.relative_error_contact;
    }
    EXPECT_LT(contact, 0.5 * force_only);
    std::string table = validation_table({v}, {});
    EXPECT_NE(table.find("mean relative error: force-only"), std::string::npos) << table;
    auto j = nlohmann::json::parse(validation_json({v}, {}));
    EXPECT_TRUE(j["sets"][0]["leave_one_out"][0].contains("relative_error_contact"));
    EXPECT_EQ(validation_plot({v}).series.size(), 3u);  // force only, contact state, naive
    // Varying one group of contact dimensions, there is no variant but the contact model
    // itself: its panels are the error against force and against the CoP.
    EXPECT_TRUE(v.ablations.empty());
    EXPECT_EQ(contact_validation_panels({v}).size(), 2u);
}

TEST(ContactModel, ValidationAblatesEachContactDimensionAndPlotsTheErrorAgainstIt) {
    // CoP and DIP both move the truth's patterns (docs/synth.md): with both, the model beats
    // either alone, and the CoP, the larger shift, alone beats force alone.
    SynthOptions so = contact_synth(true);
    so.vary_dip = true;
    std::string dir = fixture::synth_set("contact_cop_dip", so);
    FitOptions o;
    o.resolution = 64;
    SetValidation v = validate_set(prepare_examples(read_example_set(dir), o), o);
    ASSERT_EQ(v.ablations.size(), 3u);
    EXPECT_EQ(v.ablations[0].name, "force + cop");
    EXPECT_EQ(v.ablations[1].name, "force + dip");
    EXPECT_EQ(v.ablations[2].name, "force + cop + dip (all)");
    EXPECT_EQ(v.ablations[2].dims, (std::vector<ContactDim>{ContactDim::Force, ContactDim::CopX,
                                                            ContactDim::CopY, ContactDim::Dip}));
    std::vector<std::vector<double>> e(3);
    std::vector<double> force_only;
    for (const LeaveOneOut& r : v.loo) {
        ASSERT_EQ(r.relative_error_ablation.size(), 3u) << r.image;
        for (size_t a = 0; a < 3; ++a) {
            EXPECT_TRUE(std::isfinite(r.relative_error_ablation[a])) << r.image << " " << a;
            e[a].push_back(r.relative_error_ablation[a]);
        }
        force_only.push_back(r.relative_error);
    }
    const double cop = mean_finite(e[0]), dip = mean_finite(e[1]), all = mean_finite(e[2]);
    EXPECT_LT(cop, mean_finite(force_only));
    EXPECT_LT(all, cop);
    EXPECT_LT(all, dip);

    std::string table = validation_table({v}, {});
    EXPECT_NE(table.find("force + cop + dip (all)"), std::string::npos) << table;
    auto j = nlohmann::json::parse(validation_json({v}, {}));
    const auto& ja = j["sets"][0]["contact_ablation"];
    ASSERT_EQ(ja.size(), 3u);
    EXPECT_EQ(ja[1]["name"], "force + dip");
    EXPECT_EQ(ja[1]["dims"], (nlohmann::json{"force_n", "dip_deg"}));
    EXPECT_EQ(ja[1]["relative_error"].size(), v.loo.size());
    EXPECT_NEAR(ja[1]["mean_relative_error"].get<double>(), dip, 1e-12);

    // The panels: the ablation against force, then the error against the CoP and the DIP
    // (no spread in this capture), each with the force-only and contact-state models.
    std::vector<blanch::PlotSpec> panels = contact_validation_panels({v});
    ASSERT_EQ(panels.size(), 3u);
    std::vector<std::string> labels;
    for (const blanch::PlotSeries& ps : panels[0].series) labels.push_back(ps.label);
    ASSERT_EQ(labels.size(), 6u);  // force only, 3 variants, as fitted, naive
    EXPECT_EQ(labels[2].rfind("force + dip (mean ", 0), 0u) << labels[2];
    EXPECT_NE(panels[1].x_label.find("CoP"), std::string::npos);
    EXPECT_NE(panels[2].x_label.find("DIP"), std::string::npos);
    // Each point of the DIP panel is an example's DIP and log10 relative error.
    ASSERT_EQ(panels[2].series[0].x.size(), v.loo.size());
    EXPECT_NEAR(panels[2].series[0].x[3], v.loo[3].contact.dip_deg, 1e-12);
    EXPECT_NEAR(panels[2].series[1].y[3], std::log10(v.loo[3].relative_error_contact), 1e-12);
}

TEST(ContactModel, AblationVariantsForThreeGroups) {
    std::vector<ContactDim> dims = {ContactDim::Force, ContactDim::CopX, ContactDim::CopY,
                                    ContactDim::Spread, ContactDim::Dip};
    std::vector<std::vector<double>> x = {{0, 0, 0, 3, 10}, {1, 1, 0, 3, 12}, {2, 0, 1, 4, 10}};
    EXPECT_EQ(
        varying_contact_groups(dims, x),
        (std::vector<ContactGroup>{ContactGroup::Cop, ContactGroup::Spread, ContactGroup::Dip}));
    // A constant column is not a group the capture varies; cop_y constant takes the CoP out.
    for (auto& r : x) r[2] = 0.5;
    EXPECT_EQ(varying_contact_groups(dims, x),
              (std::vector<ContactGroup>{ContactGroup::Spread, ContactGroup::Dip}));
    std::vector<ContactAblation> a =
        contact_ablations({ContactGroup::Cop, ContactGroup::Spread, ContactGroup::Dip});
    std::vector<std::string> names;
    for (const ContactAblation& v : a) names.push_back(v.name);
    EXPECT_EQ(names,
              (std::vector<std::string>{
                  "force + cop", "force + spread", "force + dip",
                  "force + spread + dip (without cop)", "force + cop + dip (without spread)",
                  "force + cop + spread (without dip)", "force + cop + spread + dip (all)"}));
    EXPECT_EQ(a[3].kind, ContactAblation::Kind::Dropped);
    EXPECT_TRUE(contact_ablations({ContactGroup::Dip}).empty());
}

TEST(ContactModel, VaryingCopSpreadAndDipRecoversEveryScaleWithSixtyExamples) {
    // The spread narrows the patterns (docs/synth.md); its generating scale is the spread
    // change that alters the profile as much as a one-sigma shift. With all four contact
    // dimensions and 30 examples the metric may leave one out (scale x100: docs/fitting.md);
    // with 60 every ratio to cop_y is within a factor of 2.
    SynthOptions so = contact_synth(true);
    so.vary_spread = so.vary_dip = true;
    so.count = 60;
    SynthFit r = fit_synth("contact_all60", so);
    ASSERT_TRUE(r.fit.model.contact.has_value());
    const ContactSpline& c = r.fit.model.contact->spline;
    ASSERT_EQ(c.dims.size(), 5u);
    for (ContactDim d : {ContactDim::CopX, ContactDim::Spread, ContactDim::Dip})
        expect_scale_ratio(c, r.truth, d, ContactDim::CopY);
    EXPECT_LT(r.fit.model.contact->loo, 0.1 * r.fit.model.contact->force_only_loo);
}

TEST(ContactModel, ValidateCommandWritesTheContactPlots) {
    std::string dir = fixture::synth_set("contact_cop", contact_synth(true));
    fs::path out = fixture::scratch_dir() / "contact_validate_cli";
    fs::remove_all(out);
    fixture::CommandResult r =
        fixture::run_blanch("validate \"" + dir + "\" -o \"" + out.string() + "\" --resolution 32");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("contact state against force alone"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out / "validation_contact.png")) << r.output;
    EXPECT_TRUE(fs::exists(out / "validation_contact.svg"));
    // A force-only set writes no contact plot.
    fs::path plain = fixture::scratch_dir() / "contact_validate_cli_plain";
    fs::remove_all(plain);
    r = fixture::run_blanch("validate \"" + force_only_set() + "\" -o \"" + plain.string() +
                            "\" --resolution 32");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(plain / "validation.png"));
    EXPECT_FALSE(fs::exists(plain / "validation_contact.png"));
}
