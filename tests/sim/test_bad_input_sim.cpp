// Simulation limits and log times: the log ends exactly at the duration at any accepted rate
// (300 Hz once ended at 1.11 s), a simulation too long to run (duration 1e9 s, rate 1e9 Hz) is
// refused before anything runs, and unphysical scenario numbers are refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "geometry/gltf.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "support/cli_run.h"
#include "support/cpu_budget.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using blanch::testing::source_dir;

namespace blanch::sim {
namespace {

namespace fs = std::filesystem;

const GltfAsset& hand() {
    static const GltfAsset a = load_gltf(source_dir() + "/scenes/assets/hand/right.glb");
    return a;
}

fs::path scratch() {
    return blanch::testing::scratch_dir("sim_limits");
}

std::string error_of(const std::string& text) {
    try {
        parse_scenario(text, "bad.json");
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "bad.json");
        return e.what();
    }
    ADD_FAILURE() << "no InputError for " << text;
    return "";
}

}  // namespace

TEST(SimSchedule, RecordsLandOnTheRateGridAndTheLastOnTheDuration) {
    for (double rate : {100.0, 300.0, 1500.0}) {
        Scenario s;
        s.duration_s = 0.3;
        s.rate_hz = rate;
        SimSchedule k = simulation_schedule(s, kDefaultMaxSimSteps);
        EXPECT_LE(k.timestep_s, s.timestep_s) << rate;
        EXPECT_NEAR(k.timestep_s * double(k.steps_per_record), 1.0 / rate, 1e-15) << rate;
        SimResult r = simulate(s, hand());
        ASSERT_FALSE(r.samples.empty());
        EXPECT_EQ(r.samples.back().t_s, s.duration_s) << rate << " Hz";
        EXPECT_EQ(r.samples.size(), size_t(std::lround(s.duration_s * rate)) + 1) << rate;
        for (size_t i = 0; i < r.samples.size(); ++i)
            EXPECT_NEAR(r.samples[i].t_s, double(i) / rate, 1e-12) << rate << " Hz, record " << i;
    }
}

TEST(SimSchedule, CliLogEndsAtTheDurationAt100And300And1500Hz) {
    for (int rate : {100, 300, 1500}) {
        fs::path log = scratch() / ("rate" + std::to_string(rate) + ".jsonl");
        auto r = testing::run_blanch("simulate -q --duration 0.2 --rate " + std::to_string(rate) +
                                     " -o " + log.string());
        ASSERT_EQ(r.code, 0) << r.err;
        std::ifstream in(log);
        std::string line, last;
        while (std::getline(in, line))
            if (!line.empty()) last = line;
        // {"t": 0.2, ...}: the last record's time is the duration.
        EXPECT_EQ(last.rfind("{\"t\": 0.2,", 0), 0u) << rate << " Hz: " << last.substr(0, 40);
    }
}

TEST(SimSchedule, HugeDurationOrRateIsRefusedBeforeRunning) {
    Scenario s;
    s.path = "scenario.json";
    s.duration_s = 1e9;
    try {
        simulation_schedule(s, kDefaultMaxSimSteps);
        ADD_FAILURE() << "1e9 s accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("1e+12 steps"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--max-steps"), std::string::npos) << e.what();
    }
    fs::path log = scratch() / "huge.jsonl";
    for (const char* args : {"--duration 1e9", "--rate 1e9"}) {
        auto r = testing::run_blanch(std::string("simulate -q ") + args + " -o " + log.string());
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find("grip-ramp.json: the simulation needs"), std::string::npos) << r.err;
        EXPECT_LT(r.cpu_seconds, blanch::testing::refusal_cpu_budget()) << args;
    }
    // The limit is the user's to raise: one more step than allowed is refused, exactly enough
    // is accepted.
    s.duration_s = 0.01;
    EXPECT_NO_THROW(simulation_schedule(s, 10));
    EXPECT_THROW(simulation_schedule(s, 9), InputError);
}

TEST(SimScenario, UnphysicalNumbersAreRefused) {
    EXPECT_NE(error_of(R"({"timestep_s": 5})").find("'timestep_s' must be at most 0.01"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"object": {"rotation_xyzw": [1e200, 0, 0, 1]}})")
                  .find("must be a unit quaternion"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"grip": 1e300})").find("'grip' must be in [0, 1000]"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"duration_s": 1e999})").find("out of range"), std::string::npos);
    EXPECT_NE(error_of(R"({"gravity_m_s2": -1e9})").find("gravity_m_s2"), std::string::npos);
}

}  // namespace blanch::sim
