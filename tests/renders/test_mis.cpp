// MIS: next event estimation only, BSDF sampling only and their power-heuristic combination
// are three estimators of the same integral; their images must agree within noise.
#include <gtest/gtest.h>

#include "analytic_scenes.h"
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
