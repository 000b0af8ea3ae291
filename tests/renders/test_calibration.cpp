// Calibrated skin in a white furnace (docs/rendering.md, "Calibrated skin"): a thick flat slab
// of skin under a uniform environment of radiance 1 must look the colour it was given, in the
// shader mode and in the subsurface mode alike, and the two modes must agree within 1 %.
// Catches: the photographed colour used as the inner albedo (the renders come out 10-25 %
// dark: the "calibration": "none" case below), a subsurface entry or exit lobe whose energy
// differs from the coated diffuse's, and a walk albedo inversion that is off.
#include <gtest/gtest.h>

#include "analytic_scenes.h"
#include "bsdf/albedo_inversion.h"
#include "bsdf/interface_albedo.h"
#include "bsdf/skin_material.h"
#include "bsdf/slab_calibration.h"
#include "core/atomic_file.h"
#include "core/hash.h"
#include "core/point_light.h"
#include "core/sampling.h"
#include "renders/render_image.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

using namespace blanch;
using namespace blanch::testing;

namespace {

struct SlabRender {
    Rgb mean, se;  // over the pixels (each an independent estimate), and its standard error
    uint64_t invalid = 0;
};

// A 40 cm x 40 cm x 20 cm slab seen from 35° off its normal, every pixel on its top face, in a
// white furnace. In a furnace light leaving through the bottom or the sides counts too, so the
// slab must be thick against the diffusion length: for a pale red (inner albedo 0.95, mean
// free path 1 mm) that is ~25 mm, and a 4 cm slab transmits enough to read 1.7 % bright.
SlabRender render_slab(Rgb colour, SkinMode mode, SkinCalibration calibration, int spp,
                       WalkBoundary boundary = WalkBoundary::Fast, float roughness = -1,
                       float fov_deg = 10) {
    auto tex = std::make_shared<SkinTextures>();
    auto img = std::make_shared<Image>(1, 1, 3);
    img->set_rgb(0, 0, colour);
    tex->base = Texture(img);
    SkinParams p;
    p.mode = mode;
    p.calibration = calibration;
    if (roughness >= 0) {  // one specular lobe of this roughness
        p.roughness = roughness;
        p.broad_weight = 0;
    }
    CameraParams cam;
    cam.at = Vec3(0, 0, 0);
    cam.from = Vec3(0, std::cos(0.61f), std::sin(0.61f)) * 0.5f;
    cam.up = Vec3(0, 1, 0);
    cam.fov_deg = fov_deg;
    Scene s = make_scene(closed_box({-0.2f, -0.2f, -0.2f}, {0.2f, 0.0f, 0.2f}), Rgb(0.5f),
                         {std::make_shared<EnvironmentLight>(Rgb(1.0f))}, cam, 16, 16);
    s.materials[0] = std::make_unique<SkinMaterial>(tex, FingerCoefficients{}, p);
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = spp;
    rs.max_depth = 8;
    rs.integrator.walk.boundary = boundary;
    RenderOptions o;
    o.quiet = true;
    RenderResult r = render_image(s, rs, o);
    SlabRender out;
    const Image& f = r.film;
    const size_t n = size_t(f.width) * f.height;
    for (int c = 0; c < 3; ++c) {
        out.mean[c] = float(mean_covered(r.film, c));
        double m = 0, m2 = 0;
        for (size_t px = 0; px < n; ++px) {
            double v = f.pixels[px * f.channels + c];
            m += v / double(n), m2 += v * v / double(n);
        }
        out.se[c] = float(std::sqrt(std::max(0.0, m2 - m * m) / double(n - 1)));
    }
    out.invalid = r.stats.invalid_samples;
    return out;
}

const Rgb kSkin(0.62f, 0.42f, 0.36f);  // a fingertip's apparent colour
const Rgb kPale(0.85f, 0.75f, 0.70f);  // a blanched nail bed

}  // namespace

