// The object-ID AOV ("id" layer of the film): 0 where the pixel's first camera sample hits
// nothing, 1 on the hand, 2 on the held object (Scene::object_material). With one sample per
// pixel the coverage A is that sample's hit, so id and A must agree pixel for pixel.
#include <gtest/gtest.h>

#include <algorithm>

#include "renders/render_image.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

using namespace blanch;

namespace {

int channel(const Image& img, const std::string& name) {
    auto it = std::find(img.channel_names.begin(), img.channel_names.end(), name);
    return it == img.channel_names.end() ? -1 : int(it - img.channel_names.begin());
}

}  // namespace

TEST(ObjectIdAov, HandPixelsAreOneBackgroundZeroAndTheObjectMaterialTwo) {
    Job job = default_job(source_dir() + "/scenes");
    job.render.width = 48;
    job.render.height = 48;
    job.render.spp = 1;
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    RenderOptions o;
    o.quiet = true;
    Image film = render_image(scene, job.render, o).film;
    const int id = channel(film, "id");
    ASSERT_GE(id, 0);
    size_t hand = 0, background = 0;
    for (int y = 0; y < film.height; ++y)
        for (int x = 0; x < film.width; ++x) {
            float a = film.at(x, y, 3), v = film.at(x, y, id);
            ASSERT_EQ(v, a == 1.0f ? float(kIdHand) : float(kIdBackground)) << x << "," << y;
            (a == 1.0f ? hand : background)++;
        }
    EXPECT_GT(hand, 100u);
    EXPECT_GT(background, 100u);

    // Every hand triangle uses one of the scene's materials; naming each in turn the object's
    // turns its pixels to 2 and leaves the others at 1.
    size_t object_pixels = 0;
    for (int m = 0; m < int(scene.materials.size()); ++m) {
        scene.object_material = m;
        Image f = render_image(scene, job.render, o).film;
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x) {
                float v = f.at(x, y, id);
                if (f.at(x, y, 3) != 1.0f) {
                    ASSERT_EQ(v, float(kIdBackground));
                    continue;
                }
                ASSERT_TRUE(v == float(kIdHand) || v == float(kIdObject)) << v;
                object_pixels += v == float(kIdObject);
            }
    }
    EXPECT_EQ(object_pixels, hand);  // each hand pixel was the "object" exactly once
}
