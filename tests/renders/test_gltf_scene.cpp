// A user's own glTF in a job: a 10 cm hard-edged cube stays a 10 cm cube at the job's default
// subdivision, its faces shade flat under the file's KHR_lights_punctual directional light
// (nothing smeared across its edges), and a "subdivision.meshes" key names a mesh of the file.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "renders/render_image.h"
#include "scenes/job.h"
#include "scenes/scene.h"
#include "support/gltf_cube.h"
#include "support/scratch_dir.h"

using namespace blanch;
using blanch::testing::cube_with;
using blanch::testing::CubeGltf;
using blanch::testing::CubeNormals;

namespace {

Job cube_job(const CubeGltf& c, const std::string& extra = "") {
    const auto dir = blanch::testing::scratch_dir("gltf_scene");
    const std::string path = blanch::testing::write_cube_gltf(dir, "cube", c);
    const std::string text = R"({"scene": ")" + path + R"(",
        "camera": {"from": [0, 0, 0.5], "at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 20},
        "render": {"width": 32, "height": 32, "spp": 4})" +
                             extra + "}";
    return parse_job(text, (dir / "cube.json").string(), dir.string());
}

}  // namespace

TEST(GltfScene, CubeKeepsItsSizeAtTheDefaultSubdivision) {
    Job job = cube_job(cube_with(CubeNormals::PerFace));
    ASSERT_EQ(job.subdivision_level, 2);  // the default, meant for the hand
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    for (int i = 0; i < 3; ++i) {
        EXPECT_FLOAT_EQ(scene.geometry->bounds_min()[i], -0.05f);
        EXPECT_FLOAT_EQ(scene.geometry->bounds_max()[i], 0.05f);
    }
}

// Lit at 45 degrees by the file's directional light, the face toward the camera is one flat
// colour: a normal smoothed across the edges (welded corners) would brighten it toward the lit
// side and darken it toward the other.
TEST(GltfScene, FaceUnderTheFilesDirectionalLightShadesFlat) {
    for (CubeNormals normals : {CubeNormals::None, CubeNormals::PerFace}) {
        CubeGltf c = cube_with(normals);
        c.light_direction = "-1, 0, -1";
        Job job = cube_job(c);
        GltfAsset asset = load_scene_asset(job);
        ASSERT_EQ(asset.lights.size(), 1u);
        Scene scene = build_scene(job, asset);
        RenderOptions o;
        o.quiet = true;
        Image film = render_image(scene, job.render, o).film;
        // The face spans pixels ~6..25; keep inside it, away from the silhouette's filter.
        float lo = 1e30f, hi = 0;
        for (int y = 9; y < 23; ++y)
            for (int x = 9; x < 23; ++x) {
                lo = std::min(lo, film.at(x, y, 1));
                hi = std::max(hi, film.at(x, y, 1));
            }
        EXPECT_GT(lo, 0.0f);
        EXPECT_LT(hi / lo, 1.0001f) << "min " << lo << " max " << hi;
    }
}

TEST(GltfScene, SubdivisionMeshesKeyNamesAMeshOfTheFile) {
    Job job = cube_job({}, R"(, "subdivision": {"meshes": {"Cube": 2}})");
    GltfAsset asset = load_scene_asset(job);
    Scene scene = build_scene(job, asset);
    EXPECT_LT(scene.geometry->bounds_max().x, 0.049f);  // refined: the corners round in
    Job bad = cube_job({}, R"(, "subdivision": {"meshes": {"Cub": 2}})");
    try {
        build_scene(bad, asset);
        FAIL() << "an unknown mesh name was accepted";
    } catch (const InputError& e) {
        const std::string what = e.message();
        EXPECT_NE(what.find("Cub"), std::string::npos) << what;
        EXPECT_NE(what.find("it has: Cube, cube-node"), std::string::npos) << what;
        EXPECT_NE(what.find("cube.json:3"), std::string::npos) << what;  // the key's line
    }
}