TEST(Calibration, ShaderModeSlabReflectsTheApparentColourInAFurnace) {
    for (Rgb colour : {kSkin, kPale}) {
        SlabRender r = render_slab(colour, SkinMode::Shader, SkinCalibration::Photo, 64);
        EXPECT_EQ(r.invalid, 0u);
        // View-dependent Fresnel moves the directional albedo a little off the bihemispherical
        // one the calibration matches: within 3 % either way.
        for (int c = 0; c < 3; ++c) {
            EXPECT_GT(r.mean[c] / colour[c], 0.97f) << "channel " << c;
            EXPECT_LT(r.mean[c] / colour[c], 1.03f) << "channel " << c;
        }
    }
}

namespace {

// A sphere's bihemispherical reflectance from a far camera in a white furnace: seen (nearly)
// orthographically, the projected disk weights each normal by cos θo, so the mean radiance
// over the disk is (1/π) ∫ E(θo) cos θo dωo, exactly what the coat calibration matches. The
// disk's radiance comes from every pixel: pixel − (1 − α) (the environment behind the edge)
// summed, over the summed coverage α.
Rgb sphere_reflectance(Rgb colour, bool nail) {
    auto tex = std::make_shared<SkinTextures>();
    auto img = std::make_shared<Image>(1, 1, 3);
    img->set_rgb(0, 0, colour);
    tex->base = Texture(img);
    if (nail) {
        auto mask = std::make_shared<Image>(1, 1, 1);
        mask->pixels[0] = 1.0f;
        tex->nail = Texture(mask);
    }
    CameraParams cam;
    cam.from = Vec3(0, 0, 40);
    cam.at = Vec3(0, 0, 0);
    cam.up = Vec3(0, 1, 0);
    cam.fov_deg = 3.2f;
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 4), Rgb(0.5f),
                         {std::make_shared<EnvironmentLight>(Rgb(1.0f))}, cam, 32, 32);
    s.materials[0] = std::make_unique<SkinMaterial>(tex, FingerCoefficients{}, SkinParams{});
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.spp = 256;
    rs.max_depth = 8;
    RenderOptions o;
    o.quiet = true;
    RenderResult r = render_image(s, rs, o);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    const Image& f = r.film;
    double sum[3] = {0, 0, 0}, alpha = 0;
    for (size_t p = 0; p < size_t(f.width) * f.height; ++p) {
        double a = f.pixels[p * f.channels + 3];
        alpha += a;
        for (int c = 0; c < 3; ++c) sum[c] += f.pixels[p * f.channels + c] - (1 - a);
    }
    return Rgb(float(sum[0] / alpha), float(sum[1] / alpha), float(sum[2] / alpha));
}

}  // namespace

// The skin's two-lobe coat and the nail plate's coat (glossier, keratin's index) are each
// calibrated on their own coat: a sphere of skin and a sphere of nail in a white furnace both
// reflect the apparent colour, bihemispherically, within 1 %.
// Catches: the nail coat under the skin's calibration (its η = 1.55 coat takes more on the way
// in and out), the skin's calibration ignoring the broad lobe, the mask ignored.
TEST(Calibration, SkinAndNailSpheresReflectTheApparentColourUnderTheirOwnCoats) {
    for (bool nail : {false, true})
        for (Rgb colour : {kSkin, kPale}) {
            Rgb r = sphere_reflectance(colour, nail);
            std::printf("%s sphere: %.4f %.4f %.4f of the colour\n", nail ? "nail" : "skin",
                        r.x / colour.x, r.y / colour.y, r.z / colour.z);
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r[c] / colour[c], 1.0f, 0.01f)
                    << (nail ? "nail" : "skin") << " channel " << c;
        }
}

