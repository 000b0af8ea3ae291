// The rendered shader-albedo AOV of the default skin job equals the paper's Figure 10
// evaluated here, in double precision, at each pixel's first hit: the test retraces each
// pixel's single camera sample (same sampler, same filter, same camera) to find the uv.
#include <gtest/gtest.h>

#include "core/filter.h"
#include "core/sampler.h"
#include "renders/render_image.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

using namespace blanch;

TEST(SkinAov, ShaderAlbedoAovIsFigure10AtEveryPixelsHit) {
    Job job = default_job(source_dir() + "/scenes");
    job.render.width = 96;
    job.render.height = 96;
    job.render.spp = 1;
    job.forces_n = {2.0, 8.0, 8.0, 0.0, 11.0};
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    RenderOptions o;
    o.quiet = true;
    Image film = render_image(scene, job.render, o).film;

    // The model and textures the material was built from (cached in the job's resources).
    std::string model_dir = source_dir() + "/scenes/models/default";
    auto model = job.skin_resources->model(model_dir);
    auto tex = job.skin_resources->textures(model_dir, asset, 1024, "", "");
    auto y = finger_coefficients(*model, job.forces_n);

    Sampler sampler(1, job.render.seed);
    GaussianFilter filter;
    size_t fingertip_pixels = 0, checked = 0;
    for (int py = 0; py < film.height; ++py)
        for (int px = 0; px < film.width; ++px) {
            if (film.at(px, py, 3) != 1.0f) continue;  // background
            sampler.start_pixel_sample(uint32_t(px), uint32_t(py), 0);
            Vec2 offset = filter.sample(sampler.get_2d());
            Ray ray = scene.camera.generate_ray(Vec2(px + 0.5f + offset.x, py + 0.5f + offset.y),
                                                {0.5f, 0.5f});
            SurfaceHit hit;
            ASSERT_TRUE(scene.geometry->intersect(ray, &hit));
            Vec2 uv = hit.uv;
            Rgb base = clamp(tex->base.sample_rgb(uv), 0.0f, 1.0f);
            double a = std::clamp(tex->stia.sample(uv, 3), 0.0f, 1.0f);
            const Image& st_img = tex->stia.image();
            int fx = int(std::floor(uv.x * st_img.width)) % st_img.width;
            int fy = int(std::floor(uv.y * st_img.height)) % st_img.height;
            int finger = int(std::lround(st_img.at((fx + st_img.width) % st_img.width,
                                                   (fy + st_img.height) % st_img.height, 2)));
            double expected[3] = {base.x, base.y, base.z};
            if (a > 0 && finger >= 0 && finger < 5) {
                Vec2 st(tex->stia.sample(uv, 0), tex->stia.sample(uv, 1));
                double dq = 0;
                for (int k = 0; k < 4; ++k)
                    dq += double(y[size_t(finger)][size_t(k)]) * tex->eigen.sample(st, k);
                if (dq != 0) {
                    ++fingertip_pixels;
                    for (int c = 0; c < 3; ++c) {
                        double b = base[c];
                        double alpha =
                            -std::log(std::max(b, 1.0 / 4096)) + dq * double(tex->sigma_h[c]);
                        expected[c] = (1 - a) * b + a * std::clamp(std::exp(-alpha), 0.0, 1.0);
                    }
                }
            }
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(film.at(px, py, 11 + c), expected[c], 2e-5) << px << "," << py;
            ++checked;
        }
    EXPECT_GT(checked, 1000u);
    EXPECT_GT(fingertip_pixels, 20u);  // the pressed fingertips are in view
}
