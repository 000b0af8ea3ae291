// The same job and seed give bit-identical films whatever the thread count; another seed
// gives another image. Also through the binary on the default skin job in subsurface mode,
// whose random walks draw from per-sample generators.
#include <gtest/gtest.h>

#include <filesystem>

#include "analytic_scenes.h"
#include "core/image.h"
#include "core/rect_light.h"
#include "renders/render_image.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"

using namespace blanch;
using namespace blanch::testing;

static Image render_with(int threads, uint32_t seed) {
    CameraParams cam;
    cam.from = Vec3(0.3f, 0.5f, 3);
    cam.fov_deg = 40;
    Scene s = make_scene(icosphere({0, 0, 0}, 1, 3), Rgb(0.7f),
                         {std::make_shared<RectLight>(Vec3(1, 2, 1), Vec3(-0.4f, -1, -0.4f),
                                                      Vec2(0.5f, 0.5f), Rgb(20)),
                          std::make_shared<EnvironmentLight>(Rgb(0.1f))},
                         cam, 40, 28);
    RenderSettings rs;
    rs.width = 40;
    rs.height = 28;
    rs.spp = 8;
    rs.seed = seed;
    RenderOptions o;
    o.quiet = true;
    o.threads = threads;
    return render_image(s, rs, o).film;
}

TEST(Determinism, OneAndTwoThreadsGiveBitIdenticalFilms) {
    Image a = render_with(1, 3), b = render_with(2, 3);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
}

TEST(Determinism, SeedChangesTheNoise) {
    Image a = render_with(2, 3), b = render_with(2, 4);
    EXPECT_NE(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)));
}

TEST(Determinism, SubsurfaceSkinIsBitIdenticalForAnyThreadCount) {
    namespace fs = std::filesystem;
    fs::path dir = blanch::testing::scratch_dir("determinism");
    Image films[2];
    for (int threads = 1; threads <= 2; ++threads) {
        fs::path out = dir / ("sss_" + std::to_string(threads) + ".exr");
        auto r = run_blanch("render -q --mode subsurface --res 40x30 --spp 4 --threads " +
                            std::to_string(threads) + " -o " + out.string());
        ASSERT_EQ(r.code, 0) << r.err;
        films[threads - 1] = read_image(out.string(), false);
    }
    ASSERT_EQ(films[0].pixels.size(), films[1].pixels.size());
    EXPECT_EQ(0, std::memcmp(films[0].pixels.data(), films[1].pixels.data(),
                             films[0].pixels.size() * sizeof(float)));
}