// On the nail the coat is the nail's, with one lobe; the model's albedo beneath is unchanged.
TEST(Calibration, NailMaskSwitchesTheCoatOnly) {
    auto tex = std::make_shared<SkinTextures>();
    auto img = std::make_shared<Image>(1, 1, 3);
    img->set_rgb(0, 0, kSkin);
    tex->base = Texture(img);
    auto mask = std::make_shared<Image>(2, 1, 1);
    mask->pixels = {0.0f, 1.0f};
    tex->nail = Texture(mask);
    SkinParams p;
    SkinMaterial m(tex, FingerCoefficients{}, p);
    SurfaceHit skin_hit, nail_hit;
    skin_hit.uv = Vec2(0.1f, 0.5f);
    nail_hit.uv = Vec2(0.9f, 0.5f);
    auto skin_coat = std::get<CoatedDiffuseBxDF>(m.bxdf(skin_hit));
    auto nail_coat = std::get<CoatedDiffuseBxDF>(m.bxdf(nail_hit));
    EXPECT_EQ(skin_coat.roughness, p.roughness);
    EXPECT_EQ(skin_coat.broad_weight, p.broad_weight);
    EXPECT_GT(skin_coat.broad_weight, 0.0f);
    EXPECT_EQ(nail_coat.roughness, p.nail_roughness);
    EXPECT_EQ(nail_coat.eta, p.nail_ior);
    EXPECT_EQ(nail_coat.broad_weight, 0.0f);
    EXPECT_LT(p.nail_roughness, p.roughness);
    EXPECT_EQ(m.albedo(skin_hit.uv), m.albedo(nail_hit.uv));
}

TEST(Calibration, UncalibratedSkinIsDarkerThanItsColour) {
    // "calibration": "none" keeps the old behaviour: the apparent colour under the coat, which
    // renders clearly dark. (This is what the calibrated test above would see if the inversion
    // were skipped.)
    SlabRender r = render_slab(kSkin, SkinMode::Shader, SkinCalibration::None, 32);
    for (int c = 0; c < 3; ++c) EXPECT_LT(r.mean[c] / kSkin[c], 0.93f) << "channel " << c;
}

TEST(Calibration, SubsurfaceAndShaderModesAgreeOnAThickSlab) {
    for (Rgb colour : {kSkin, kPale}) {
        SlabRender shader = render_slab(colour, SkinMode::Shader, SkinCalibration::Photo, 64);
        SlabRender sss = render_slab(colour, SkinMode::Subsurface, SkinCalibration::Photo, 256);
        EXPECT_EQ(sss.invalid, 0u);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(sss.mean[c] / shader.mean[c], 1.0f, 0.01f)
                << "channel " << c << " colour " << colour[c];
    }
}

namespace {

// An independent reference for the thick slab seen at 35° in a white furnace: photons in the
// depth coordinate of a half-space (no mesh, no guiding, no MIS, no roulette), analog
// isotropic scattering with the walk medium's single-scattering albedo, and the skin's coat as
// the dielectric interface from either side (bsdf/dielectric_transmission.h's sampler with
// its energy compensation; tested alone in tests/bsdf/test_interface_albedo.cpp). From the
// camera side: the coat reflects (the environment, radiance 1) or refracts in; a photon that
// refracts out scores its interface weight. Returns the directional albedo and its standard
// error.
struct Reference {
    double mean, se;
};
Reference half_space_directional_albedo(double view_cos, double alpha, float roughness, float eta,
                                        int n, uint64_t seed) {
    const InterfaceAlbedo table = InterfaceAlbedo::compute(roughness, eta);
    Pcg32 rng(seed);
    auto u = [&] { return rng.next_float(); };
    auto cross = [&](Vec3 wo, Vec3* wi, double* w) {  // one interface sample; false if lost
        float u1 = u(), u0 = u();
        auto s = sample_interface(roughness, eta, wo, u1, Vec2(u0, u()));
        if (!s) return false;
        *w *= s->weight * table.compensation(wo);
        *wi = s->wi;
        return true;
    };
    double sum = 0, sum2 = 0;
    const Vec3 view(float(std::sqrt(1 - view_cos * view_cos)), 0, float(view_cos));
    for (int i = 0; i < n; ++i) {
        double w = 1;
        bool out = false;  // left through the interface, toward the environment
        Vec3 d;            // z: the outward normal
        if (cross(view, &d, &w)) {
            out = d.z > 0;     // the coat's reflection
            double depth = 0;  // below the surface, in mean free paths
            while (!out) {
                double step = -std::log(1 - double(u()));
                if (depth - d.z * step > 0) {  // scatters, or is absorbed
                    depth -= d.z * step;
                    if (u() >= alpha) break;
                    d = sample_uniform_sphere(Vec2(u(), u()));
                    continue;
                }
                depth = 0;  // reaches the surface from inside: reflects or refracts out
                if (!cross(-d, &d, &w)) break;
                out = d.z > 0;
            }
        }
        const double score = out ? w : 0.0;
        sum += score, sum2 += score * score;
    }
    double m = sum / n;
    return {m, std::sqrt(std::max(0.0, sum2 / n - m * m) / (n - 1))};
}

}  // namespace

