// Analytic radiance tests of the whole integrator (pbrt-v4 integrators_test style).
#include <gtest/gtest.h>

#include "analytic_scenes.h"
#include "bsdf/coated_material.h"
#include "core/point_light.h"
#include "core/sphere_light.h"
#include "renders/render_image.h"
#include "support/fresnel_quadrature.h"

using namespace blanch;
using namespace blanch::testing;

// A white Lambert object inside a uniform environment is invisible: every path carries
// exactly the environment's radiance back, whatever the number of bounces. (On a convex
// sphere that is one bounce; OpenSphereFurnaceNeedsManyBounces below has many.)
TEST(Furnace, WhiteLambertSphereReturnsEnvironmentRadiance) {
    Rgb env(0.7f, 0.7f, 0.7f);
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 4), Rgb(1.0f),
                         {std::make_shared<EnvironmentLight>(env)}, looking_at_origin(), 32, 32);
    RenderResult r = render_image(s, square_settings(32, 256, 64), quiet_options());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_covered(r.film, c), env[c], 0.01 * env[c]);
    EXPECT_EQ(r.stats.invalid_samples, 0u);
    EXPECT_EQ(r.stats.refused_rays, 0u);
}

// A convex grey Lambert sphere sees only the environment: radiance = albedo x environment.
TEST(Furnace, GreyConvexSphereReflectsAlbedoTimesEnvironment) {
    Rgb env(1.0f);
    Rgb albedo(0.5f, 0.25f, 0.75f);
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 4), albedo,
                         {std::make_shared<EnvironmentLight>(env)}, looking_at_origin(), 32, 32);
    RenderResult r = render_image(s, square_settings(32, 256, 8), quiet_options());
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_covered(r.film, c), albedo[c], 0.01 * albedo[c]);
}

// Inside a closed grey sphere of radius R lit by a small spherical lamp of radius r at the
// centre, the wall radiance is uniform. Lights are transparent (docs/rendering.md), so the wall
// sees the lamp's emission over the solid angle it subtends AND the wall behind it:
// E = pi (L_s k + L_w), k = (r/R)^2, hence L_w = rho L_s k / (1 - rho). (An absorbing lamp would
// give rho L_s k / (1 - rho (1 - k)), 4 % less here: the test tells the two rules apart.)
TEST(Furnace, InteriorOfGreySphereLitByCentralLampMatchesAnalyticInterreflection) {
    float R = 1, r = 0.2f, rho = 0.5f;
    Rgb Ls(10.0f);
    CameraParams cam;
    cam.from = Vec3(0, 0, 0.5f);
    cam.at = Vec3(0, 0, 1);
    cam.up = Vec3(0, 1, 0);
    cam.fov_deg = 40;
    Scene s = make_scene(icosphere({0, 0, 0}, R, 5), Rgb(rho),
                         {std::make_shared<SphereLight>(Vec3(0), r, Ls)}, cam, 24, 24);
    RenderResult res = render_image(s, square_settings(24, 512, 256), quiet_options());
    float k = (r / R) * (r / R);
    double expected = rho * Ls.x * k / (1 - rho);
    EXPECT_NEAR(mean_covered(res.film, 1), expected, 0.01 * expected);
}

// A point light of intensity I at distance d from a Lambert surface facing it: radiance
// rho / pi * I / d^2. Delta lights are reached by NEE alone, with MIS weight 1.
TEST(Furnace, PointLightOnLambertSphereGivesInverseSquareRadiance) {
    float rho = 0.5f, I = 10.0f;
    CameraParams cam;
    cam.from = Vec3(0, 0, 4);
    cam.at = Vec3(0, 0, 0);
    cam.fov_deg = 1.0f;  // only the sphere's pole at (0, 0, 1), where d = 2 and cos = 1
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 5), Rgb(rho),
                         {std::make_shared<PointLight>(Vec3(0, 0, 3), Rgb(I))}, cam, 8, 8);
    RenderResult r = render_image(s, square_settings(8, 16, 4), quiet_options());
    double expected = rho / kPi * I / 4.0;
    EXPECT_NEAR(mean_covered(r.film, 0), expected, 0.01 * expected);
}

namespace {

// The icosphere with the faces around +z removed: a cap of half-angle `hole_deg` open
// toward the camera on the +z axis. Returns the mesh and the hole's share of the sphere's
// area, which for a sphere is also the form factor from any point of the inner wall to the
// hole: the probability that a diffusely reflected ray leaves.
std::pair<TriangleMesh, double> open_sphere(float hole_deg) {
    TriangleMesh m = icosphere({0, 0, 0}, 1, 4);
    std::vector<uint32_t> kept;
    double total = 0, removed = 0;
    const float cos_hole = std::cos(hole_deg * kPi / 180);
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        Vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
             c = m.positions[m.indices[t + 2]];
        double area = 0.5 * length(cross(b - a, c - a));
        total += area;
        if ((a.z + b.z + c.z) / 3 > cos_hole) {
            removed += area;
            continue;
        }
        kept.insert(kept.end(), {m.indices[t], m.indices[t + 1], m.indices[t + 2]});
    }
    m.indices = kept;
    m.material_ids.assign(kept.size() / 3, 0);
    return {std::move(m), removed / total};
}

