// Force traces: the viscosity filter as a time constant (a step gives the analytic
// exponential at any log rate; the paper's 0.95/0.05 blend at 100 Hz exactly), the CSV and
// JSON Lines readers (each malformed case an InputError naming the file and the line; BOM and
// CRLF accepted; a missing finger column is 0 N), and resampling at the frame rate.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scenes/force_trace.h"
#include "scenes/trace_sampling.h"
#include "scenes/viscosity_filter.h"

using namespace blanch;

namespace {

const std::vector<std::string> kJoints = {"wrist", "index-finger-phalanx-distal",
                                          "thumb-phalanx-distal"};

/// A step from 0 to `step_n` newtons on the index finger at t = 0, logged at `rate_hz`.
ForceTrace step_trace(double rate_hz, double duration_s, double step_n) {
    ForceTrace t;
    t.path = "step.csv";
    int n = int(std::lround(duration_s * rate_hz));
    for (int i = 0; i <= n; ++i) {
        TraceRecord r;
        r.time_s = i / rate_hz;
        r.forces_n[1] = i == 0 ? 0.0 : step_n;
        r.line = i + 2;
        t.records.push_back(r);
    }
    return t;
}

/// The InputError of parsing `text` as `path`; fails the test if none is thrown.
InputError parse_error(const std::string& text, const std::string& path) {
    try {
        parse_trace(text, path, kJoints);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return InputError("", "");
}

void expect_error(const std::string& text, const std::string& path, int line,
                  const std::string& fragment) {
    InputError e = parse_error(text, path);
    EXPECT_EQ(e.file(), path) << e.message();
    EXPECT_EQ(e.line(), line) << e.message();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.message();
}

}  // namespace

TEST(ViscosityFilter, TimeConstantIsThePapersBlend) {
    EXPECT_NEAR(viscosity_time_constant_s(), 0.19495, 1e-4);
    EXPECT_EQ(viscosity_beta(0.01), 0.95);  // exactly
    EXPECT_NEAR(viscosity_beta(0.001), std::exp(-0.001 / viscosity_time_constant_s()), 1e-15);
}

TEST(ViscosityFilter, HundredHertzReproducesTheBlendExactly) {
    ForceTrace t;
    t.path = "blend.csv";
    const double raw[] = {0, 3, 7, 7, 2, 0, 10, 10, 4};
    for (size_t i = 0; i < std::size(raw); ++i) {
        TraceRecord r;
        r.time_s = 0.01 * double(i);
        r.forces_n[2] = raw[i];
        t.records.push_back(r);
    }
    // The paper's update with the same starting value, done by hand.
    std::vector<FingerForces> f = filter_forces(t);
    double expect = raw[0];
    for (size_t i = 0; i < std::size(raw); ++i) {
        if (i > 0) expect = 0.95 * expect + 0.05 * raw[i];
        EXPECT_NEAR(f[i][2], expect, 1e-14) << "record " << i;
        EXPECT_EQ(f[i][0], 0.0);
    }
}

TEST(ViscosityFilter, StepGivesTheAnalyticExponentialAtAnyLogRate) {
    const double tau = viscosity_time_constant_s();
    for (double rate : {100.0, 1000.0}) {
        ForceTrace t = step_trace(rate, 1.0, 10.0);
        std::vector<FingerForces> f = filter_forces(t);
        for (size_t i = 0; i < t.records.size(); ++i) {
            double analytic = 10.0 * (1.0 - std::exp(-t.records[i].time_s / tau));
            ASSERT_NEAR(f[i][1], analytic, 1e-9) << rate << " Hz, t = " << t.records[i].time_s;
        }
    }
    // Resampled at 30 fps, the two logs give the same curve.
    ForceTrace a = step_trace(100, 1.0, 10.0), b = step_trace(1000, 1.0, 10.0);
    auto fa = sample_trace(a, filter_forces(a), 30, {}),
         fb = sample_trace(b, filter_forces(b), 30, {});
    ASSERT_EQ(fa.size(), fb.size());
    ASSERT_EQ(fa.size(), 31u);
    for (size_t k = 0; k < fa.size(); ++k) {
        // Linear interpolation between 100 Hz records of an exponential: within 0.02 N.
        EXPECT_NEAR(fa[k].forces_n[1], fb[k].forces_n[1], 0.02) << "frame " << k + 1;
        EXPECT_NEAR(fb[k].forces_n[1], 10.0 * (1 - std::exp(-fb[k].time_s / tau)), 2e-3);
    }
}

TEST(ViscosityFilter, OffGivesTheRawForces) {
    ForceTrace t = step_trace(100, 0.1, 10.0);
    std::vector<FingerForces> f = filter_forces(t, false);
    for (size_t i = 0; i < t.records.size(); ++i) EXPECT_EQ(f[i][1], t.records[i].forces_n[1]);
}

TEST(TraceParsing, CsvWithBomCrlfAndASubsetOfFingers) {
    std::string text =
        "\xEF\xBB\xBFtime_s,middle,index\r\n0.00,1.5,2\r\n\r\n0.01,2.5,3\r\n# a comment\r\n0.02, 0 "
        ",4\r\n";
    ForceTrace t = parse_trace(text, "grip.csv", kJoints);
    ASSERT_EQ(t.records.size(), 3u);
    EXPECT_EQ(t.records[0].time_s, 0.0);
    EXPECT_EQ(t.records[1].forces_n[2], 2.5);  // middle
    EXPECT_EQ(t.records[1].forces_n[1], 3.0);  // index
    EXPECT_EQ(t.records[2].forces_n[2], 0.0);
    for (const auto& r : t.records) {
        EXPECT_EQ(r.forces_n[0], 0.0);  // thumb: no column, 0 N
        EXPECT_EQ(r.forces_n[3], 0.0);
        EXPECT_EQ(r.forces_n[4], 0.0);
        EXPECT_FALSE(r.pose);
    }
    EXPECT_EQ(t.records[2].line, 6);
}

TEST(TraceParsing, JsonLinesWithBomCrlfForcesAndJoints) {
    std::string text =
        "\xEF\xBB\xBF{\"t\": 0, \"forces\": {\"index\": 1}}\r\n"
        "{\"t\": 0.01, \"forces\": {\"thumb\": 2, \"pinky\": 0.5},"
        " \"joints\": {\"index-finger-phalanx-distal\": [0, 0, 0.0998, 0.995]}}\r\n"
        "\r\n"
        "{\"t\": 0.02}\r\n";
    ForceTrace t = parse_trace(text, "grip.jsonl", kJoints);
    ASSERT_EQ(t.records.size(), 3u);
    EXPECT_EQ(t.records[0].forces_n[1], 1.0);
    EXPECT_EQ(t.records[1].forces_n[0], 2.0);
    EXPECT_EQ(t.records[1].forces_n[4], 0.5);
    EXPECT_EQ(t.records[1].forces_n[1], 0.0);
    ASSERT_TRUE(t.records[1].pose);
    Quat q = t.records[1].pose->at("index-finger-phalanx-distal");
    EXPECT_NEAR(q.norm(), 1.0f, 1e-6f);  // normalised
    EXPECT_FALSE(t.records[2].pose);
    EXPECT_EQ(t.records[2].line, 4);
}

TEST(TraceParsing, FormatByContentAndAMismatchedExtensionIsNamed) {
    EXPECT_EQ(detect_trace_format("a.log", "\xEF\xBB\xBF  {\"t\": 0}"), TraceFormat::JsonLines);
    EXPECT_EQ(detect_trace_format("a.log", "time_s,index\n"), TraceFormat::Csv);
    EXPECT_EQ(detect_trace_format("a.CSV", "time_s,index\n"), TraceFormat::Csv);
    EXPECT_EQ(detect_trace_format("a.ndjson", "\n{\"t\": 0}"), TraceFormat::JsonLines);
    // A JSON Lines log saved as .csv (and the other way round): the error names the file, the
    // first line of content and both formats.
    expect_error("\n{\"t\": 0, \"forces\": {\"index\": 1}}\n", "sim.csv", 2,
                 "content is JSON Lines");
    expect_error("time_s,index\n0,1\n", "t.jsonl", 1, "content is CSV");
    EXPECT_EQ(trace_format_of_extension("x.jsonl"), TraceFormat::JsonLines);
    EXPECT_EQ(trace_format_of_extension("x.Csv"), TraceFormat::Csv);
    EXPECT_FALSE(trace_format_of_extension("x.txt"));
    EXPECT_FALSE(trace_format_of_extension("csv"));
}

TEST(TraceParsing, MalformedCsvNamesFileAndLine) {
    expect_error("time_s,index\n0,1\n0.01,1\n0.01,2\n", "t.csv", 4, "not after");
    expect_error("time_s,index\n0,1\n0.01,2\n0.005,2\n", "t.csv", 4, "strictly");
    expect_error("time_s,index\n0,1\n0.01,nan\n", "t.csv", 3, "not a finite number");
    expect_error("time_s,index\n0,1\ninf,1\n", "t.csv", 3, "time_s is not a finite");
    expect_error("time_s,index\n0,1\n0.01,-0.5\n", "t.csv", 3, "negative");
    expect_error("time_s,index,wrist\n0,1,1\n", "t.csv", 1, "unknown column 'wrist'");
    expect_error("index,middle\n1,2\n", "t.csv", 1, "missing time column");
    expect_error("\n\ntime_s,index\n0,1\n0.01,1,2\n", "t.csv", 5, "expected 2");
    expect_error("time_s,index\n0,abc\n", "t.csv", 2, "not a number");
    expect_error("time_s,index\r\n", "t.csv", 0, "no records");
}

TEST(TraceParsing, MalformedJsonLinesNamesFileAndLine) {
    const std::string ok = "{\"t\": 0, \"forces\": {\"index\": 1}}\n";
    expect_error(ok + "{\"t\": 0, \"forces\": {\"index\": 1}}\n", "t.jsonl", 2, "not after");
    expect_error(ok + "{\"t\": 0.01, \"forces\": {\"index\": -1}}\n", "t.jsonl", 2, "negative");
    expect_error(ok + "{\"t\": 0.01, \"forces\": {\"index\": 1e999}}\n", "t.jsonl", 2,
                 "number out of range: 1e999");
    expect_error(ok + "{\"t\": 0.01, \"forces\": {\"index\": NaN}}\n", "t.jsonl", 2,
                 "malformed JSON");
    expect_error(ok + "{\"t\": 0.01, \"forces\": {\"palm\": 1}}\n", "t.jsonl", 2,
                 "unknown finger 'palm'");
    expect_error(ok + "\n{\"t\": 0.01, \"joints\": {\"index-knuckle\": [0, 0, 0, 1]}}\n", "t.jsonl",
                 3, "unknown joint 'index-knuckle'");
    expect_error(ok + "{\"t\": 0.01, \"joints\": {\"wrist\": [0, 0, 0, 0]}}\n", "t.jsonl", 2,
                 "zero quaternion");
    expect_error(ok + "{\"t\": 0.01, \"joints\": {\"wrist\": [0, 0, 1]}}\n", "t.jsonl", 2,
                 "[x, y, z, w]");
    expect_error(ok + "{\"t\": 0.01, \"joints\": {\"wrist\": [0, 0, 3, 1]}}\n", "t.jsonl", 2,
                 "not a unit quaternion");
    expect_error(ok + "{\"t\": 0.01, \"forces\": {\"index\": 1}\n", "t.jsonl", 2, "malformed JSON");
    expect_error(ok + "{\"forces\": {\"index\": 1}}\n", "t.jsonl", 2, "missing time");
    expect_error(ok + "{\"t\": \"0.01\"}\n", "t.jsonl", 2, "must be a number");
    expect_error(ok + "{\"t\": 0.01, \"force\": {}}\n", "t.jsonl", 2, "unknown key 'force'");
    expect_error(ok + "[0.01, 1]\n", "t.jsonl", 2, "expected a JSON object");
}

// A simulation's "targets" (what the grip controller asked of each digit) are read beside the
// forces and checked as they are: a finger named, newtons finite and >= 0.
TEST(TraceParsing, TargetsAreReadAndCheckedLikeForces) {
    ForceTrace t = parse_trace(
        "{\"t\": 0, \"forces\": {\"index\": 1}, \"targets\": {\"thumb\": 4, \"index\": 1.4}}\n"
        "{\"t\": 0.01, \"forces\": {\"index\": 1}}\n",
        "t.jsonl", kJoints);
    ASSERT_EQ(t.records.size(), 2u);
    ASSERT_TRUE(t.records[0].targets_n.has_value());
    EXPECT_EQ((*t.records[0].targets_n)[0], 4.0);
    EXPECT_EQ((*t.records[0].targets_n)[1], 1.4);
    EXPECT_EQ((*t.records[0].targets_n)[2], 0.0);
    EXPECT_EQ(t.records[0].forces_n[0], 0.0) << "a target is not a force";
    EXPECT_FALSE(t.records[1].targets_n.has_value());
    const std::string ok = "{\"t\": 0, \"forces\": {\"index\": 1}}\n";
    expect_error(ok + "{\"t\": 0.01, \"targets\": {\"index\": -1}}\n", "t.jsonl", 2, "negative");
    expect_error(ok + "{\"t\": 0.01, \"targets\": {\"palm\": 1}}\n", "t.jsonl", 2,
                 "unknown finger 'palm'");
    expect_error(ok + "{\"t\": 0.01, \"targets\": [1, 2]}\n", "t.jsonl", 2,
                 "\"targets\" must be an object");
    expect_error(ok + "{\"t\": 0.01, \"targets\": {\"index\": \"1\"}}\n", "t.jsonl", 2,
                 "must be a number");
}

TEST(TraceParsing, ReadTraceNamesAMissingFile) {
    try {
        read_trace("/nonexistent/trace.csv", kJoints);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "/nonexistent/trace.csv");
    }
}