// The exact walk (real boundary reflection) and the fast one (internal reflection folded into
// the exit lobe) on a 20 cm slab in a white furnace, seen 35° off its normal through a 2°
// field, calibrated ("photo") skin under one specular lobe:
// 1. At the skin's roughness (0.45) and the pale colour, where the fast walk's assumption holds
//    (light meeting the boundary from inside is diffuse: high albedo, a rough coat), the two
//    agree within 3 standard errors.
// 2. Which side is right where they differ: the exact walk matches the independent half-space
//    simulation above within 3 standard errors at every roughness and colour; the fast walk is
//    then the approximation, and its error at the skin colour with a smooth coat (up to 10 %
//    bright) is printed and documented (docs/subsurface.md, "Exact and fast on a thick slab").
// Catches: the rough interface without energy compensation (exact 15 % dark at 0.45, against
// the reference and the fast walk), an internal reflection that ends the walk or loses its
// direction, Fresnel on the wrong side of the interface.
TEST(Calibration, ExactAndFastWalksAgreeOnAThickSlab) {
    struct Case {
        float roughness;
        Rgb colour;
        bool agree;  // the fast walk's assumption holds
    };
    for (Case k : {Case{0.45f, kPale, true}, Case{0.45f, kSkin, false}, Case{0.0f, kSkin, false}}) {
        SlabRender fast = render_slab(k.colour, SkinMode::Subsurface, SkinCalibration::Photo, 128,
                                      WalkBoundary::Fast, k.roughness, 2);
        SlabRender exact = render_slab(k.colour, SkinMode::Subsurface, SkinCalibration::Photo, 128,
                                       WalkBoundary::Exact, k.roughness, 2);
        EXPECT_EQ(exact.invalid, 0u);
        // The walk medium the integrator builds: the coat inversion's inner albedo, then d'Eon's
        // single-scattering albedo (thick: no thin-part correction).
        SkinParams p;
        p.mode = SkinMode::Subsurface;
        p.roughness = k.roughness;
        p.broad_weight = 0;
        const Rgb inner = SkinMaterial(std::make_shared<SkinTextures>(), FingerCoefficients{}, p)
                              .inner_albedo(k.colour);
        for (int c = 0; c < 3; ++c) {
            const Reference ref = half_space_directional_albedo(
                std::cos(0.61), single_scattering_albedo_deon(inner[c]), k.roughness, p.ior, 60000,
                101 + uint64_t(c));
            const double se_ref = std::hypot(exact.se[c], ref.se);
            const double se_fast = std::hypot(exact.se[c], fast.se[c]);
            std::printf(
                "roughness %.2f colour %.2f: exact %.4f, fast %.4f (%+.1f se), "
                "independent %.4f (%+.1f se)\n",
                k.roughness, k.colour[c], exact.mean[c], fast.mean[c],
                (fast.mean[c] - exact.mean[c]) / se_fast, ref.mean,
                (ref.mean - exact.mean[c]) / se_ref);
            EXPECT_NEAR(exact.mean[c], ref.mean, 3 * se_ref) << "channel " << c;
            if (k.agree) {
                EXPECT_NEAR(fast.mean[c], exact.mean[c], 3 * se_fast) << "channel " << c;
            }
        }
    }
}

