// Command-line numbers at the edge: --spp -1 and --seed -1 are refused (the "not given"
// sentinel once was -1, so they were silently ignored), synth --size huge is refused before
// anything is allocated; each exits 2 within a second of CPU.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "support/cli_run.h"
#include "support/cpu_budget.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;

TEST(BadCli, NegativeSppSeedAndThreadsAreRefused) {
    const std::string out = (blanch::testing::scratch_dir("bad_cli") / "out.exr").string();
    for (const char* args : {"--spp -1", "--spp 0", "--seed -1", "--threads -1",
                             "--noise-threshold 2", "--noise-metric rgb"}) {
        auto r =
            blanch::testing::run_blanch(std::string("render -q --res 4x4 ") + args + " -o " + out);
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find(std::string(args).substr(0, std::string(args).find(' '))),
                  std::string::npos)
            << args << ": " << r.err;
        EXPECT_LT(r.cpu_seconds, blanch::testing::refusal_cpu_budget()) << args;
    }
}

TEST(BadCli, HugeSynthSizeIsRefusedBeforeAllocating) {
    const std::string dir = (blanch::testing::scratch_root() / "bad_cli_synth").string();
    for (const char* size : {"100000x100000", "99999999999x16", "10000x10000"}) {
        auto r = blanch::testing::run_blanch("synth -o " + dir + " --size " + size);
        EXPECT_EQ(r.code, 2) << size << ": " << r.err;
        EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
        EXPECT_LT(r.cpu_seconds, blanch::testing::refusal_cpu_budget()) << size;
    }
    EXPECT_FALSE(fs::exists(dir + "/forces.csv"));
}

// A path the OS refuses (an output folder under a regular file, an image name longer than a
// file name may be) is the user's input: exit 2 naming it, no std::filesystem text. The image
// name case was found by fuzzing forces.csv (tests/fuzz/regressions/forces_csv/).
TEST(BadCli, PathsTheOsRefusesAreNamedAndExitTwo) {
    const fs::path dir = blanch::testing::scratch_dir("bad_cli_paths");
    const fs::path file = dir / "a_file";
    {
        std::FILE* f = std::fopen(file.c_str(), "w");
        ASSERT_TRUE(f);
        std::fclose(f);
    }
    auto r = blanch::testing::run_blanch("synth -o " + (file / "set").string() + " --size 16x16");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("a_file"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("filesystem"), std::string::npos) << r.err;

    const fs::path set = dir / "set";
    fs::create_directories(set);
    {
        std::FILE* f = std::fopen((set / "forces.csv").c_str(), "w");
        ASSERT_TRUE(f);
        std::fprintf(f, "image,force_n\n%s.png,1.0\n", std::string(5000, 'x').c_str());
        std::fclose(f);
    }
    r = blanch::testing::run_blanch("fit " + set.string() + " -o " + (dir / "model").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("forces.csv:2"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("filesystem"), std::string::npos) << r.err;
}

// A glTF whose binary buffer says 0 bytes made tinygltf index an empty vector: `render` exited
// 1 printing "vector::_M_range_check". A library's range or length error while a file is read
// names the file and exits 2 (core/input_guard.h).
TEST(BadCli, AGlbWithAnEmptyBufferExitsTwoNamingTheFile) {
    const fs::path dir = blanch::testing::scratch_dir("bad_cli_gltf");
    const std::string glb =
        blanch::testing::source_dir() + "/tests/fuzz/regressions/gltf/glb_buffer_of_zero_bytes.glb";
    const fs::path job = dir / "job.json";
    {
        std::FILE* f = std::fopen(job.c_str(), "w");
        ASSERT_TRUE(f);
        std::fprintf(f, "{\"scene\": \"%s\"}\n", glb.c_str());
        std::fclose(f);
    }
    auto r = blanch::testing::run_blanch("render -q --res 4x4 " + job.string() + " -o " +
                                         (dir / "out.exr").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("glb_buffer_of_zero_bytes.glb: malformed file"), std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("_M_range_check"), std::string::npos) << r.err;
}
