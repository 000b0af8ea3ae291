// The model folder round-trips through save_model / load_model, which the renderer uses, and
// `blanch synth` / `blanch fit` are deterministic.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image.h"
#include "fitting/fit.h"
#include "synth_fixture.h"

namespace fs = std::filesystem;
using namespace blanch::fitting;

TEST(ModelIo, RoundTripsThroughTheFolder) {
    std::string dir = fixture::synth_set("io", fixture::small_synth(1, 0.004));
    FitOptions o;
    o.resolution = 48;
    FitResult fit = fit_model(prepare_examples(read_example_set(dir), o), o);
    std::string out = (fixture::scratch_dir() / "io_model").string();
    save_model(fit.model, out);
    FingertipModel m = load_model(out);
    EXPECT_EQ(m.sigma_h, fit.model.sigma_h);
    EXPECT_EQ(m.components, 4);
    EXPECT_EQ(m.eigen.channels, 4);
    EXPECT_EQ(m.eigen.pixels, fit.model.eigen.pixels);
    EXPECT_EQ(m.base.pixels, fit.model.base.pixels);
    EXPECT_EQ(m.mask.pixels, fit.model.mask.pixels);
    for (double f = -1; f < 13; f += 0.25)
        EXPECT_EQ(m.coefficients(f), fit.model.coefficients(f)) << f;
    auto j = nlohmann::json::parse(blanch::read_text_file(out + "/model.json"));
    EXPECT_EQ(j["format"], "blanch-fingertip-model");
    EXPECT_EQ(j["version"], blanch::fitting::kModelVersion);
    EXPECT_EQ(j["log_base"], "e");
    EXPECT_EQ(j["examples"].size(), 10u);
}

TEST(ModelIo, BadModelFilesAreInputErrors) {
    std::string out = (fixture::scratch_dir() / "bad_model").string();
    fs::create_directories(out);
    EXPECT_THROW(load_model(out), blanch::InputError);  // no model.json
    blanch::write_text_file(out + "/model.json", "{ not json");
    try {
        load_model(out);
        FAIL();
    } catch (const blanch::InputError& e) {
        EXPECT_EQ(e.file(), out + "/model.json");
    }
    blanch::write_text_file(out + "/model.json", R"({"format": "something-else", "version": 1})");
    EXPECT_THROW(load_model(out), blanch::InputError);
}

TEST(Determinism, SameSeedSameBytes) {
    std::string a = (fixture::scratch_dir() / "det_a").string(),
                b = (fixture::scratch_dir() / "det_b").string();
    for (const std::string& d : {a, b}) {
        auto r = fixture::run_blanch("synth -o \"" + d +
                                     "\" --size 64x64 --seed 3 --jitter 1 --drift 0.02 --bits 8");
        ASSERT_EQ(r.exit_code, 0) << r.output;
        r = fixture::run_blanch("fit \"" + d + "\" -o \"" + d +
                                "/model\" --resolution 64 --no-report -q");
        ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    for (const char* f : {"ex05.png", "forces.csv", "pressure/ex05.csv", "mask.png"})
        EXPECT_TRUE(blanch::read_text_file(a + "/" + f) == blanch::read_text_file(b + "/" + f))
            << f;
    // EXR headers carry a capture date: compare the pixels.
    for (const char* f :
         {"truth/dq_ex05.exr", "model/eigen.exr", "model/base.exr", "model/mask.exr"})
        EXPECT_TRUE(blanch::read_image(a + "/" + f, false).pixels ==
                    blanch::read_image(b + "/" + f, false).pixels)
            << f;
    // model.json names its source folder; everything else must match.
    auto ja = nlohmann::json::parse(blanch::read_text_file(a + "/model/model.json"));
    auto jb = nlohmann::json::parse(blanch::read_text_file(b + "/model/model.json"));
    ja.erase("source");
    jb.erase("source");
    EXPECT_EQ(ja, jb);
}