// The acceptance measure on the default skin job: no lights, a uniform environment of
// radiance 1, and the median over interior back-of-hand pixels (covered, all eight neighbours
// covered, facing the camera) of beauty / the `shader` AOV (the model's apparent colour) must
// lie within 3 % of 1 per channel, in both modes: symmetric, so a calibration 5 % too dark
// fails as a 5 % too bright one does (the acceptance window was 0.95-1.03). Before
// calibration it was 0.76 / 0.67 / 0.65.
namespace {

Rgb furnace_median_ratio(const std::string& mode, int spp, const std::string& calibration) {
    // The built-in job is the data folder's jobs/default.json, its paths relative to that folder.
    const std::string data_dir = source_dir() + "/scenes";
    nlohmann::json doc = nlohmann::json::parse(read_text_file(data_dir + "/jobs/default.json"));
    doc["lights"] = nlohmann::json::array();
    doc["environment"] = {{"radiance", {1, 1, 1}}};
    doc["materials"]["default"]["mode"] = mode;
    doc["materials"]["default"]["calibration"] = calibration;
    doc["render"]["width"] = doc["render"]["height"] = 128;
    doc["render"]["spp"] = spp;
    Job job = parse_job(doc.dump(), "<furnace job>", data_dir + "/jobs");
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    RenderOptions o;
    o.quiet = true;
    RenderResult r = render_image(scene, job.render, o);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    EXPECT_EQ(r.stats.refused_rays, 0u);
    const Image& f = r.film;
    Vec3 view = normalize(job.camera->at - job.camera->from);
    std::vector<float> ratios[3];
    for (int y = 1; y + 1 < f.height; ++y)
        for (int x = 1; x + 1 < f.width; ++x) {
            bool interior = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) interior &= f.at(x + dx, y + dy, 3) == 1.0f;
            Vec3 n(f.at(x, y, 7), f.at(x, y, 8), f.at(x, y, 9));
            if (!interior || dot(n, -view) < 0.5f) continue;
            for (int c = 0; c < 3; ++c) {
                float shader = f.at(x, y, 11 + c);
                if (shader > 0) ratios[c].push_back(f.at(x, y, c) / shader);
            }
        }
    Rgb median;
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(ratios[c].size(), 1000u);
        auto mid = ratios[c].begin() + ratios[c].size() / 2;
        std::nth_element(ratios[c].begin(), mid, ratios[c].end());
        median[c] = *mid;
    }
    return median;
}

}  // namespace

TEST(Calibration, DefaultSkinJobFurnaceBeautyOverShaderAlbedoIsWithinThreePercentOfOne) {
    Rgb shader = furnace_median_ratio("shader", 8, "photo");
    Rgb sss = furnace_median_ratio("subsurface", 32, "photo");
    std::printf("furnace median beauty/shader: shader %.3f %.3f %.3f, subsurface %.3f %.3f %.3f\n",
                shader.x, shader.y, shader.z, sss.x, sss.y, sss.z);
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(shader[c], 0.97f) << "shader channel " << c;
        EXPECT_LT(shader[c], 1.03f) << "shader channel " << c;
        EXPECT_GT(sss[c], 0.97f) << "subsurface channel " << c;
    }
    // The window in every channel, the subsurface red included. Red (1 mm) crosses the
    // hand: uncalibrated for thickness, light entering the palm and the fingers' sides left
    // through the back on top of the semi-infinite reflectance, and the red read 1.04. The walk
    // lowers its albedo on thin parts (bsdf/slab_calibration.h): without that it fails here.
    for (int c = 0; c < 3; ++c) EXPECT_LT(sss[c], 1.03f) << "subsurface channel " << c;
    // "calibration": "none" (no calibration): clearly dark (0.75 0.66 0.64).
    Rgb none = furnace_median_ratio("shader", 8, "none");
    for (int c = 0; c < 3; ++c) EXPECT_LT(none[c], 0.9f) << "uncalibrated channel " << c;
}

