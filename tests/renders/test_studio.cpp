// The studio preset on the hand (scenes/studio_preset.h), as `blanch turntable` uses it by
// default: from every view of an orbit the sweep fills the frame behind the hand, and its
// pixels are background in the id layer.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "renders/render_image.h"
#include "renders/turntable.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/test_paths.h"

using namespace blanch;
using blanch::testing::source_dir;

// Catches: a backdrop on the camera's side only (the orbit's back views show the environment),
// a backdrop counted as the hand in the id layer, the preset's lights missing.
TEST(Studio, EveryOrbitViewSeesTheSweepBehindTheHand) {
    const std::string data_dir = source_dir() + "/scenes";
    nlohmann::json doc = nlohmann::json::parse(read_text_file(data_dir + "/jobs/default.json"));
    doc["lights"] = "studio";
    doc["subdivision"]["level"] = 0;
    doc["render"]["width"] = doc["render"]["height"] = 24;
    doc["render"]["spp"] = 1;
    Job job = parse_job(doc.dump(), "<studio job>", data_dir + "/jobs");
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    ASSERT_GE(scene.backdrop_material, 0);
    int rects = 0;
    for (const auto& l : scene.lights) rects += l->is_infinite() ? 0 : 1;
    EXPECT_EQ(rects, 3);
    const CameraParams base = scene.camera.params();
    RenderOptions o;
    o.quiet = true;
    for (int n = 1; n <= 8; ++n) {
        scene.camera = Camera(orbit_camera(base, n, 8), 24, 24);
        RenderResult r = render_image(scene, job.render, o);
        const Image& f = r.film;
        int hand = 0, backdrop = 0;
        for (int y = 0; y < f.height; ++y)
            for (int x = 0; x < f.width; ++x) {
                ASSERT_EQ(f.at(x, y, 3), 1.0f)
                    << "view " << n << " pixel " << x << "," << y << " sees past the backdrop";
                float id = f.at(x, y, 16);
                ASSERT_TRUE(id == float(kIdBackground) || id == float(kIdHand)) << id;
                (id == float(kIdHand) ? hand : backdrop) += 1;
            }
        EXPECT_GT(hand, 0) << "view " << n;
        EXPECT_GT(backdrop, 0) << "view " << n;
    }
}
