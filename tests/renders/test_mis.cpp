// MIS: next event estimation only, BSDF sampling only and their power-heuristic combination
// are three estimators of the same integral; their images must agree within noise.
#include <gtest/gtest.h>

#include "analytic_scenes.h"
#include "bsdf/coated_material.h"
#include "core/rect_light.h"
#include "core/sphere_light.h"
#include "renders/render_image.h"

using namespace blanch;
using namespace blanch::testing;

static double mean_channel(const Image& film, int c) {
    double s = 0;
    for (size_t p = 0; p < size_t(film.width) * film.height; ++p)
        s += film.pixels[p * film.channels + c];
    return s / double(size_t(film.width) * film.height);
}

TEST(Mis, NeeOnlyBsdfOnlyAndMisAgree) {
    CameraParams cam;
    cam.from = Vec3(0, 1.5f, 4);
    cam.at = Vec3(0, 0, 0);
    cam.fov_deg = 35;
    std::vector<std::shared_ptr<const Light>> lights = {
        std::make_shared<RectLight>(Vec3(0.8f, 2.0f, 0.5f), Vec3(-0.3f, -1, -0.2f),
                                    Vec2(1.0f, 0.6f), Rgb(4, 3, 2)),
        std::make_shared<SphereLight>(Vec3(-1.5f, 0.8f, 0.5f), 0.3f, Rgb(2, 3, 5)),
        std::make_shared<EnvironmentLight>(Rgb(0.2f, 0.25f, 0.3f))};
    TriangleMesh mesh = icosphere({0, 0, 0}, 1, 3);
    RenderSettings rs;
    rs.width = rs.height = 24;
    rs.spp = 1024;
    rs.max_depth = 6;
    double means[3][3];
    LightStrategy strategies[3] = {LightStrategy::Mis, LightStrategy::NeeOnly,
                                   LightStrategy::BsdfOnly};
    for (int k = 0; k < 3; ++k) {
        Scene s = make_scene(mesh, Rgb(0.6f, 0.5f, 0.4f), lights, cam, rs.width, rs.height);
        RenderOptions o;
        o.quiet = true;
        o.strategy = strategies[k];
        RenderResult r = render_image(s, rs, o);
        for (int c = 0; c < 3; ++c) means[k][c] = mean_channel(r.film, c);
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(means[1][c], means[0][c], 0.02 * means[0][c]) << "NEE only, channel " << c;
        EXPECT_NEAR(means[2][c], means[0][c], 0.03 * means[0][c]) << "BSDF only, channel " << c;
    }
}