// The thin-part calibration as a loop (docs/rendering.md, "Thin parts"): a "photographed"
// colour made by rendering a thin slab of known skin medium, and the calibration run on it.
namespace {

struct ThinSlab {
    Rgb mean, se;  // over the pixels (each an independent estimate), and its standard error
    float slab_thickness_m = 0;
};

// A 40 cm wide slab `thickness_m` thick of skin at `colour` in subsurface mode, its top face
// filling the view (view_deg off the normal, 0.5 m away): in a white furnace, or lit from above
// only by a distant light (irradiance π, so a white Lambertian top would read 1) with a black
// surround.
ThinSlab render_thin_slab(Rgb colour, SkinCalibration calibration, float thickness_m, bool furnace,
                          int spp, float view_rad = 0.61f, float fov_deg = 10) {
    auto tex = std::make_shared<SkinTextures>();
    auto img = std::make_shared<Image>(1, 1, 3);
    img->set_rgb(0, 0, colour);
    tex->base = Texture(img);
    SkinParams p;
    p.mode = SkinMode::Subsurface;
    p.calibration = calibration;
    CameraParams cam;
    cam.at = Vec3(0, 0, 0);
    cam.from = Vec3(0, std::cos(view_rad), std::sin(view_rad)) * 0.5f;
    cam.up = Vec3(0, 1, 0);
    cam.fov_deg = fov_deg;
    std::shared_ptr<const Light> light =
        furnace ? std::shared_ptr<const Light>(std::make_shared<EnvironmentLight>(Rgb(1.0f)))
                : std::make_shared<DirectionalLight>(Vec3(0.2f, -1, 0.1f), Rgb(kPi));
    Scene s = make_scene(closed_box({-0.2f, -thickness_m, -0.2f}, {0.2f, 0.0f, 0.2f}), Rgb(0.5f),
                         {light}, cam, 16, 16);
    s.materials[0] = std::make_unique<SkinMaterial>(tex, FingerCoefficients{}, p);
    s.geometry->compute_slab_thickness();
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.spp = spp;
    rs.max_depth = 16;
    RenderOptions o;
    o.quiet = true;
    RenderResult r = render_image(s, rs, o);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    ThinSlab out;
    const Image& f = r.film;
    for (int c = 0; c < 3; ++c) {
        double sum = 0, sum2 = 0;
        size_t n = 0;
        for (size_t px = 0; px < size_t(f.width) * f.height; ++px) {
            if (f.pixels[px * f.channels + 3] != 1.0f) continue;
            double v = f.pixels[px * f.channels + c];
            sum += v, sum2 += v * v, ++n;
        }
        EXPECT_EQ(n, size_t(f.width) * f.height);
        double m = sum / double(n);
        out.mean[c] = float(m);
        out.se[c] = float(std::sqrt(std::max(0.0, sum2 / double(n) - m * m) / double(n - 1)));
    }
    out.slab_thickness_m = s.geometry->slab_thickness(0, Vec3(0, 1, 0));  // the top face
    return out;
}

// What a light box's photograph of the slab means to the calibration: its bihemispherical
// reflectance in a white furnace, (1/π) ∫ L(ωo) cos θo dωo, the mean of the directional
// readings over views stratified uniformly in cos² θo (midpoints of kViews strata; a narrow
// field keeps grazing views on the top face). A single view would read the directional
// albedo, which the coat's Fresnel moves off the bihemispherical one (−1.3 % at 35° for a
// colour of 0.3, docs/rendering.md "By angle").
ThinSlab photograph_thin_slab(Rgb colour, float thickness_m, int spp) {
    constexpr int kViews = 6;
    ThinSlab out;
    Rgb var(0.0f);
    for (int i = 0; i < kViews; ++i) {
        const float mu = std::sqrt((float(i) + 0.5f) / kViews);
        ThinSlab v = render_thin_slab(colour, SkinCalibration::None, thickness_m, true, spp,
                                      std::acos(mu), 4);
        out.mean += v.mean / float(kViews);
        var += v.se * v.se / float(kViews * kViews);
        out.slab_thickness_m = v.slab_thickness_m;
    }
    for (int c = 0; c < 3; ++c) out.se[c] = std::sqrt(var[c]);
    return out;
}

}  // namespace

