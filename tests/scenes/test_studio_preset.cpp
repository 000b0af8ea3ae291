// The studio light preset (scenes/studio_preset.h): the job key, the lights' irradiance at the
// target against an independent integration of each light's own sampling, and the backdrop as
// a closed, inward-facing sweep just under the subject.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/hash.h"
#include "core/sampling.h"
#include "geometry/embree_scene.h"
#include "scenes/job.h"
#include "scenes/studio_preset.h"

using namespace blanch;

namespace {

CameraParams test_camera() {
    CameraParams c;
    c.from = Vec3(0.05f, 0.12f, 0.4f);
    c.at = Vec3(0, 0, 0);
    c.up = Vec3(0, 1, 0);
    return c;
}

// A subject: points on a sphere of radius 0.08 m about (0, 0.01, 0).
std::vector<Vec3> sphere_points() {
    std::vector<Vec3> p;
    for (int i = 0; i < 400; ++i) {
        Vec3 d = sample_uniform_sphere(Vec2(float(i % 20 + 0.5f) / 20, float(i / 20 + 0.5f) / 20));
        p.push_back(Vec3(0, 0.01f, 0) + d * 0.08f);
    }
    return p;
}

}  // namespace

TEST(StudioPreset, JobKeySelectsThePresetAndRejectsOthers) {
    Job j = parse_job(R"({"scene": "a.glb", "lights": "studio"})", "j.json", "");
    EXPECT_TRUE(j.studio_lights);
    EXPECT_TRUE(j.lights.empty());
    EXPECT_TRUE(j.has_lights_key);  // not the glTF file's lights either
    try {
        parse_job(R"({"scene": "a.glb",
  "lights": "disco"})",
                  "j.json", "");
        FAIL() << "an unknown preset must be an error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 2);
        EXPECT_NE(std::string(e.what()).find("studio"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_job(R"({"scene": "a.glb", "lights": 3})", "j.json", ""), InputError);
}

TEST(StudioPreset, UseStudioLightsKeepsOnlyTheEnvironment) {
    Job j = parse_job(R"({"scene": "a.glb", "environment": {"radiance": [0.2, 0.2, 0.2]},
        "lights": [{"type": "rect"}, {"type": "sphere"}]})",
                      "j.json", "");
    ASSERT_EQ(j.lights.size(), 3u);
    use_studio_lights(j);
    ASSERT_EQ(j.lights.size(), 1u);
    EXPECT_TRUE(j.lights[0]->is_infinite());
    EXPECT_TRUE(j.studio_lights);
}

// Each light's irradiance at the target on a surface facing it, integrated from the light's
// own samples (E = mean of L cos θ / pdf), is what the preset promises, within 1 %.
// Catches: the radiance set from the small-source L A / d² (2-18 % off at these sizes), a light
// facing away, lights swapped.
TEST(StudioPreset, LightsGiveTheirIrradianceAtTheTarget) {
    StudioRig rig = studio_rig(test_camera(), sphere_points(), 0);
    ASSERT_EQ(rig.lights.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
        const Light& l = *rig.lights[i];
        // The direction to the light: the mean of its sampled directions.
        Vec3 axis(0);
        Pcg32 rng(hash_ints(5, int(i)));
        for (int k = 0; k < 256; ++k)
            if (auto s = l.sample(Vec3(0), Vec2(rng.next_float(), rng.next_float()))) axis += s->wi;
        axis = normalize(axis);
        double e = 0;
        const int n = 1 << 16;
        for (int k = 0; k < n; ++k) {
            Vec2 u((float(k % 256) + rng.next_float()) / 256,
                   (float(k / 256) + rng.next_float()) / 256);
            if (auto s = l.sample(Vec3(0), u))
                if (s->pdf > 0) e += s->radiance.x * std::max(0.0f, dot(s->wi, axis)) / s->pdf;
        }
        e /= n;
        EXPECT_NEAR(e / kStudioIrradiance[i], 1.0, 0.01) << "light " << i;
    }
}

// The backdrop: its floor just under the subject's lowest point, every face turned toward the
// subject, and closed around it: rays from the target in every direction up to 55° above the
// horizon hit it, from the front as from behind (so an orbiting camera always sees it).
// Catches: a floor through the subject or far under it, an inverted winding (a black backdrop
// under one-sided shading), a sweep that covers only the camera's side.
TEST(StudioPreset, BackdropIsAClosedSweepJustUnderTheSubject) {
    const std::vector<Vec3> subject = sphere_points();
    StudioRig rig = studio_rig(test_camera(), subject, 7);
    const TriangleMesh& m = rig.backdrop;
    ASSERT_GT(m.triangle_count(), 1000u);
    for (int id : m.material_ids) ASSERT_EQ(id, 7);
    float lowest = 1e9f, floor_y = 1e9f;
    for (const Vec3& p : subject) lowest = std::min(lowest, p.y);
    for (const Vec3& p : m.positions) floor_y = std::min(floor_y, p.y);
    EXPECT_LT(floor_y, lowest);
    EXPECT_GT(floor_y, lowest - 0.005f);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
             c = m.positions[m.indices[3 * t + 2]];
        Vec3 n = cross(b - a, c - a);
        if (!(length(n) > 0)) continue;
        Vec3 to_subject = Vec3(0, 0.01f, 0) - (a + b + c) / 3.0f;
        ASSERT_GT(dot(n, to_subject), 0) << "triangle " << t << " faces away";
        // The shading normals agree with the winding.
        ASSERT_GT(dot(m.normals[m.indices[3 * t]], n), 0) << "triangle " << t;
    }
    EmbreeScene scene{TriangleMesh(m)};
    Pcg32 rng(11);
    int tested = 0;
    for (int k = 0; k < 4000; ++k) {
        Vec3 d = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
        if (d.y > std::sin(55.0f * kPi / 180)) continue;
        ++tested;
        SurfaceHit hit;
        ASSERT_TRUE(scene.intersect(Ray{Vec3(0, 0.01f, 0), d}, &hit))
            << "direction " << d.x << " " << d.y << " " << d.z << " escapes";
    }
    EXPECT_GT(tested, 3000);
}
