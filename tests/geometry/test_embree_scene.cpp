// A ray Embree would reject (NaN or huge origin or direction, NaN tmin or tmax) never reaches
// it: Embree's ray.valid() assertion would abort the process. The query answers without
// tracing (a miss; a shadow ray is dropped as occluded) and the ray is counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "geometry/embree_scene.h"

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

// ---- the equivalent slab thickness (the walk's thin-part calibration reads it) --------------

namespace {

// A closed, outward-wound box.
TriangleMesh box(Vec3 lo, Vec3 hi) {
    TriangleMesh m;
    auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
        uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {a, b, c, d});
        Vec3 n = normalize(cross(b - a, c - a));
        m.normals.insert(m.normals.end(), {n, n, n, n});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    Vec3 l = lo, h = hi;
    quad({l.x, l.y, h.z}, {h.x, l.y, h.z}, {h.x, h.y, h.z}, {l.x, h.y, h.z});  // +z
    quad({l.x, l.y, l.z}, {l.x, h.y, l.z}, {h.x, h.y, l.z}, {h.x, l.y, l.z});  // -z
    quad({l.x, l.y, l.z}, {h.x, l.y, l.z}, {h.x, l.y, h.z}, {l.x, l.y, h.z});  // -y
    quad({l.x, h.y, l.z}, {l.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, l.z});  // +y
    quad({l.x, l.y, l.z}, {l.x, l.y, h.z}, {l.x, h.y, h.z}, {l.x, h.y, l.z});  // -x
    quad({h.x, l.y, l.z}, {h.x, h.y, l.z}, {h.x, h.y, h.z}, {h.x, l.y, h.z});  // +x
    m.material_ids.assign(m.indices.size() / 3, 0);
    return m;
}

// A closed cylinder of radius r along z, from 0 to length, outward-wound.
TriangleMesh cylinder(float r, float length, int around, int along) {
    TriangleMesh m;
    for (int j = 0; j <= along; ++j)
        for (int i = 0; i < around; ++i) {
            float phi = 2 * 3.14159265f * float(i) / float(around);
            m.positions.push_back({r * std::cos(phi), r * std::sin(phi), length * j / along});
            m.normals.push_back({std::cos(phi), std::sin(phi), 0});
        }
    auto at = [&](int i, int j) { return uint32_t(j * around + (i % around)); };
    for (int j = 0; j < along; ++j)
        for (int i = 0; i < around; ++i)
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                               at(i + 1, j + 1), at(i, j + 1)});
    for (int cap = 0; cap < 2; ++cap) {  // fans about a centre vertex
        uint32_t c = uint32_t(m.positions.size());
        m.positions.push_back({0, 0, cap ? length : 0.0f});
        m.normals.push_back({0, 0, cap ? 1.0f : -1.0f});
        int j = cap ? along : 0;
        for (int i = 0; i < around; ++i) {
            if (cap)
                m.indices.insert(m.indices.end(), {c, at(i, j), at(i + 1, j)});
            else
                m.indices.insert(m.indices.end(), {c, at(i + 1, j), at(i, j)});
        }
    }
    m.material_ids.assign(m.indices.size() / 3, 0);
    return m;
}

}  // namespace

// On a wide flat slab every face of the top and bottom reads the thickness itself: the
// estimate, the mean of ℓμ over the stratified μ (half of E_cos[ℓ] = ∫ ℓ 2μ dμ), is exact on a
// slab, where ℓ = d/μ makes every term d.
TEST(EmbreeScene, SlabThicknessOfAFlatSlabIsItsThickness) {
    const float d = 0.02f;
    EmbreeScene s(box({-0.5f, -0.5f, 0}, {0.5f, 0.5f, d}));
    EXPECT_EQ(s.slab_thickness(0, s.winding_normal(0)), 0.0f);  // not asked for yet
    s.compute_slab_thickness();
    for (uint32_t t = 0; t < 4; ++t) {
        Vec3 out = s.winding_normal(t);
        EXPECT_NEAR(s.slab_thickness(t, out), d, 1e-4f * d) << "triangle " << t;
        EXPECT_NEAR(s.thickness(t, out), d, 1e-4f * d) << "triangle " << t;
        EXPECT_EQ(s.slab_thickness(t, -out), 0.0f);  // nothing outside
    }
}

// On a long cylinder it is the radius, not the diameter the normal ray measures: by Cauchy's
// formula the mean chord under diffuse incidence is 4V/S = 2r, a slab's 2d for d = r. That is
// what makes the walk's furnace on a finger right (docs/rendering.md, "Thin parts"); the
// straight-through depth would halve the correction.
TEST(EmbreeScene, SlabThicknessOfALongCylinderIsItsRadius) {
    const float r = 0.008f, length = 0.3f;
    const int around = 64, along = 60;
    EmbreeScene s(cylinder(r, length, around, along));
    s.compute_slab_thickness();
    double sum = 0, depth = 0;
    int n = 0;
    for (int j = along / 3; j < 2 * along / 3; ++j)
        for (int i = 0; i < 2 * around; ++i) {
            uint32_t t = uint32_t(j * 2 * around + i);
            Vec3 out = s.winding_normal(t);
            sum += s.slab_thickness(t, out);
            depth += s.thickness(t, out);
            ++n;
        }
    EXPECT_NEAR(sum / n, r, 0.05 * r);
    EXPECT_NEAR(depth / n, 2 * r, 0.02 * r);
}
