// Bump mapping of the skin from the baked height map (bsdf/bump_mapping.h, scenes/skin_relief.h)
// through the whole chain (bake → skin resources → material → integrator): a close-up of a
// fingertip pad shows the fingerprint ridges at their period in millimetres, and not without
// the bump; the bumped pad in a white furnace, bump doubled, still reflects its albedo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/atomic_file.h"
#include "geometry/gltf.h"
#include "renders/render_image.h"
#include "scenes/bake.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;
using namespace blanch;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The index finger's pad, seen straight on from 40 mm, 9° wide (about 6.3 mm), lit from one
// side by a rect light; the default job's hand and skin otherwise.
Image render_pad(int size, int spp, const nlohmann::json& material_extra, bool furnace) {
    const std::string data_dir = source_dir() + "/scenes";
    nlohmann::json doc = nlohmann::json::parse(read_text_file(data_dir + "/jobs/default.json"));
    GltfAsset asset = load_gltf(data_dir + "/assets/hand/right.glb");
    ReliefLayout layout = relief_layout(asset, finger_frames(asset, BakeOptions{}));
    const ReliefPad& pad = layout.pads[1];
    Vec3 eye = pad.centre + pad.palmar * 0.04f;
    Vec3 light = pad.centre + pad.palmar * 0.05f + pad.axis * 0.05f;
    doc["camera"] = {{"from", {eye.x, eye.y, eye.z}},
                     {"at", {pad.centre.x, pad.centre.y, pad.centre.z}},
                     {"up", {pad.axis.x, pad.axis.y, pad.axis.z}},
                     {"fov_deg", 9}};
    Vec3 ln = normalize(pad.centre - light);
    if (furnace) {
        doc["lights"] = nlohmann::json::array();
        doc["environment"] = {{"radiance", {1, 1, 1}}};
    } else {
        doc["lights"] = {{{"type", "rect"},
                          {"center", {light.x, light.y, light.z}},
                          {"normal", {ln.x, ln.y, ln.z}},
                          {"size", {0.02, 0.02}},
                          {"radiance", {20, 20, 20}}}};
        doc["environment"] = {{"radiance", {0.05, 0.05, 0.05}}};
    }
    doc.erase("forces");
    for (auto& [k, v] : material_extra.items()) doc["materials"]["default"][k] = v;
    doc["render"]["width"] = doc["render"]["height"] = size;
    doc["render"]["spp"] = spp;
    Job job = parse_job(doc.dump(), "<pad job>", data_dir + "/jobs");
    Scene scene = build_scene(job, asset);
    RenderOptions o;
    o.quiet = true;
    RenderResult r = render_image(scene, job.render, o);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    return r.film;
}

struct Spectrum {
    double peak_period_mm = 0;
    double band_power = 0;  // power between periods of 0.3 and 0.8 mm
};

// The luminance's power spectrum over the central W x W pixels (Hann window), with pixels
// converted to millimetres on the pad from the depth at the centre and the field of view.
Spectrum luminance_spectrum(const Image& f, int W, double fov_deg) {
    const int x0 = (f.width - W) / 2, y0 = (f.height - W) / 2;
    const double depth = f.at(f.width / 2, f.height / 2, 10);
    const double px_mm = 1000 * 2 * depth * std::tan(0.5 * fov_deg * kPi / 180) / f.width;
    std::vector<double> v(size_t(W) * W);
    double mean = 0;
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) {
            double l = 0.2126 * f.at(x0 + x, y0 + y, 0) + 0.7152 * f.at(x0 + x, y0 + y, 1) +
                       0.0722 * f.at(x0 + x, y0 + y, 2);
            mean += v[size_t(y) * W + x] = l;
        }
    mean /= double(W) * W;
    for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x)
            v[size_t(y) * W + x] = (v[size_t(y) * W + x] - mean) * std::sin(kPi * (x + 0.5) / W) *
                                   std::sin(kPi * (y + 0.5) / W) / mean;
    Spectrum s;
    double best = -1;
    for (int ky = -W / 2; ky < W / 2; ++ky)
        for (int kx = -W / 2; kx < W / 2; ++kx) {
            double k_mm = std::hypot(kx, ky) / (W * px_mm);  // cycles per mm
            if (k_mm < 1 / 0.8 || k_mm > 1 / 0.3) continue;
            double re = 0, im = 0;
            for (int y = 0; y < W; ++y)
                for (int x = 0; x < W; ++x) {
                    double ph = -2 * kPi * (double(kx) * x + double(ky) * y) / W;
                    re += v[size_t(y) * W + x] * std::cos(ph);
                    im += v[size_t(y) * W + x] * std::sin(ph);
                }
            double p = re * re + im * im;
            s.band_power += p;
            if (p > best) best = p, s.peak_period_mm = 1 / k_mm;
        }
    return s;
}

}  // namespace

// The ridges asked for (0.47 mm, scenes/skin_relief.h) are what the rendered pad shows, within
// 15 % (the pixel grid's own resolution of the period is about 5 %); a render without the bump
// ("bump_scale": 0, or a bump lost anywhere between the bake and the integrator) has under a
// tenth of the bumped render's power at ridge periods.
TEST(Bump, RenderedPadShowsTheRidgePeriodAndNotWithoutTheBump) {
    const double fov = 9;
    Image bumped = render_pad(128, 8, nlohmann::json::object(), false);
    Image flat = render_pad(128, 8, {{"bump_scale", 0}}, false);
    Spectrum b = luminance_spectrum(bumped, 64, fov), f = luminance_spectrum(flat, 64, fov);
    std::printf("ridge band power: bumped %.3g (peak at %.3f mm), flat %.3g\n", b.band_power,
                b.peak_period_mm, f.band_power);
    EXPECT_NEAR(b.peak_period_mm / 0.47, 1.0, 0.15);
    EXPECT_LT(f.band_power, 0.1 * b.band_power);
}

// The white furnace (no lights, uniform environment 1) over the bumped pad with the relief
// doubled: the median of beauty / shader albedo stays within 0.95-1.03 in both modes. The
// shadow-terminator term only darkens, and light lost to bumped normals tilted below the
// surface would show here.
TEST(Bump, BumpedSkinInTheWhiteFurnaceStillReflectsItsAlbedo) {
    for (const char* mode : {"shader", "subsurface"}) {
        Image f = render_pad(48, mode[0] == 's' && mode[1] == 'u' ? 32 : 16,
                             {{"bump_scale", 2}, {"mode", mode}}, true);
        std::vector<float> ratios[3];
        for (int y = 4; y + 4 < f.height; ++y)
            for (int x = 4; x + 4 < f.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    float shader = f.at(x, y, 11 + c);
                    if (f.at(x, y, 3) == 1.0f && shader > 0)
                        ratios[c].push_back(f.at(x, y, c) / shader);
                }
        for (int c = 0; c < 3; ++c) {
            ASSERT_GT(ratios[c].size(), 500u);
            auto mid = ratios[c].begin() + ratios[c].size() / 2;
            std::nth_element(ratios[c].begin(), mid, ratios[c].end());
            std::printf("%s channel %d: furnace median %.3f\n", mode, c, *mid);
            EXPECT_GT(*mid, 0.95f) << mode << " channel " << c;
            EXPECT_LT(*mid, 1.03f) << mode << " channel " << c;
        }
    }
}