// Looking into the hole from outside: every camera ray passes through the opening (rim at
// 11° off axis) and lands on the inner wall.
CameraParams into_the_hole() {
    CameraParams c = looking_at_origin();
    c.fov_deg = 16;
    return c;
}

// Far and narrow: the camera sees the unit sphere almost orthographically.
CameraParams far_view() {
    CameraParams c;
    c.from = Vec3(0, 0, 40);
    c.at = Vec3(0, 0, 0);
    c.up = Vec3(0, 1, 0);
    c.fov_deg = 3;
    return c;
}

Scene with_coat(Scene s, Rgb base, float roughness, float ior) {
    s.materials[0] = std::make_unique<CoatedMaterial>(SurfaceColour{base, {}}, roughness, ior);
    return s;
}

}  // namespace

// A white Lambert sphere open toward the camera (hole 40°, 11.7 % of the area) in a uniform
// environment: the camera looks through the hole at the inner wall, and light leaves after
// 1/0.117 ≈ 8.5 bounces on average, so Russian roulette (from the fourth vertex) decides most
// paths. The full render returns the environment within 1 %. With the depth capped at d the
// wall returns the light that left within d bounces, 1 − (1 − f)^d in closed form: d = 1, 2
// give 0.12 and 0.22, proving the paths need many bounces to get there.
// Catches (docs/testing.md): roulette survivors not divided by 1 − q, throughput lost or
// gained at deep vertices (the convex sphere cannot see either).
TEST(Furnace, OpenSphereFurnaceNeedsManyBounces) {
    auto [mesh, f] = open_sphere(40);
    ASSERT_GT(f, 0.10);
    ASSERT_LT(f, 0.13);
    Rgb env(1.0f);
    for (int depth : {1, 2, 256}) {
        Scene s = make_scene(mesh, Rgb(1.0f), {std::make_shared<EnvironmentLight>(env)},
                             into_the_hole(), 24, 24);
        RenderResult r =
            render_image(s, square_settings(24, depth == 256 ? 128 : 32, depth), quiet_options());
        double expected = depth == 256 ? 1.0 : 1 - std::pow(1 - f, depth);
        double got = mean_covered(r.film, 1);
        std::printf("  max depth %3d: %.4f (expected %.4f)\n", depth, got, expected);
        EXPECT_NEAR(got, expected, (depth == 256 ? 0.01 : 0.03) * expected) << "depth " << depth;
        EXPECT_EQ(r.stats.invalid_samples, 0u);
        EXPECT_EQ(r.stats.refused_rays, 0u);
    }
}

// A coated sphere with a white base in a uniform environment: energy conservation bounds the
// radiance by the environment's, and the coat's own loss bounds it below. A white base under a
// smooth coat is invisible (hemispherical albedo F_dr + (1 − F_dr)(1 − F_dr,int)/(1 − F_dr,int)
// = 1, Mitsuba's plastic), so at roughness 0.05 the image is within 1 % of the environment; at
// roughness 0.5 each pixel lies in [1 − F(cos θo), 1] (coated_diffuse.h), so the disk's mean
// lies in [1 − F_dr,ext, 1]. Opened as above, the smooth white coat stays within 2 % after ~9
// bounces.
// Catches: a coat that adds energy (its Fresnel weight or the diffuse series' η² wrong), a
// diffuse part that does not return 1 − F(cos θo) for a white base.
TEST(Furnace, WhiteCoatedSphereIsBoundedByTheEnvironment) {
    Rgb env(1.0f);
    const float ior = 1.4f;
    const double lower_rough = 1 - blanch::testing::fresnel_diffuse_reflectance_by_quadrature(ior);
    for (float roughness : {0.05f, 0.5f}) {
        Scene s =
            with_coat(make_scene(icosphere({0, 0, 0}, 1, 4), Rgb(1.0f),
                                 {std::make_shared<EnvironmentLight>(env)}, far_view(), 32, 32),
                      Rgb(1.0f), roughness, ior);
        RenderResult r = render_image(s, square_settings(32, 256, 8), quiet_options());
        for (int c = 0; c < 3; ++c) {
            double got = mean_covered(r.film, c);
            std::printf("  white coat r %.2f: channel %d %.4f (bounds %.4f .. 1)\n", roughness, c,
                        got, roughness < 0.1f ? 0.99 : lower_rough);
            EXPECT_LE(got, 1.005) << "roughness " << roughness;
            EXPECT_GE(got, roughness < 0.1f ? 0.99 : lower_rough) << "roughness " << roughness;
        }
    }
    auto [mesh, f] = open_sphere(40);
    Scene s = with_coat(make_scene(mesh, Rgb(1.0f), {std::make_shared<EnvironmentLight>(env)},
                                   into_the_hole(), 24, 24),
                        Rgb(1.0f), 0.05f, ior);
    RenderResult r = render_image(s, square_settings(24, 128, 256), quiet_options());
    double got = mean_covered(r.film, 1);
    std::printf("  open sphere, white coat r 0.05: %.4f\n", got);
    EXPECT_LE(got, 1.01);
    EXPECT_GE(got, 0.98);
}
