// `blanch pigment` end to end (cli/cmd_pigment.cpp): the JSON it writes holds a unit σh with
// positive components and the angles it prints, recomputed here from σh and the paper's
// vectors; bad arguments exit 2 with the option named, before any work.
// Catches (docs/testing.md): angles computed against the wrong vector, a non-unit σh in the
// JSON, a bad blood fraction accepted or reported as a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/cli_run.h"
#include "support/scratch_dir.h"

using namespace blanch::testing;
namespace fs = std::filesystem;

namespace {

double angle_deg(const double* a, const double* b) {
    double d = 0, na = 0, nb = 0;
    for (int i = 0; i < 3; ++i) {
        d += a[i] * b[i];
        na += a[i] * a[i];
        nb += b[i] * b[i];
    }
    return std::acos(std::min(1.0, d / std::sqrt(na * nb))) * 180 / M_PI;
}

}  // namespace

TEST(CliPigment, JsonHoldsAUnitPigmentAndItsAngles) {
    fs::path dir = scratch_dir("cli_pigment");
    CliResult r = run_blanch_in(dir, "pigment --photons 300 -q --json p.json");
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(slurp(dir / "p.json"));
    double s[3] = {j["sigma_h"][0], j["sigma_h"][1], j["sigma_h"][2]};
    EXPECT_NEAR(s[0] * s[0] + s[1] * s[1] + s[2] * s[2], 1.0, 1e-5);
    for (double c : s) EXPECT_GT(c, 0);
    const double paper[3] = {0.19, 0.77, 0.61};
    const double mean[3] = {0.1584 + 0.1905 + 0.2386, 0.7786 + 0.7810 + 0.7513,
                            0.6072 + 0.5948 + 0.6153};
    EXPECT_NEAR(double(j["angle_to_paper_deg"]), angle_deg(s, paper), 0.01);
    EXPECT_NEAR(double(j["angle_to_subject_mean_deg"]), angle_deg(s, mean), 0.01);
    EXPECT_EQ(j["blood_fractions"].size(), 5u);
    EXPECT_EQ(j["linear_srgb"].size(), 5u);
    EXPECT_EQ(j["parameters"]["illuminant"], "D65");
    EXPECT_NE(r.out.find("angle to the paper's sigma_h"), std::string::npos) << r.out;
}

TEST(CliPigment, BadArgumentsExitTwo) {
    fs::path dir = scratch_dir("cli_pigment");
    for (const char* bad :
         {"--blood-fraction 2 --blood-fraction 0.1", "--blood-fraction 0.1",
          "--blood-fraction x --blood-fraction 0.1", "--saturation 1.5", "--photons 0"}) {
        CliResult r = run_blanch_in(dir, std::string("pigment ") + bad);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
        EXPECT_NE(r.err.find("blanch"), std::string::npos) << bad << ": " << r.err;
        EXPECT_EQ(r.err.find("stopped at"), std::string::npos) << bad << ": " << r.err;
    }
}