// 1. A slab of known medium (the walk's albedo given directly: "calibration": "none") 3, 5
//    and 10 mm thick, photographed in a white furnace (its bihemispherical reflectance): the
//    colour holds the light that crossed the slab from below, as a light box's photo of a
//    finger does.
// 2. The skin is calibrated to that colour ("photo": the coat inversion for a half-space, then
//    the walk's albedo lowered for the slab's thickness).
// 3. The walk's albedo the calibration arrives at is the known medium's within 2 %.
// 4. Lit from one side only, the calibrated slab renders as the known medium does, within 3
//    standard errors.
// Catches: the thin-part correction skipped (the walk albedo comes back at the half-space
// inversion, red 0.99 at 3 mm), the fast exit lobe summing its internal reflections with the
// walk's own albedo where the slab returns more (red 9 / 6 / 2.5 % low at 3 / 5 / 10 mm), a
// photograph read at one angle (the directional albedo: blue 1.6 % low, one-sided blue −3.3
// se), a slab thickness read from the wrong side, and a correction that overshoots.
TEST(Calibration, ThinSlabCalibratedToItsOwnFurnaceColourRecoversItsMedium) {
    const Rgb known(0.9f, 0.6f, 0.45f);  // the medium's diffuse albedo, red crossing the slab
    for (const float d_m : {0.003f, 0.005f, 0.01f}) {
        const ThinSlab photo = photograph_thin_slab(known, d_m, 64);
        EXPECT_NEAR(photo.slab_thickness_m, d_m, 0.02f * d_m);
        // The calibration's walk albedo for that colour, as the integrator builds it.
        auto tex = std::make_shared<SkinTextures>();
        auto img = std::make_shared<Image>(1, 1, 3);
        img->set_rgb(0, 0, photo.mean);
        tex->base = Texture(img);
        SkinParams p;
        p.mode = SkinMode::Subsurface;
        p.calibration = SkinCalibration::Photo;
        SkinMaterial m(tex, FingerCoefficients{}, p);
        auto entry = std::get<SubsurfaceEntryBxDF>(m.bxdf(SurfaceHit{}));
        ASSERT_TRUE(entry.thin_part_calibration);
        const Rgb walk = slab_calibrated_albedo(entry.albedo, entry.mfp_mm, photo.slab_thickness_m,
                                                IntegratorSettings{}.albedo_inversion);
        std::printf(
            "%.0f mm: photographed %.4f %.4f %.4f; half-space inversion %.4f %.4f %.4f; walk "
            "albedo "
            "%.4f %.4f %.4f (known %.2f %.2f %.2f)\n",
            d_m * 1e3f, photo.mean.x, photo.mean.y, photo.mean.z, entry.albedo.x, entry.albedo.y,
            entry.albedo.z, walk.x, walk.y, walk.z, known.x, known.y, known.z);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(walk[c] / known[c], 1.0f, 0.02f) << "channel " << c;

        const ThinSlab lit_known = render_thin_slab(known, SkinCalibration::None, d_m, false, 256);
        const ThinSlab lit_calibrated =
            render_thin_slab(photo.mean, SkinCalibration::Photo, d_m, false, 256);
        for (int c = 0; c < 3; ++c) {
            const float diff = lit_calibrated.mean[c] - lit_known.mean[c];
            const float se = std::hypot(lit_calibrated.se[c], lit_known.se[c]);
            std::printf("one-sided light, channel %d: known %.4f, calibrated %.4f (%+.2f se)\n", c,
                        lit_known.mean[c], lit_calibrated.mean[c], diff / se);
            EXPECT_LT(std::abs(diff), 3 * se) << "channel " << c;
        }
    }
}