// Per pixel, on a scene built to expose estimator bugs: interreflection (a floor and a wall
// meeting in a concave corner), a glossy coated BSDF, an environment map with a bright lobe,
// and one rect light hanging under another so that it hides part of it from the floor. NEE
// only, BSDF only and MIS are three estimators of the same integral, so every pixel must agree
// within its own standard error (estimated from independent seeds). Caught (docs/testing.md):
// lights that stop BSDF rays but not shadow rays (NEE then sees the upper light through the
// lower one, BSDF sampling does not), and an MIS weight that leaves out the light-pick pmf.
namespace {

TriangleMesh corner() {
    TriangleMesh m;
    add_quad(m, {-1.5f, 0, -1}, {-1.5f, 0, 1.5f}, {1.5f, 0, 1.5f}, {1.5f, 0, -1},
             {0, 1, 0});                                                                   // floor
    add_quad(m, {-1.5f, 0, -1}, {1.5f, 0, -1}, {1.5f, 2, -1}, {-1.5f, 2, -1}, {0, 0, 1});  // wall
    m.material_ids.assign(m.indices.size() / 3, 0);
    return m;
}

std::shared_ptr<Image> sky_map() {
    auto img = std::make_shared<Image>(32, 16, 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
            float up = 1 - float(y) / 16;
            Rgb c(0.2f + 0.3f * up, 0.25f + 0.3f * up, 0.4f + 0.4f * up);
            if (std::abs(x - 20) <= 1 && std::abs(y - 4) <= 1) c = Rgb(30, 24, 16);  // a sun
            img->set_rgb(x, y, c);
        }
    return img;
}

struct PixelStats {
    std::vector<double> mean, var_of_mean;  // per pixel per channel
};

/// Which lights next-event estimation samples: every light (pmf 1) while there are at most
/// `every_light_max`, else one picked by power (the pick pmf enters the MIS weight); `six`
/// adds three small rect lights (six lights in all).
struct LightSetup {
    int every_light_max = IntegratorSettings{}.nee_every_light_max;
    bool six = false;
};

PixelStats render_stats(LightStrategy strategy, int seeds, int spp, uint32_t seed0,
                        LightSetup setup = {}) {
    CameraParams cam;
    cam.from = Vec3(0.3f, 1.1f, 3.2f);
    cam.at = Vec3(0, 0.45f, -0.6f);
    cam.fov_deg = 45;
    std::vector<std::shared_ptr<const Light>> lights = {
        // The lower light faces down and hides part of the upper one from the floor.
        std::make_shared<RectLight>(Vec3(0.1f, 1.3f, 0.1f), Vec3(0, -1, 0), Vec2(0.5f, 0.5f),
                                    Rgb(6, 5, 4)),
        std::make_shared<RectLight>(Vec3(0.2f, 1.9f, 0.2f), Vec3(0, -1, 0), Vec2(1.2f, 1.0f),
                                    Rgb(3, 4, 6)),
        std::make_shared<EnvironmentLight>(sky_map(), Rgb(1.0f))};
    if (setup.six) {
        // Small and bright, of unequal power, so the pick pmfs differ from light to light.
        lights.push_back(std::make_shared<RectLight>(Vec3(-1.0f, 1.2f, 0.6f), Vec3(0.3f, -1, 0),
                                                     Vec2(0.2f, 0.2f), Rgb(40, 30, 20)));
        lights.push_back(std::make_shared<RectLight>(Vec3(1.1f, 0.9f, -0.5f), Vec3(-1, -0.5f, 0),
                                                     Vec2(0.3f, 0.15f), Rgb(10, 20, 30)));
        lights.push_back(std::make_shared<RectLight>(Vec3(0.0f, 1.6f, -0.8f), Vec3(0, -1, 0.4f),
                                                     Vec2(0.4f, 0.4f), Rgb(4, 4, 4)));
    }
    constexpr int kRes = 20;
    PixelStats st;
    size_t n = size_t(kRes) * kRes * 3;
    st.mean.assign(n, 0.0);
    st.var_of_mean.assign(n, 0.0);
    std::vector<double> sum2(n, 0.0);
    for (int k = 0; k < seeds; ++k) {
        Scene s = make_scene(corner(), Rgb(0.5f), lights, cam, kRes, kRes);
        SurfaceColour colour;
        colour.factor = Rgb(0.7f, 0.55f, 0.4f);
        s.materials[0] = std::make_unique<CoatedMaterial>(colour, 0.3f, 1.5f);
        RenderSettings rs;
        rs.width = rs.height = kRes;
        rs.spp = spp;
        rs.max_depth = 5;
        rs.seed = seed0 + uint32_t(k);
        rs.integrator.nee_every_light_max = setup.every_light_max;
        RenderOptions o;
        o.quiet = true;
        o.strategy = strategy;
        RenderResult r = render_image(s, rs, o);
        EXPECT_EQ(r.stats.invalid_samples, 0u);
        EXPECT_EQ(r.stats.refused_rays, 0u);
        for (size_t p = 0; p < size_t(kRes) * kRes; ++p)
            for (int c = 0; c < 3; ++c) {
                double v = r.film.pixels[p * r.film.channels + c];
                st.mean[p * 3 + c] += v;
                sum2[p * 3 + c] += v * v;
            }
    }
    for (size_t i = 0; i < n; ++i) {
        st.mean[i] /= seeds;
        double var = (sum2[i] / seeds - st.mean[i] * st.mean[i]) * seeds / (seeds - 1);
        st.var_of_mean[i] = std::max(var, 0.0) / seeds;
    }
    return st;
}

// Mean z² and the share of |z| > 4 between two estimates, pixel by pixel.
std::pair<double, double> z_stats(const PixelStats& a, const PixelStats& b) {
    double z2 = 0;
    int outliers = 0, n = 0;
    for (size_t i = 0; i < a.mean.size(); ++i) {
        double se2 = a.var_of_mean[i] + b.var_of_mean[i];
        if (!(se2 > 0)) continue;
        double z = (a.mean[i] - b.mean[i]) / std::sqrt(se2);
        z2 += z * z;
        outliers += std::abs(z) > 4;
        ++n;
    }
    return {z2 / n, double(outliers) / n};
}

}  // namespace

namespace {

void expect_strategies_agree(LightSetup setup, const std::string& what) {
    // 16 independent seeds per strategy give each pixel's standard error; seeds differ between
    // strategies so no two estimates share samples.
    PixelStats mis = render_stats(LightStrategy::Mis, 16, 16, 100, setup);
    PixelStats nee = render_stats(LightStrategy::NeeOnly, 16, 16, 200, setup);
    PixelStats bsdf = render_stats(LightStrategy::BsdfOnly, 16, 32, 300, setup);
    // With 15 degrees of freedom per variance, z follows a t-like law: E[z²] ≈ 1.15, and
    // |z| > 4 happens for well under 1 % of pixels. A bias of a few standard errors in a
    // region of the image pushes mean z² far above 2.
    for (auto [name, other] :
         {std::pair<const char*, const PixelStats*>{"NEE only", &nee}, {"BSDF only", &bsdf}}) {
        auto [z2, out] = z_stats(mis, *other);
        EXPECT_LT(z2, 1.6) << name << " vs MIS, " << what;
        EXPECT_LT(out, 0.01) << name << " vs MIS, " << what;
    }
    auto [z2, out] = z_stats(nee, bsdf);
    EXPECT_LT(z2, 1.6) << "NEE only vs BSDF only, " << what;
    EXPECT_LT(out, 0.01) << "NEE only vs BSDF only, " << what;
}

}  // namespace

TEST(Mis, StrategiesAgreePerPixelWithOccludingLightsAndAnEnvironmentMap) {
    expect_strategies_agree({}, "every light sampled");
}

// One light picked by power per NEE sample (nee_every_light_max = 0): the pick pmf divides
// the NEE estimate and enters the MIS weight of BSDF hits on lights.
TEST(Mis, StrategiesAgreePerPixelWhenNeePicksOneLight) {
    expect_strategies_agree({0, false}, "one light picked of three");
}

// Six lights, more than nee_every_light_max (4) by default: the pick branch without setting it.
TEST(Mis, StrategiesAgreePerPixelWithSixLights) {
    expect_strategies_agree({IntegratorSettings{}.nee_every_light_max, true}, "six lights");
}
