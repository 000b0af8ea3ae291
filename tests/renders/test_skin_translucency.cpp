// The skin material's translucency: a thin sheet of skin lit from behind, rendered in shader
// and subsurface mode.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "bsdf/albedo_inversion.h"
#include "bsdf/fresnel.h"
#include "bsdf/skin_material.h"
#include "core/rect_light.h"
#include "geometry/embree_scene.h"
#include "renders/render_image.h"
#include "scenes/scene.h"
#include "support/analog_slab.h"

using namespace blanch;

// A thin sheet of skin lit only from behind: the side facing the camera receives no direct
// light, so in shader mode it is dark (only the dim environment), while subsurface transport
// carries the backlight through: translucency.
//
// The subsurface front's expected radiance, in red, from the fast walk's model with its
// transport replaced by an independent slab simulation: the camera's light enters through the
// coat with probability 1 − F(μ) along cosine-distributed directions (the entry lobe), crosses
// the index-matched slab with the brute-force transmittance T of tests/support/analog_slab.h
// (the walk medium: d'Eon's single-scattering albedo of the calibrated inner albedo, σt =
// 1/mfp; the sheet has no slab thickness computed, so no thin-part correction), and leaves the
// back through the exit lobe, (1 − F(cos θi)) cos θi / (π η² (1 − ρ F_dr,int)), toward the
// square light, integrated over it by the midpoint rule at each pixel's point. The walk's
// lateral spread (a few millimetres) is small against the light's 10 cm, so the irradiance is
// taken at the pixel's own point. Catches: translucency lost or doubled, the exit lobe's
// scale or Fresnel factor off, the entry's transmission weight wrong.
namespace {

double backlit_front_radiance_red(const SkinMaterial& m, const SkinParams& p, Vec2 xy,
                                  double transmittance) {
    const float eta = p.ior;
    const double rho = m.inner_albedo(Rgb(0.8f, 0.5f, 0.4f)).x;
    const double scale = 1 / (eta * eta * (1 - rho * fresnel_diffuse_reflectance(1 / eta)));
    // The light: 10 cm square at z = −0.1 facing +z, radiance 10; the back face at z = −0.001.
    const double h = 0.099, side = 0.1, radiance = 10;
    const int k = 64;
    double integral = 0;
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            double lx = ((i + 0.5) / k - 0.5) * side - xy.x,
                   ly = ((j + 0.5) / k - 0.5) * side - xy.y;
            double r2 = lx * lx + ly * ly + h * h, cos_t = h / std::sqrt(r2);
            double dA = side * side / (k * k);
            integral +=
                (1 - fresnel_dielectric(float(cos_t), eta)) * cos_t * radiance * cos_t / r2 * dA;
        }
    return (1 - fresnel_dielectric(1.0f, eta)) * transmittance * scale * integral / kPi;
}

}  // namespace

TEST(Skin, ThinBacklitSheetGlowsOnlyInSubsurfaceMode) {
    // A 2 mm thick, 10 cm square sheet in the z = 0 plane, closed box, outward winding.
    auto box = [](Vec3 lo, Vec3 hi) {
        TriangleMesh m;
        Vec3 c[8];
        for (int i = 0; i < 8; ++i)
            c[i] = Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
        const uint32_t f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (auto& q : f) {
            uint32_t b = uint32_t(m.positions.size());
            Vec3 n = normalize(cross(c[q[1]] - c[q[0]], c[q[2]] - c[q[0]]));
            for (int k = 0; k < 4; ++k) {
                m.positions.push_back(c[q[k]]);
                m.normals.push_back(n);
                m.uvs.push_back({0.5f, 0.5f});
            }
            m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
        }
        m.material_ids.assign(m.indices.size() / 3, 0);
        return m;
    };
    auto tex = std::make_shared<SkinTextures>();
    Image base(1, 1, 3);
    base.set_rgb(0, 0, Rgb(0.8f, 0.5f, 0.4f));
    tex->base = Texture(std::make_shared<const Image>(base));
    double front[2];
    for (int mode = 0; mode < 2; ++mode) {
        Scene s;
        s.geometry =
            std::make_unique<EmbreeScene>(box({-0.05f, -0.05f, -0.001f}, {0.05f, 0.05f, 0.001f}));
        SkinParams p;
        p.mode = mode == 0 ? SkinMode::Shader : SkinMode::Subsurface;
        s.materials.push_back(std::make_unique<SkinMaterial>(tex, FingerCoefficients{}, p));
        s.lights = {std::make_shared<RectLight>(Vec3(0, 0, -0.1f), Vec3(0, 0, 1), Vec2(0.1f, 0.1f),
                                                Rgb(10))};
        s.center = Vec3(0);
        s.radius = 0.1f;
        CameraParams cam;
        cam.from = Vec3(0, 0, 0.2f);
        cam.at = Vec3(0);
        cam.fov_deg = 10;
        s.camera = Camera(cam, 16, 16);
        RenderSettings rs;
        rs.width = rs.height = 16;
        rs.spp = 64;
        RenderOptions o;
        o.quiet = true;
        RenderResult r = render_image(s, rs, o);
        double sum = 0;
        for (size_t px = 0; px < 256; ++px) sum += r.film.pixels[px * r.film.channels + 0];
        front[mode] = sum / 256;
        if (mode == 1) {
            // Each pixel against its expected radiance at the point it sees (the front at
            // z = 0.001, 0.199 m from the camera, ±5° across 16 pixels).
            const auto& m = static_cast<const SkinMaterial&>(*s.materials[0]);
            const double rho = m.inner_albedo(Rgb(0.8f, 0.5f, 0.4f)).x;
            const double mfp_m = p.mfp_mm.x * 1e-3;
            const blanch::testing::SlabReference slab = blanch::testing::analog_slab(
                0.002 / mfp_m, single_scattering_albedo_deon(float(rho)), 400000, 29);
            const double half = 0.199 * std::tan(5 * kPi / 180);
            double rsum = 0, rsum2 = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 16; ++x) {
                    Vec2 xy(float(((x + 0.5) / 16 * 2 - 1) * half),
                            float((1 - (y + 0.5) / 16 * 2) * half));
                    double ratio =
                        r.film.at(x, y, 0) / backlit_front_radiance_red(m, p, xy, slab.T);
                    rsum += ratio / 256, rsum2 += ratio * ratio / 256;
                }
            const double se = std::sqrt(std::max(0.0, rsum2 - rsum * rsum) / 255);
            const double se_total = std::hypot(se, slab.sd_T / slab.T);
            std::printf("backlit front, red: %.4f of the independent slab's (se %.4f), T %.4f\n",
                        rsum, se_total, slab.T);
            EXPECT_NEAR(rsum, 1.0, 3 * se_total);
        }
        EXPECT_EQ(r.stats.invalid_samples, 0u);
        EXPECT_EQ(r.stats.refused_rays, 0u);
    }
    EXPECT_LT(front[0], 1e-6);  // shader: opaque, no light reaches the front
    EXPECT_GT(front[1], 0.0);   // subsurface: red light through 2 mm of skin (value above)
}
