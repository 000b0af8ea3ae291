// A ray Embree would reject (NaN or huge origin or direction, NaN tmin or tmax) never reaches
// it: Embree's ray.valid() assertion would abort the process. The query answers without
// tracing (a miss; a shadow ray is dropped as occluded) and the ray is counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/embree_scene.h"

using namespace blanch;

namespace {

// A 2 x 2 square in the plane z = 0, facing +z.
TriangleMesh square() {
    TriangleMesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.normals.assign(4, Vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3};
    m.material_ids = {0, 0};
    return m;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Rays aimed at the square (from z = 1, straight down) but each spoilt in one field.
std::vector<Ray> spoilt_rays() {
    const Ray good{Vec3(0.2f, 0.1f, 1), Vec3(0, 0, -1)};
    std::vector<Ray> rays;
    for (float bad : {kNaN, kInf, -kInf, 1e19f}) {
        for (int field = 0; field < 6; ++field) {
            Ray r = good;
            (field < 3 ? &r.o.x : &r.d.x)[field % 3] = bad;
            rays.push_back(r);
        }
    }
    Ray r = good;
    r.tmin = kNaN;
    rays.push_back(r);
    r = good;
    r.tmax = kNaN;
    rays.push_back(r);
    return rays;
}

}  // namespace

TEST(EmbreeScene, GoodRaysHitTheSquare) {
    EmbreeScene scene(square());
    SurfaceHit hit;
    const Ray down{Vec3(0.2f, 0.1f, 1), Vec3(0, 0, -1)};
    ASSERT_TRUE(scene.intersect(down, &hit));
    EXPECT_NEAR(hit.t, 1.0f, 1e-6f);
    EXPECT_TRUE(scene.occluded(down));
    EXPECT_FALSE(scene.intersect(Ray{Vec3(0.2f, 0.1f, 1), Vec3(0, 0, 1)}, &hit));
    EXPECT_EQ(scene.refused_rays(), 0u);
}

TEST(EmbreeScene, NonFiniteRaysAreRefusedAndCountedNotTraced) {
    EmbreeScene scene(square());
    const std::vector<Ray> rays = spoilt_rays();
    uint64_t n = 0;
    for (const Ray& r : rays) {
        SurfaceHit hit;
        EXPECT_FALSE(scene.intersect(r, &hit));
        EXPECT_EQ(scene.refused_rays(), ++n);
        EXPECT_TRUE(scene.occluded(r));  // dropped: no light along it
        EXPECT_EQ(scene.refused_rays(), ++n);
    }
}

// In a packet only the spoilt lanes are refused; the good ones are traced as usual.
TEST(EmbreeScene, PacketRefusesOnlyItsSpoiltLanes) {
    EmbreeScene scene(square());
    const std::vector<Ray> spoilt = spoilt_rays();
    const Ray good{Vec3(0.2f, 0.1f, 1), Vec3(0, 0, -1)};
    Ray rays[16];
    for (int k = 0; k < 16; ++k) rays[k] = k % 2 ? spoilt[size_t(k) % spoilt.size()] : good;
    SurfaceHit hits[16];
    bool found[16];
    scene.intersect16(rays, 15, hits, found);
    for (int k = 0; k < 15; ++k) {
        EXPECT_EQ(found[k], k % 2 == 0) << k;
        if (found[k]) {
            EXPECT_NEAR(hits[k].t, 1.0f, 1e-6f) << k;
        }
    }
    EXPECT_EQ(scene.refused_rays(), 7u);
}
