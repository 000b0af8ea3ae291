// The held object of a simulated trace (scenes/held_object.h, docs/traces.md): the header
// record and object_pose parse and are validated naming the line; poses are interpolated
// between records; the tessellated shapes are closed, wound outward, of the right surface
// area, and placed at their pose.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scenes/force_trace.h"
#include "scenes/held_object.h"
#include "scenes/trace_sampling.h"
#include "scenes/viscosity_filter.h"

using namespace blanch;

namespace {

const char* kPose =
    R"("object_pose": {"position_m": [0.01, -0.1, 0.02], "rotation": [0, 0, 0, 1]})";

std::string record(double t, const std::string& extra = "") {
    return "{\"t\": " + std::to_string(t) + ", \"forces\": {\"index\": 1}" +
           (extra.empty() ? "" : ", " + extra) + "}\n";
}

}  // namespace

TEST(TraceObject, HeaderAndPosesParse) {
    std::string text =
        "\n{\"object\": {\"shape\": \"cylinder\", \"radius_mm\": 15, \"height_mm\": 100}}\n" +
        record(0, kPose) + record(0.1);
    ForceTrace t = parse_trace(text, "grip.jsonl", {});
    ASSERT_TRUE(t.object.has_value());
    EXPECT_EQ(t.object->type, ObjectShape::Type::Cylinder);
    EXPECT_EQ(t.object->radius_mm, 15.0f);
    EXPECT_EQ(t.object->height_mm, 100.0f);
    ASSERT_EQ(t.records.size(), 2u);
    EXPECT_EQ(t.records[0].line, 3);
    ASSERT_TRUE(t.records[0].object_pose.has_value());
    EXPECT_FLOAT_EQ(t.records[0].object_pose->position_m.y, -0.1f);
    EXPECT_FALSE(t.records[1].object_pose.has_value());
    // Without a header: no object, as before.
    EXPECT_FALSE(parse_trace(record(0) + record(0.1), "plain.jsonl", {}).object.has_value());
    ForceTrace box =
        parse_trace("{\"object\": {\"shape\": \"box\", \"size_mm\": [40, 30, 60]}}\n" + record(0),
                    "b.jsonl", {});
    EXPECT_EQ(box.object->size_mm.z, 60.0f);
    ForceTrace sphere = parse_trace(
        "{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 20}}\n" + record(0), "s.jsonl", {});
    EXPECT_EQ(sphere.object->type, ObjectShape::Type::Sphere);
}

TEST(TraceObject, BadHeadersAndPosesNameTheLine) {
    const std::string header = "{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 20}}\n";
    const std::pair<std::string, std::string> cases[] = {
        {record(0) + header, "grip.jsonl:2: the \"object\" header record must be the first line"},
        {"{\"object\": {\"shape\": \"cone\", \"radius_mm\": 20}}\n",
         "grip.jsonl:1: unknown object shape 'cone'"},
        {"{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 0}}\n",
         "grip.jsonl:1: object radius_mm must be in (0, 1000] mm"},
        {"{\"object\": {\"shape\": \"box\", \"size_mm\": [1, 2]}}\n",
         "grip.jsonl:1: a box object needs \"size_mm\""},
        {"{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 5, \"colour\": 1}}\n",
         "grip.jsonl:1: unknown key 'colour'"},
        {"{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 5}, \"t\": 0}\n",
         "grip.jsonl:1: unknown key 'object'"},
        {header +
             record(0, R"("object_pose": {"position_m": [0, 0, 0], "rotation": [0, 0, 0, 0]})"),
         "grip.jsonl:2: rotation of the object is the zero quaternion"},
        {header +
             record(0, R"("object_pose": {"position_m": [0, 0, 1e9], "rotation": [0, 0, 0, 1]})"),
         "grip.jsonl:2: object position 1e+09 m is beyond"},
        {header + record(0, R"("object_pose": {"position_m": [0, 0], "rotation": [0, 0, 0, 1]})"),
         "grip.jsonl:2: \"object_pose\" must be"},
        {header +
             record(
                 0,
                 R"("object_pose": {"position_m": [0, 0, 0], "rotation": [0, 0, 0, 1], "scale": 2})"),
         "grip.jsonl:2: unknown key 'scale' in \"object_pose\""},
    };
    for (const auto& [text, want] : cases) {
        try {
            parse_trace(text, "grip.jsonl", {});
            ADD_FAILURE() << "accepted: " << text;
        } catch (const InputError& e) {
            EXPECT_NE(e.message().find(want), std::string::npos)
                << "got: " << e.message() << "\nwant: " << want;
        }
    }
}

