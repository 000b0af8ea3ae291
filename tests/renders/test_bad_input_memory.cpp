// The render's memory estimate (film + its write copy + sums + checkpoint + BVH) is checked
// before the film is allocated, and a render that would not fit is refused with both figures;
// the estimate is measured against the peak resident memory of real renders.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "renders/render_image.h"
#include "support/cli_run.h"

using namespace blanch;

namespace {

// Peak resident memory (the child's ru_maxrss, kB) of `blanch render` of a job whose camera
// looks away from the hand at a grey sky, so that the 16 samples a pixel cost little.
long peak_rss_kb(const std::string& res, bool checkpoint) {
    namespace fs = std::filesystem;
    const fs::path d =
        blanch::testing::scratch_dir("render_memory_" + res + (checkpoint ? "_ck" : ""), true);
    std::ofstream(d / "away.json")
        << R"({"scene": ")" << blanch::testing::source_dir() << R"(/scenes/assets/hand/right.glb",
  "subdivision": {"scheme": "catmull-clark", "level": 0},
  "camera": {"from": [0, 0, 1], "at": [0, 0, 2], "up": [0, 1, 0], "fov_deg": 30},
  "lights": [], "environment": {"radiance": [0.5, 0.5, 0.5]},
  "materials": {"default": {"type": "diffuse", "albedo": [0.8, 0.55, 0.45]}},
  "render": {"width": 64, "height": 64, "spp": 32, "seed": 0, "max_depth": 2}})";
    // With a checkpoint, a time limit spent before the second round: the first (16 spp) always
    // completes, then the render stops and saves its state, deterministically.
    const std::string args =
        "render " + (d / "away.json").string() + " --res " + res + " --threads 2 -q -o " +
        (d / "out.exr").string() +
        (checkpoint ? " --time-limit 1e-9 --checkpoint " + (d / "state.ckpt").string()
                    : " --spp 16") +
        " 2>" + (d / "err.txt").string();
    const pid_t pid = blanch::testing::start_blanch(args);
    int status = 0;
    rusage usage{};
    EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << blanch::testing::slurp(d / "err.txt");
    if (checkpoint) {
        EXPECT_TRUE(fs::exists(d / "state.ckpt")) << blanch::testing::slurp(d / "err.txt");
    }
    return usage.ru_maxrss;
}

}  // namespace

// The estimate the memory check refuses renders by, against the peak resident memory of real
// renders: what a 640x640 render adds over a 16x16 one of the same scene (the scene, the
// libraries and the threads are the same in both) must be at most the estimate's difference,
// and more than half of it (an estimate far above what is used refuses renders that fit). A
// checkpointed render builds its file in memory besides the film and the sums: the estimate
// without it (276 B a pixel) was below the 320 B a pixel such a render used.
TEST(RenderMemory, PeakResidentMemoryOfARenderIsWithinTheEstimate) {
#if defined(__SANITIZE_ADDRESS__)
    // ASan's shadow memory and its quarantine of freed blocks are resident too: the sanitized
    // build's RSS does not measure the renderer's allocations (120 MB against 117 plain).
    GTEST_SKIP() << "peak RSS is not the renderer's under AddressSanitizer";
#endif
    for (bool checkpoint : {false, true}) {
        const double measured =
            1024.0 * double(peak_rss_kb("640x640", checkpoint) - peak_rss_kb("16x16", checkpoint));
        const double estimated = render_memory_bytes(640, 640, 0, false, checkpoint) -
                                 render_memory_bytes(16, 16, 0, false, checkpoint);
        std::printf("  %s: measured %.1f MB, estimated %.1f MB\n",
                    checkpoint ? "checkpointed" : "plain", measured / 1e6, estimated / 1e6);
        EXPECT_LE(measured, estimated) << (checkpoint ? "with a checkpoint" : "plain");
        EXPECT_GT(measured, 0.5 * estimated) << (checkpoint ? "with a checkpoint" : "plain");
    }
    // The job limit 16384 x 16384 with denoising and a checkpoint: no overflow in the arithmetic.
    const double big = render_memory_bytes(16384, 16384, 0, true, true);
    EXPECT_NEAR(big / render_memory_bytes(8192, 8192, 0, true, true), 4.0, 1e-6);
}

TEST(RenderMemory, RefusedWithTheFiguresWhenItDoesNotFit) {
    EXPECT_NO_THROW(check_render_memory(1e9, 2e9));
    try {
        check_render_memory(34.4e9, 8e9);
        ADD_FAILURE() << "34 GB accepted with 8 GB available";
    } catch (const InputError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("about 34.4 GB"), std::string::npos) << what;
        EXPECT_NE(what.find("8.0 GB of memory available"), std::string::npos) << what;
    }
}