TEST(TraceSampling, FramesAtFpsForcesLinearPosesSlerpedAndHeld) {
    const std::string j = "index-finger-phalanx-distal";
    const Quat rest = Quat::from_axis_angle(Vec3(0, 1, 0), 0.2f);
    const Quat bent = Quat::from_axis_angle(Vec3(1, 0, 0), -0.8f);
    ForceTrace t;
    t.path = "p.jsonl";
    for (int i = 0; i < 5; ++i) {
        TraceRecord r;
        r.time_s = 0.5 + 0.1 * i;
        r.forces_n[1] = 10.0 * i;
        if (i == 2) r.pose = Pose{{j, bent}};
        t.records.push_back(r);
    }
    EXPECT_EQ(trace_frame_count(t, 20), 9);  // 0.5 .. 0.9 s at 20 fps
    auto frames = sample_trace(t, filter_forces(t, false), 20, Pose{{j, rest}});
    ASSERT_EQ(frames.size(), 9u);
    EXPECT_EQ(frames[0].number, 1);
    EXPECT_DOUBLE_EQ(frames[3].time_s, 0.65);
    EXPECT_NEAR(frames[3].forces_n[1], 15.0, 1e-9);
    EXPECT_NEAR(frames[3].raw_n[1], 15.0, 1e-9);
    // Before record 2 names the joint it is at rest; between 1 and 2, half way; after, held.
    auto near = [](Quat a, Quat b) { return std::abs(std::abs(dot(a, b)) - 1) < 1e-6f; };
    EXPECT_TRUE(near(frames[0].pose.at(j), rest));
    EXPECT_TRUE(near(frames[3].pose.at(j), slerp(rest, bent, 0.5f)));
    EXPECT_TRUE(near(frames[4].pose.at(j), bent));
    EXPECT_TRUE(near(frames[8].pose.at(j), bent));
    EXPECT_TRUE(same_pose(frames[6].pose, frames[8].pose));
    EXPECT_FALSE(same_pose(frames[0].pose, frames[8].pose));
    EXPECT_EQ(trace_joint_names(t), std::vector<std::string>{j});
}