TEST(TraceObject, PoseIsInterpolatedAndHeldBetweenRecords) {
    std::string text =
        "{\"object\": {\"shape\": \"sphere\", \"radius_mm\": 20}}\n" + record(0) +
        record(0.1, R"("object_pose": {"position_m": [0, 0, 0], "rotation": [0, 0, 0, 1]})") +
        record(
            0.2,
            R"("object_pose": {"position_m": [0.02, 0, 0], "rotation": [0, 0, 0.7071068, 0.7071068]})") +
        record(0.3);
    ForceTrace t = parse_trace(text, "o.jsonl", {});
    std::vector<TraceFrame> f = sample_trace(t, filter_forces(t), 20, {});  // 0, 0.05, ... 0.3
    ASSERT_EQ(f.size(), 7u);
    for (const TraceFrame& x : f) ASSERT_TRUE(x.object_pose.has_value()) << x.number;
    EXPECT_EQ(f[0].object_pose->position_m.x, 0.0f);  // before the first pose: the first pose
    EXPECT_NEAR(f[3].object_pose->position_m.x, 0.01, 1e-6);  // t = 0.15: halfway
    // Halfway through a 90 degree turn about z: 45 degrees.
    Vec3 x = f[3].object_pose->rotation.rotate(Vec3(1, 0, 0));
    EXPECT_NEAR(std::atan2(x.y, x.x), 3.14159265 / 4, 1e-4);
    EXPECT_NEAR(f[6].object_pose->position_m.x, 0.02, 1e-6);  // held after the last
}

TEST(HeldObjectMesh, ClosedOutwardOfTheRightAreaAtThePose) {
    const float kPi_ = 3.14159265f;
    struct Case {
        ObjectShape shape;
        double area_m2, tolerance;
    } cases[] = {
        {{ObjectShape::Type::Box, Vec3(40, 30, 60), 0, 0},
         2 * (0.04 * 0.03 + 0.03 * 0.06 + 0.04 * 0.06),
         1e-5},
        {{ObjectShape::Type::Cylinder, {}, 15, 100},
         2 * kPi_ * 0.015 * 0.1 + 2 * kPi_ * 0.015 * 0.015,
         0.01},
        {{ObjectShape::Type::Sphere, {}, 20, 0}, 4 * kPi_ * 0.02 * 0.02, 0.01},
    };
    const ObjectPose pose{Vec3(0.1f, -0.2f, 0.05f), Quat::from_axis_angle(Vec3(1, 2, 3), 0.7f)};
    for (const Case& c : cases) {
        TriangleMesh m = object_mesh({c.shape, pose}, 7);
        ASSERT_EQ(m.material_ids.size(), m.triangle_count());
        for (int id : m.material_ids) ASSERT_EQ(id, 7);
        double area = 0;
        Vec3 centroid(0);
        for (Vec3 p : m.positions) centroid += p / float(m.positions.size());
        for (size_t t = 0; t < m.triangle_count(); ++t) {
            Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                 cc = m.positions[m.indices[3 * t + 2]];
            Vec3 n = cross(b - a, cc - a);
            area += 0.5 * length(n);
            // Outward: the winding normal points away from the object's centre (its pose).
            EXPECT_GT(dot(n, (a + b + cc) / 3.0f - pose.position_m), 0)
                << shape_name(c.shape.type) << " " << t;
        }
        EXPECT_NEAR(area, c.area_m2, c.tolerance * c.area_m2) << shape_name(c.shape.type);
        EXPECT_NEAR(length(centroid - pose.position_m), 0, 2e-3) << shape_name(c.shape.type);
        for (size_t v = 0; v < m.normals.size(); ++v) EXPECT_NEAR(length(m.normals[v]), 1, 1e-5);
    }
}
