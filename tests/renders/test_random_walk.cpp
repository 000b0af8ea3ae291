// Random-walk subsurface transport (renders/random_walk.h) and the albedo inversion
// (bsdf/albedo_inversion.h), checked on boxes against exact half-space transport theory:
// Chandrasekhar's H-function gives the albedo of an index-matched semi-infinite isotropic
// medium for any single-scattering albedo, under collimated or diffuse light.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bsdf/albedo_inversion.h"
#include "bsdf/coated_diffuse.h"
#include "bsdf/subsurface_lobes.h"
#include "core/frame.h"
#include "core/sampling.h"
#include "core/standard_error.h"
#include "renders/random_walk.h"
#include "support/analog_slab.h"
#include "support/half_space_albedo.h"

using namespace blanch;
using blanch::testing::analog_slab;
using blanch::testing::half_space_albedo;
using blanch::testing::HalfSpaceAlbedo;
using blanch::testing::SlabReference;

namespace {

const Rgb kSkinMfpMm(1.0f, 0.35f, 0.2f);

// Axis-aligned box, 12 triangles wound counter-clockwise seen from outside (outward ng), or
// the reverse when `flip`. Flat per-face normals, so ns = ±ng.
TriangleMesh make_box(Vec3 lo, Vec3 hi, bool flip = false) {
    TriangleMesh m;
    auto corner = [&](int i) {
        return Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    };
    // Each face as four corners in counter-clockwise order seen from outside.
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        Vec3 a = corner(f[0]), b = corner(f[1]), c = corner(f[2]);
        Vec3 n = normalize(cross(b - a, c - a));
        if (flip) n = -n;
        uint32_t base = uint32_t(m.positions.size());
        for (int k = 0; k < 4; ++k) {
            m.positions.push_back(corner(f[k]));
            m.normals.push_back(n);
            m.uvs.push_back(Vec2(0, 0));
        }
        const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; ++k) m.indices.push_back(base + (flip ? tri[5 - k] : tri[k]));
        m.material_ids.push_back(0);
        m.material_ids.push_back(0);
    }
    return m;
}

// Inward direction below a face with outward normal n: cosine-weighted (diffuse light through
// an index-matched boundary) or, with mu_lo..mu_hi, cosine-weighted restricted to that band
// of |cos θ| (density ∝ μ on the band).
Vec3 cosine_inward(Vec3 n, Pcg32& rng, float mu_lo = 0.0f, float mu_hi = 1.0f) {
    float u = rng.next_float(), phi = 2 * kPi * rng.next_float();
    float mu = std::sqrt(mu_lo * mu_lo + u * (mu_hi * mu_hi - mu_lo * mu_lo));
    float st = std::sqrt(std::max(0.0f, 1 - mu * mu));
    return Frame::from_normal(-n).to_world(Vec3(st * std::cos(phi), st * std::sin(phi), mu));
}

// The walk's entry at p on a face with outward normal n, on the triangle under p (what the
// integrator passes: the hit's triangle).
WalkEntry entry_at(const EmbreeScene& scene, Vec3 p, Vec3 n, Vec3 dir) {
    SurfaceHit hit;
    uint32_t prim = WalkEntry::kNoPrim;
    if (scene.intersect(Ray{p + n * 1e-4f, -n}, &hit)) prim = hit.prim;
    return WalkEntry{p, n, dir, prim};
}

struct Tally {
    Rgb reflected{0.0f}, reflected2{0.0f}, transmitted{0.0f}, transmitted2{0.0f};
    WalkStats stats;
    int n = 0;
    Rgb mean_reflected() const { return reflected / float(n); }
    /// Standard error of mean_reflected, per channel.
    Rgb reflected_sd() const { return standard_error(reflected, reflected2, float(n)); }
    Rgb mean_transmitted() const { return transmitted / float(n); }
    Rgb transmitted_sd() const { return standard_error(transmitted, transmitted2, float(n)); }
};

// n walks entering at `entry` on the face with outward normal `n_face`; `dir` draws the
// inward direction. Each walk gets its own generator, as the integrator seeds one per sample.
template <typename DirFn>
Tally run_walks(const EmbreeScene& scene, Vec3 entry, Vec3 n_face, const SubsurfaceCoefficients& c,
                int n, uint64_t seed, DirFn dir, int max_bounces = 256, bool know_prim = true) {
    Tally tally;
    tally.n = n;
    for (int i = 0; i < n; ++i) {
        Pcg32 rng(hash_ints(seed, i));
        Vec3 d = dir(rng);
        WalkEntry e = entry_at(scene, entry, n_face, d);
        if (!know_prim) e.prim = WalkEntry::kNoPrim;
        auto r = random_walk(scene, e, c.sigma_s, c.sigma_t, rng, max_bounces, &tally.stats);
        if (!r) continue;
        if (dot(r->ng, n_face) > 0.5f) {
            tally.reflected += r->weight;
            tally.reflected2 += r->weight * r->weight;
        } else if (dot(r->ng, n_face) < -0.5f) {
            tally.transmitted += r->weight;
            tally.transmitted2 += r->weight * r->weight;
        }
    }
    return tally;
}

// The "semi-infinite" slab: 2 m × 2 m × 1 m, thousands of mean free paths in every direction.
const Vec3 kTop(0, 0, 0.5f), kUp(0, 0, 1);
const EmbreeScene& thick_slab() {
    static const EmbreeScene scene(make_box(Vec3(-1, -1, -0.5f), Vec3(1, 1, 0.5f)));
    return scene;
}

Tally diffuse_albedo(const SubsurfaceCoefficients& c, int n, uint64_t seed) {
    return run_walks(thick_slab(), kTop, kUp, c, n, seed,
                     [](Pcg32& rng) { return cosine_inward(kUp, rng); });
}

const float kAlbedos[] = {0.1f, 0.3f, 0.5f, 0.7f, 0.9f};
constexpr int kAlbedoWalks = 200000;

}  // namespace

// ---- albedo inversion ------------------------------------------------------------------------

TEST(AlbedoInversion, CoefficientsArePhysicalAndScaleWithMfp) {
    for (auto inv : {AlbedoInversion::DEon, AlbedoInversion::Chiang2016}) {
        for (float A = 0.0f; A <= 1.0001f; A += 0.05f) {
            SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(A), kSkinMfpMm, inv);
            SubsurfaceCoefficients c2 = coefficients_from_albedo(Rgb(A), kSkinMfpMm * 2.0f, inv);
            for (int i = 0; i < 3; ++i) {
                EXPECT_GT(c.sigma_t[i], 0);
                EXPECT_GE(c.sigma_s[i], 0);
                EXPECT_LE(c.sigma_s[i], c.sigma_t[i]);
                if (A > 0.01f) {
                    EXPECT_GT(c.sigma_s[i], 0);
                }
                EXPECT_NEAR(c2.sigma_t[i] * 2, c.sigma_t[i], 1e-4f * c.sigma_t[i]);  // σt ∝ 1/mfp
                EXPECT_NEAR(c2.sigma_s[i] * 2, c.sigma_s[i], 1e-4f * c.sigma_t[i]);
            }
        }
    }
    // Millimetres to metres: d'Eon's σt is exactly 1/mfp.
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.5f), kSkinMfpMm);
    EXPECT_NEAR(c.sigma_t.x, 1000.0f, 0.01f);
    EXPECT_NEAR(c.sigma_t.y, 1000.0f / 0.35f, 0.1f);
    EXPECT_NEAR(c.sigma_t.z, 5000.0f, 0.1f);
    // Monotone: a brighter albedo always means less absorption.
    float prev = -1;
    for (float A = 0.0f; A <= 1.0001f; A += 0.01f) {
        float a = single_scattering_albedo_deon(A);
        EXPECT_GE(a, prev);
        prev = a;
    }
    EXPECT_NEAR(single_scattering_albedo_deon(0.0f), 0.0f, 1e-5f);
    EXPECT_NEAR(single_scattering_albedo_deon(1.0f), 1.0f, 1e-5f);
    // Out-of-range and NaN texture values stay physical.
    for (float bad : {-0.5f, 1.5f, std::nanf("")}) {
        SubsurfaceCoefficients b = coefficients_from_albedo(Rgb(bad), kSkinMfpMm);
        EXPECT_TRUE(is_finite(b.sigma_s) && is_finite(b.sigma_t));
        EXPECT_LE(b.sigma_s.x, b.sigma_t.x);
        EXPECT_GE(b.sigma_s.x, 0);
    }
}

// Which illumination were the fits made for? The exact half-space albedo of the inverted α
// answers it: under diffuse light d'Eon's inversion returns A to 0.2 %, under normal incidence
// it misses by up to 20 %. Chiang's agrees with d'Eon's α within 0.002 for A ≤ 0.8 and is
// 3 % low at A = 0.9: the reason d'Eon's is the default.
TEST(AlbedoInversion, FittedForDiffuseIlluminationOfAHalfSpace) {
    for (float A : {0.05f, 0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 0.95f}) {
        HalfSpaceAlbedo deon = half_space_albedo(single_scattering_albedo_deon(A));
        HalfSpaceAlbedo chiang = half_space_albedo(single_scattering_albedo_chiang(A));
        EXPECT_NEAR(deon.diffuse, A, 0.0025) << "A = " << A;
        if (A >= 0.3f && A <= 0.9f) {
            EXPECT_LT(deon.normal, 0.975 * A) << "A = " << A;
        }
        if (A <= 0.8f) {
            EXPECT_NEAR(single_scattering_albedo_chiang(A), single_scattering_albedo_deon(A),
                        0.002f);
            EXPECT_NEAR(chiang.diffuse, A, 0.0055) << "A = " << A;
        }
    }
    EXPECT_LT(half_space_albedo(single_scattering_albedo_chiang(0.9f)).diffuse, 0.9 * 0.975);
}

// ---- the walk ------------------------------------------------------------------------------

// σa = 0 in a closed 4 mm cube: every walk must leave, and the mean weight per channel is 1
// although each flight's distance is sampled from one of three different σt (spectral MIS).
TEST(RandomWalk, ZeroAbsorptionConservesEnergy) {
    EmbreeScene cube(make_box(Vec3(-2e-3f), Vec3(2e-3f)));
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(1.0f), kSkinMfpMm);
    c.sigma_s = c.sigma_t;
    const int n = 40000;
    Rgb sum(0.0f), sum2(0.0f);
    WalkStats stats;
    for (int i = 0; i < n; ++i) {
        Pcg32 rng(hash_ints(7, i));
        Vec3 d = cosine_inward(kUp, rng);
        auto r = random_walk(cube, entry_at(cube, Vec3(0, 0, 2e-3f), kUp, d), c.sigma_s, c.sigma_t,
                             rng, 10000, &stats);
        if (!r) continue;
        sum += r->weight;
        sum2 += r->weight * r->weight;
    }
    EXPECT_GT(double(stats.exited), 0.995 * n);
    EXPECT_EQ(stats.leaked, 0u);
    EXPECT_EQ(stats.absorbed, 0u);
    for (int i = 0; i < 3; ++i) {
        double mean = sum[i] / n, sd = std::sqrt(std::max(0.0, sum2[i] / n - mean * mean) / n);
        EXPECT_NEAR(mean, 1.0, std::max(4 * sd, 0.003)) << "channel " << i;
    }
}

// Diffuse light (cosine-weighted inward directions at a point; by translation invariance the
// same as uniform light over the face) on the semi-infinite slab, with walks capped at 256
// bounces (run_walks' default here; the renderer's is 1024, WalkSettings): the reflected
// fraction is the target albedo A within 3 % per channel.
// The cap is what keeps A = 0.9 about 1.7 % low (see ThickSlabMatchesExactHalfSpace).
TEST(RandomWalk, ThickSlabReflectsTargetAlbedo) {
    std::printf("  A     measured R,G,B (d'Eon, 256 bounces)  exact  capped walks\n");
    for (float A : kAlbedos) {
        SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(A), kSkinMfpMm);
        Tally t = diffuse_albedo(c, kAlbedoWalks, uint64_t(A * 1000));
        Rgb R = t.mean_reflected();
        double exact = half_space_albedo(single_scattering_albedo_deon(A)).diffuse;
        std::printf("  %.1f   %.4f %.4f %.4f   %.4f   %.1f %%\n", A, R.x, R.y, R.z, exact,
                    100.0 * t.stats.max_bounces / t.n);
        EXPECT_EQ(t.stats.leaked, 0u);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(R[i], A, 0.03f * A) << "A = " << A << " channel " << i;
    }
}

// The same with Chiang et al.'s inversion: within 3 % up to A = 0.7, but at 0.9 the fit's own
// 3.3 % shortfall plus the bounce cap put it well outside.
TEST(RandomWalk, ThickSlabChiangInversion) {
    std::printf("  A     measured R,G,B (Chiang, 256 bounces) exact\n");
    for (float A : kAlbedos) {
        SubsurfaceCoefficients c =
            coefficients_from_albedo(Rgb(A), kSkinMfpMm, AlbedoInversion::Chiang2016);
        Tally t = diffuse_albedo(c, kAlbedoWalks / 2, 99 + uint64_t(A * 1000));
        Rgb R = t.mean_reflected();
        double exact = half_space_albedo(single_scattering_albedo_chiang(A)).diffuse;
        std::printf("  %.1f   %.4f %.4f %.4f   %.4f\n", A, R.x, R.y, R.z, exact);
        for (int i = 0; i < 3; ++i) {
            if (A <= 0.7f) {
                EXPECT_NEAR(R[i], A, 0.03f * A) << "A = " << A << " channel " << i;
            }
        }
        if (A > 0.85f) {
            EXPECT_LT(average(R), 0.97f * A);
        }
    }
}

// The walk itself, with a cap high enough to lose < 0.1 %: it reproduces exact transport
// theory for the α it is given, under diffuse light and under collimated light at normal
// incidence (R(1) = 1 − H(1) √(1−α), a different boundary condition and a different answer).
TEST(RandomWalk, ThickSlabMatchesExactHalfSpace) {
    struct Case {
        float A;
        bool normal;
    };
    for (Case k : {Case{0.9f, false}, Case{0.9f, true}, Case{0.3f, true}}) {
        SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(k.A), kSkinMfpMm);
        Tally t = run_walks(
            thick_slab(), kTop, kUp, c, 50000, 5 + uint64_t(k.A * 100) + k.normal,
            [&](Pcg32& rng) { return k.normal ? -kUp : cosine_inward(kUp, rng); }, 2048);
        Rgb R = t.mean_reflected(), sd = t.reflected_sd();
        HalfSpaceAlbedo h = half_space_albedo(single_scattering_albedo_deon(k.A));
        double exact = k.normal ? h.normal : h.diffuse;
        std::printf("  %s A = %.1f, 2048 bounces: %.4f %.4f %.4f (± %.4f), exact %.4f\n",
                    k.normal ? "normal incidence" : "diffuse", k.A, R.x, R.y, R.z,
                    max_component(sd), exact);
        // Four standard errors, and never looser than 1.5 %.
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(R[i], exact, std::min(4.0 * sd[i], 0.015 * exact)) << "A = " << k.A;
        }
    }
}

// A slab about one mean free path thick lets much of the light through the bottom face
// (translucency of fingers, ears), more the thinner it is, and never more than all of it.
TEST(RandomWalk, ThinSlabTransmits) {
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.8f), kSkinMfpMm);
    Rgb prev_t(-1.0f), prev_r(2.0f);
    for (float h_mm : {4.0f, 1.0f, 0.5f}) {
        float h = h_mm * 1e-3f;
        EmbreeScene slab(make_box(Vec3(-0.1f, -0.1f, -h / 2), Vec3(0.1f, 0.1f, h / 2)));
        Tally t = run_walks(slab, Vec3(0, 0, h / 2), kUp, c, 40000, 11,
                            [](Pcg32& rng) { return cosine_inward(kUp, rng); });
        Rgb T = t.mean_transmitted(), R = t.mean_reflected();
        std::printf("  thickness %.1f mm: transmitted %.3f %.3f %.3f, reflected %.3f %.3f %.3f\n",
                    h_mm, T.x, T.y, T.z, R.x, R.y, R.z);
        for (int i = 0; i < 3; ++i) {
            EXPECT_GT(T[i], prev_t[i] + 0.02f) << h_mm << " mm, channel " << i;
            EXPECT_LT(R[i], prev_r[i]) << h_mm << " mm, channel " << i;
            EXPECT_LE(T[i] + R[i], 1.01f);
        }
        if (h_mm == 1.0f) {
            EXPECT_GT(T.x, 0.3f);  // one red mean free path: translucent
        }
        prev_t = T;
        prev_r = R;
    }
}

// The thickness EmbreeScene gives each triangle: the box's height below the top and bottom
// faces, its widths behind the sides; the same for a box wound inside out (the side away from
// the outward normal, whatever the winding), and nothing in front of any face.
TEST(EmbreeScene, ThicknessIsTheDepthBelowEachTriangle) {
    const Vec3 lo(-3e-3f, -2e-3f, -0.5e-3f), hi(3e-3f, 2e-3f, 0.5e-3f);
    EmbreeScene box(make_box(lo, hi)), flipped(make_box(lo, hi, true));
    const TriangleMesh& m = box.mesh();
    ASSERT_EQ(m.triangle_count(), 12u);
    for (uint32_t t = 0; t < 12; ++t) {
        Vec3 out = m.normals[m.indices[3 * t]];  // outward face normal
        int axis = std::abs(out.x) > 0.5f ? 0 : (std::abs(out.y) > 0.5f ? 1 : 2);
        EXPECT_NEAR(box.thickness(t, out), hi[axis] - lo[axis], 1e-5f) << "triangle " << t;
        EXPECT_NEAR(flipped.thickness(t, out), hi[axis] - lo[axis], 1e-5f) << "triangle " << t;
        EXPECT_EQ(box.thickness(t, -out), 0.0f) << "triangle " << t;
        EXPECT_GT(dot(box.winding_normal(t), out), 0.99f);
        EXPECT_LT(dot(flipped.winding_normal(t), out), -0.99f);
    }
    EXPECT_EQ(box.thickness(12, Vec3(0, 0, 1)), 0.0f);  // no such triangle
}

// A box whose bottom face alone is wound inside out: the mesh says its winding is
// inconsistent (the good box and the wholly flipped one say it is consistent), and walks
// entering the top face still leave through every face, bottom included, with outward normals:
// the winding is not trusted where it disagrees with itself.
TEST(RandomWalk, InconsistentWindingStillExits) {
    const Vec3 lo(-1e-3f, -1e-3f, -0.5e-3f), hi(1e-3f, 1e-3f, 0.5e-3f);
    TriangleMesh mixed = make_box(lo, hi);
    for (int t = 0; t < 2; ++t) std::swap(mixed.indices[3 * t + 1], mixed.indices[3 * t + 2]);
    EmbreeScene good(make_box(lo, hi)), flipped(make_box(lo, hi, true)), scene(mixed);
    EXPECT_TRUE(good.consistently_wound());
    EXPECT_TRUE(flipped.consistently_wound());
    EXPECT_FALSE(scene.consistently_wound());
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.9f), kSkinMfpMm);
    int bottom = 0, exits = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        Pcg32 rng(hash_ints(41, i));
        Vec3 entry(0.5e-3f * (2 * rng.next_float() - 1), 0.5e-3f * (2 * rng.next_float() - 1),
                   hi.z);
        Vec3 d = cosine_inward(kUp, rng);
        auto r = random_walk(scene, entry_at(scene, entry, kUp, d), c.sigma_s, c.sigma_t, rng);
        if (!r) continue;
        ++exits;
        ASSERT_GT(dot(r->ng, r->p - (lo + hi) * 0.5f), 0.0f) << "walk " << i;
        if (r->ng.z < -0.5f) ++bottom;
    }
    EXPECT_GT(exits, n / 2);
    EXPECT_GT(bottom, n / 50);  // through the flipped face too
}

// Guiding toward the far side of a thin slab (the entry triangle's thickness) sends more walks
// through it, so the transmitted light has less noise, and changes nothing in expectation:
// reflectance and transmittance agree with walks that know nothing of the entry.
TEST(RandomWalk, ThicknessGuidesWalksWithoutBias) {
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.8f), kSkinMfpMm);
    const float h = 2e-3f;
    EmbreeScene slab(make_box(Vec3(-0.1f, -0.1f, -h / 2), Vec3(0.1f, 0.1f, h / 2)));
    auto dir = [](Pcg32& rng) { return cosine_inward(kUp, rng); };
    Tally guided = run_walks(slab, Vec3(0, 0, h / 2), kUp, c, 60000, 31, dir, 256, true);
    Tally blind = run_walks(slab, Vec3(0, 0, h / 2), kUp, c, 60000, 32, dir, 256, false);
    Rgb tg = guided.mean_transmitted(), tb = blind.mean_transmitted();
    Rgb sg = guided.transmitted_sd(), sb = blind.transmitted_sd();
    std::printf("  transmitted red %.4f ± %.4f guided, %.4f ± %.4f blind\n", tg.x, sg.x, tb.x,
                sb.x);
    EXPECT_LT(sg.x, 0.9f * sb.x);
    Rgb rg = guided.mean_reflected(), rb = blind.mean_reflected();
    Rgb rsg = guided.reflected_sd(), rsb = blind.reflected_sd();
    for (int i = 0; i < 3; ++i) {
        float st = std::sqrt(sg[i] * sg[i] + sb[i] * sb[i]);
        float sr = std::sqrt(rsg[i] * rsg[i] + rsb[i] * rsb[i]);
        EXPECT_NEAR(tg[i], tb[i], 4 * st + 1e-5f) << "transmitted, channel " << i;
        EXPECT_NEAR(rg[i], rb[i], 4 * sr + 1e-5f) << "reflected, channel " << i;
    }
}

// Every exit lies on a face of the box, its normal points out of the box along the exit
// direction, and every weight is finite and non-negative: many seeds, entry points near edges
// and corners, thin and thick boxes, grazing and normal entry.
TEST(RandomWalk, ExitsLieOnSurfaceWithFiniteWeights) {
    struct Case {
        Vec3 lo, hi;
    };
    const Case cases[] = {{Vec3(-1, -1, -0.5f), Vec3(1, 1, 0.5f)},
                          {Vec3(-2e-3f, -2e-3f, -0.25e-3f), Vec3(2e-3f, 2e-3f, 0.25e-3f)},
                          {Vec3(-1e-3f), Vec3(1e-3f)},
                          {Vec3(0.3f, 0.2f, 0.1f), Vec3(0.302f, 0.2015f, 0.1005f)}};
    int exits = 0, walks = 0;
    for (const Case& k : cases) {
        EmbreeScene scene(make_box(k.lo, k.hi));
        for (float A : {0.2f, 0.9f, 1.0f}) {
            SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(A, 0.6f, 0.3f), kSkinMfpMm);
            for (int i = 0; i < 4000; ++i, ++walks) {
                Pcg32 rng(hash_ints(3, i, int(A * 10)));
                // Entry anywhere on the top face, edges and corners included.
                float fx = rng.next_float(), fy = rng.next_float();
                Vec3 entry(k.lo.x + fx * (k.hi.x - k.lo.x), k.lo.y + fy * (k.hi.y - k.lo.y),
                           k.hi.z);
                Vec3 d = i % 7 == 0 ? normalize(Vec3(1, 0.3f, -1e-3f)) : cosine_inward(kUp, rng);
                auto r =
                    random_walk(scene, entry_at(scene, entry, kUp, d), c.sigma_s, c.sigma_t, rng);
                if (!r) continue;
                ++exits;
                ASSERT_TRUE(is_finite(r->weight));
                ASSERT_GE(std::min(r->weight.x, std::min(r->weight.y, r->weight.z)), 0.0f);
                Vec3 p = r->p;
                float dist = std::min({std::abs(p.x - k.lo.x), std::abs(p.x - k.hi.x),
                                       std::abs(p.y - k.lo.y), std::abs(p.y - k.hi.y),
                                       std::abs(p.z - k.lo.z), std::abs(p.z - k.hi.z)});
                ASSERT_LT(dist, 1e-5f);
                for (int a = 0; a < 3; ++a) {
                    ASSERT_GE(p[a], k.lo[a] - 1e-5f);
                    ASSERT_LE(p[a], k.hi[a] + 1e-5f);
                }
                ASSERT_GT(dot(r->ng, r->w_exit), 0.0f);
                ASSERT_GT(dot(r->ns, r->ng), 0.0f);
                // Outward from the box: the normal points away from its centre.
                ASSERT_GT(dot(r->ng, p - (k.lo + k.hi) * 0.5f), 0.0f)
                    << "case " << (&k - cases) << " A " << A << " i " << i << " bounces "
                    << r->bounces;
            }
        }
    }
    EXPECT_GT(exits, walks / 4);
}

// The same box wound inside out: the walk decides exits by the ray, not the winding, so the
// walks are identical and the returned normals still point out of the medium.
TEST(RandomWalk, FlippedWindingExitsTheSame) {
    Vec3 lo(-1e-3f, -1e-3f, -0.5e-3f), hi(1e-3f, 1e-3f, 0.5e-3f);
    EmbreeScene good(make_box(lo, hi)), flipped(make_box(lo, hi, true));
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.8f), kSkinMfpMm);
    int compared = 0;
    for (int i = 0; i < 3000; ++i) {
        Pcg32 r1(hash_ints(21, i)), r2(hash_ints(21, i));
        Vec3 d1 = cosine_inward(kUp, r1), d2 = cosine_inward(kUp, r2);
        Vec3 entry(0, 0, hi.z);
        auto a = random_walk(good, entry_at(good, entry, kUp, d1), c.sigma_s, c.sigma_t, r1);
        auto b = random_walk(flipped, entry_at(flipped, entry, kUp, d2), c.sigma_s, c.sigma_t, r2);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (!a) continue;
        ++compared;
        // Embree's barycentrics depend on the vertex order, so hits agree to rounding only.
        EXPECT_LT(length(a->p - b->p), 1e-8f);
        EXPECT_LT(max_component(max(a->weight - b->weight, b->weight - a->weight)),
                  1e-4f * max_component(a->weight));
        EXPECT_EQ(a->bounces, b->bounces);
        EXPECT_EQ(a->ng, b->ng);
        EXPECT_EQ(a->ns, b->ns);
    }
    EXPECT_GT(compared, 1000);
}

// Reciprocity of the slab's reflectance. Light entering with directions ∝ μ on the band
// μ ∈ [a0, a1] and leaving with μ in [b0, b1] has probability
//   P(B | A) = ∫_A ∫_B 2π f̄(μi, μo) μi μo dμi dμo / ∫_A μ dμ,
// with f̄ the azimuth-averaged BRDF of the slab. f̄ is symmetric for any physical walk, so
//   P(B | A) (a1² − a0²) = P(A | B) (b1² − b0²).
// A walk that biases its phase sampling toward the entry normal, gets the first flight or the
// exit event wrong for oblique rays, or treats the two faces differently breaks the equality.
// The A → B walks enter the top face, the B → A walks the bottom face (normal −z).
TEST(RandomWalk, SlabReflectanceIsReciprocal) {
    const float a0 = 0.2f, a1 = 0.4f, b0 = 0.8f, b1 = 1.0f;
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.8f), kSkinMfpMm);
    const Vec3 down(0, 0, -1), bottom(0, 0, -0.5f);
    auto band_reflectance = [&](Vec3 entry, Vec3 n, float in_lo, float in_hi, float out_lo,
                                float out_hi, int n_walks, uint64_t seed) {
        Rgb sum(0.0f);
        for (int i = 0; i < n_walks; ++i) {
            Pcg32 rng(hash_ints(seed, i));
            Vec3 d = cosine_inward(n, rng, in_lo, in_hi);
            auto r = random_walk(thick_slab(), entry_at(thick_slab(), entry, n, d), c.sigma_s,
                                 c.sigma_t, rng);
            if (!r || dot(r->ng, n) < 0.5f) continue;
            float mu = dot(r->w_exit, n);
            if (mu >= out_lo && mu < out_hi) sum += r->weight;
        }
        return sum / float(n_walks);
    };
    // B → A is the rarer event (≈ 0.09 against 0.27): it gets twice the walks.
    Rgb p_ab = band_reflectance(kTop, kUp, a0, a1, b0, b1, 80000, 31);
    Rgb p_ba = band_reflectance(bottom, down, b0, b1, a0, a1, 160000, 32);
    for (int i = 0; i < 3; ++i) {
        double lhs = p_ab[i] * (a1 * a1 - a0 * a0), rhs = p_ba[i] * (b1 * b1 - b0 * b0);
        std::printf("  channel %d: P(B|A) %.4f, P(A|B) %.4f, reciprocal sides %.5f vs %.5f\n", i,
                    p_ab[i], p_ba[i], lhs, rhs);
        EXPECT_NEAR(lhs, rhs, 0.04 * rhs) << "channel " << i;
    }
}

// The walk is a pure function of its inputs and the generator; the cap on bounces is honoured
// and counted.
TEST(RandomWalk, DeterministicAndBounceCapCounted) {
    SubsurfaceCoefficients c = coefficients_from_albedo(Rgb(0.95f), kSkinMfpMm);
    for (int i = 0; i < 200; ++i) {
        Pcg32 r1(hash_ints(5, i)), r2(hash_ints(5, i));
        Vec3 d = normalize(Vec3(0.2f, 0.1f, -1));
        auto a = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, d), c.sigma_s,
                             c.sigma_t, r1);
        auto b = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, d), c.sigma_s,
                             c.sigma_t, r2);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (a) {
            EXPECT_EQ(a->p, b->p);
            EXPECT_EQ(a->weight, b->weight);
        }
    }
    WalkStats stats;
    const int n = 2000, cap = 3;
    for (int i = 0; i < n; ++i) {
        Pcg32 rng(hash_ints(6, i));
        auto r = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, -kUp), c.sigma_s,
                             c.sigma_t, rng, cap, &stats);
        if (r) {
            EXPECT_LE(r->bounces, cap);
        }
    }
    EXPECT_GT(stats.max_bounces, 0u);
    EXPECT_EQ(stats.exited + stats.max_bounces + stats.absorbed + stats.leaked, uint64_t(n));
    // A direction that does not enter is refused, not walked.
    Pcg32 rng(1);
    EXPECT_FALSE(random_walk(thick_slab(), WalkEntry{kTop, kUp, kUp}, c.sigma_s, c.sigma_t, rng,
                             256, &stats));
    EXPECT_EQ(stats.rejected, 1u);
}

// WalkRandom (renders/random_walk.h): the first kStratified draws are the sampler's next 2D
// dimensions in order, after the stream's seed; the rest come from that stream; the sampler
// always advances by the same number of dimensions.
TEST(WalkRandom, FirstDrawsComeFromTheSamplerThenTheStream) {
    Sampler s(16, 3);
    s.start_pixel_sample(5, 9, 7, 11);
    Sampler copy = s;
    WalkRandom rnd = WalkRandom::from_sampler(s);
    EXPECT_EQ(s.dimension(), 11u + 1u + uint32_t(WalkRandom::kStratified));
    Pcg32 stream(copy.get_seed());
    for (int k = 0; k < WalkRandom::kStratified; k += 2) {
        Vec2 u = copy.get_2d();
        EXPECT_EQ(rnd.next(), u.x) << k;
        EXPECT_EQ(rnd.next(), u.y) << k + 1;
    }
    for (int k = 0; k < 5; ++k) EXPECT_EQ(rnd.next(), stream.next_float());
    EXPECT_EQ(rnd.stream(), stream.next_float());  // roulette draws from the stream only
}

// Walks whose first draws are stratified over a pixel's samples (as the integrator runs them:
// entry direction and walk from one Sampler) on the thick slab with a chromatic albedo and the
// skin's chromatic mean free paths. Unbiased: the reflectance of every channel is the exact
// half-space albedo within four standard errors. Stratified: the variance of 16-sample pixel
// means is well below that of walks drawing everything from a stream (measured 0.52 of it;
// the first flight's channel and distance carry most of the chromatic walk's noise).
// Catches: a stratified dimension used in two roles (correlated draws bias the walk); a draw
// order that depends on the path, so a dimension's strata land on different decisions.
TEST(RandomWalk, StratifiedDrawsAreUnbiasedAndReducePixelVariance) {
    const Rgb A(0.85f, 0.6f, 0.4f);
    SubsurfaceCoefficients c = coefficients_from_albedo(A, kSkinMfpMm);
    WalkSettings settings;
    settings.max_bounces = 4096;
    const int pixels = 2500, spp = 16;
    Rgb sum[2], sum2[2], pixel_var[2];
    for (int mode = 0; mode < 2; ++mode) {
        Sampler sampler(spp, 17);
        Rgb mean_sum(0.0f), mean_sum2(0.0f);
        sum[mode] = sum2[mode] = Rgb(0.0f);
        for (int px = 0; px < pixels; ++px) {
            Rgb pixel(0.0f);
            for (int i = 0; i < spp; ++i) {
                sampler.start_pixel_sample(uint32_t(px), 0, uint32_t(i));
                Vec3 local = sample_cosine_hemisphere(sampler.get_2d());
                Vec3 d = Frame::from_normal(-kUp).to_world(local);
                WalkRandom rnd =
                    mode == 1 ? WalkRandom::from_sampler(sampler) : WalkRandom(sampler.get_seed());
                auto r = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, d),
                                     WalkMedium{c.sigma_s, c.sigma_t}, rnd, settings);
                if (!r) continue;
                pixel += r->weight;
                sum[mode] += r->weight;
                sum2[mode] += r->weight * r->weight;
            }
            pixel = pixel / float(spp);
            mean_sum += pixel;
            mean_sum2 += pixel * pixel;
        }
        Rgb m = mean_sum / float(pixels);
        pixel_var[mode] = mean_sum2 / float(pixels) - m * m;
    }
    const float n = float(pixels * spp);
    for (int k = 0; k < 3; ++k) {
        double exact = half_space_albedo(single_scattering_albedo_deon(A[k])).diffuse;
        for (int mode = 0; mode < 2; ++mode) {
            double mean = sum[mode][k] / n;
            double sd = standard_error(sum[mode], sum2[mode], n)[k];
            std::printf("  channel %d %s: R %.4f ± %.4f (exact %.4f), pixel variance %.3e\n", k,
                        mode ? "stratified" : "stream    ", mean, sd, exact, pixel_var[mode][k]);
            EXPECT_NEAR(mean, exact, 4 * sd) << "channel " << k << (mode ? " stratified" : "");
        }
    }
    // Over the channels together (the red channel's long walks dominate either way).
    float ratio = (pixel_var[1].x + pixel_var[1].y + pixel_var[1].z) /
                  (pixel_var[0].x + pixel_var[0].y + pixel_var[0].z);
    std::printf("  pixel variance, stratified / stream: %.3f\n", ratio);
    EXPECT_LT(ratio, 0.8f);
}

// WalkSettings::channel_mfp_exponent: weighting the channel probabilities by
// (mfp_c / mfp_max)^0.5 sends the long red channel more flights of its own. On the thick slab
// with the skin's chromatic free paths both weightings are unbiased (exact half-space albedo
// within four standard errors per channel); with the weighting red's standard error is well
// lower (measured 0.70 of the unweighted one) and green's and blue's higher, as a pdf that
// moves samples between channels must.
// Catches: the weight applied to the channel probabilities but not to the MIS sum (biased);
// the weight inverted (red's error would grow).
TEST(RandomWalk, ChannelMfpWeightingIsUnbiasedAndFavoursTheLongChannel) {
    const Rgb A(0.85f, 0.6f, 0.4f);
    SubsurfaceCoefficients c = coefficients_from_albedo(A, kSkinMfpMm);
    const int n = 40000;
    Rgb sd[2];
    for (int mode = 0; mode < 2; ++mode) {
        WalkSettings settings;
        settings.max_bounces = 4096;
        settings.channel_mfp_exponent = mode == 0 ? 0.0f : 0.5f;
        Rgb sum(0.0f), sum2(0.0f);
        for (int i = 0; i < n; ++i) {
            Pcg32 rng(hash_ints(23, i));
            Vec3 d = cosine_inward(kUp, rng);
            auto r = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, d),
                                 WalkMedium{c.sigma_s, c.sigma_t}, rng, settings);
            if (!r) continue;
            sum += r->weight;
            sum2 += r->weight * r->weight;
        }
        sd[mode] = standard_error(sum, sum2, float(n));
        for (int k = 0; k < 3; ++k) {
            double exact = half_space_albedo(single_scattering_albedo_deon(A[k])).diffuse;
            std::printf("  exponent %.1f channel %d: R %.4f ± %.4f (exact %.4f)\n",
                        settings.channel_mfp_exponent, k, sum[k] / n, sd[mode][k], exact);
            EXPECT_NEAR(sum[k] / n, exact, 4 * sd[mode][k]) << "channel " << k << " mode " << mode;
        }
    }
    EXPECT_LT(sd[1].x, 0.85f * sd[0].x);
    EXPECT_GT(sd[1].z, sd[0].z);
}

// ---- independent references ----------------------------------------------------------------

// A 1.5 mm slab with a different albedo per channel (optical thickness 1.5, 4.3 and 7.5 in
// R, G, B), its top face 10 m from the origin, against the analog reference above: reflectance
// and transmittance per channel within four standard errors. There the ray offset eps is
// 3.1e-5 m, σt eps = 0.16 in blue, so a walk that moves points near a surface eps deep
// reflects too little. This test found such a bias in the walk as it was (first flight
// corrected, scattering points in the entry layer and near exits pushed eps deep): blue R
// 3.8 % low at 10 m (0.385 against 0.4016; 1.5 % at 7.6 m, 10.6 % at 30 m), now fixed in
// renders/random_walk.cpp (the skin layer).
// Catches: that bias and the older first-flight one; channel mix-ups in the spectral MIS (σt
// of one channel with the probability of another); a guided or roulette step that is not
// unbiased.
TEST(RandomWalk, FiniteSlabFarFromOriginMatchesAnalogReference) {
    const Rgb A(0.85f, 0.6f, 0.4f);
    SubsurfaceCoefficients c = coefficients_from_albedo(A, kSkinMfpMm);
    const float h = 1.5e-3f;
    const Vec3 centre(6.2f, -5.4f, 10.0f);
    EmbreeScene slab(make_box(centre - Vec3(0.1f, 0.1f, h / 2), centre + Vec3(0.1f, 0.1f, h / 2)));
    Tally t = run_walks(
        slab, centre + Vec3(0, 0, h / 2), kUp, c, 60000, 71,
        [](Pcg32& rng) { return cosine_inward(kUp, rng); }, 4096);
    EXPECT_EQ(t.stats.leaked, 0u);
    Rgb R = t.mean_reflected(), T = t.mean_transmitted();
    Rgb sR = t.reflected_sd(), sT = t.transmitted_sd();
    for (int k = 0; k < 3; ++k) {
        SlabReference ref =
            analog_slab(double(c.sigma_t[k]) * h, double(c.sigma_s[k]) / double(c.sigma_t[k]),
                        1000000, 101 + uint64_t(k));
        std::printf(
            "  channel %d (τ = %.2f): R %.4f ± %.4f (reference %.4f ± %.4f), "
            "T %.4f ± %.4f (reference %.4f ± %.4f)\n",
            k, c.sigma_t[k] * h, R[k], sR[k], ref.R, ref.sd_R, T[k], sT[k], ref.T, ref.sd_T);
        EXPECT_NEAR(R[k], ref.R, 4 * std::hypot(double(sR[k]), ref.sd_R)) << "channel " << k;
        EXPECT_NEAR(T[k], ref.T, 4 * std::hypot(double(sT[k]), ref.sd_T) + 1e-5) << "channel " << k;
    }
}

// The header's claim (bsdf/subsurface_lobes.h): on a thick flat slab the entry lobe, the walk
// and the exit lobe together reproduce the shader mode's coated-diffuse lobe in expectation.
// Per incident angle, the reflected weight binned by cos θ of the outgoing direction (four
// bands) is estimated both ways: entry sample → (coat reflection | walk in the thick slab
// with the walk's own coefficients for albedo A → exit sample), against CoatedDiffuseBxDF
// with base A. Non-grey A; tolerance four standard errors plus the albedo inversion's own
// 0.25 % (FittedForDiffuseIlluminationOfAHalfSpace).
// Catches: an exit or entry lobe whose Fresnel factor, η² or internal-reflection series
// differs from the coated lobe's; entry directions that are not cosine-distributed (the
// inversion's boundary condition), which changes what the walk returns.
TEST(SubsurfaceLobes, ThickSlabReproducesTheCoatedDiffuseLobe) {
    const Rgb A(0.8f, 0.55f, 0.3f);
    const float roughness = 0.45f, eta = 1.4f;
    SubsurfaceCoefficients c = coefficients_from_albedo(A, kSkinMfpMm);
    SubsurfaceEntryBxDF entry{A, roughness, eta, kSkinMfpMm};
    SubsurfaceExitBxDF exit{A, eta};
    CoatedDiffuseBxDF coated{A, roughness, eta};
    constexpr int kBands = 4;
    auto band = [](float mu) { return std::clamp(int(mu * kBands), 0, kBands - 1); };
    for (float deg : {10.0f, 50.0f, 75.0f}) {
        Vec3 wo(std::sin(deg * kPi / 180), 0, std::cos(deg * kPi / 180));
        const int n = 12000;
        std::array<Rgb, kBands> sum_s{}, sum2_s{}, sum_c{}, sum2_c{};
        for (int i = 0; i < n; ++i) {
            Pcg32 rng(hash_ints(61, i, int(deg)));
            float u1 = rng.next_float();
            auto s = entry.sample(wo, u1, Vec2(rng.next_float(), rng.next_float()));
            Rgb w(0.0f);
            int b = 0;
            if (s && s->wi.z > 0) {
                w = s->weight;
                b = band(s->wi.z);
            } else if (s) {
                auto r = random_walk(thick_slab(), entry_at(thick_slab(), kTop, kUp, s->wi),
                                     c.sigma_s, c.sigma_t, rng, 4096);
                if (r && r->ng.z > 0.5f) {
                    float v1 = rng.next_float();
                    auto e = exit.sample(wo, v1, Vec2(rng.next_float(), rng.next_float()));
                    if (e) {
                        w = s->weight * r->weight * e->weight;
                        b = band(e->wi.z);
                    }
                }
            }
            sum_s[size_t(b)] += w;
            sum2_s[size_t(b)] += w * w;
            float v1 = rng.next_float();
            auto d = coated.sample(wo, v1, Vec2(rng.next_float(), rng.next_float()));
            if (d) {
                sum_c[size_t(band(d->wi.z))] += d->weight;
                sum2_c[size_t(band(d->wi.z))] += d->weight * d->weight;
            }
        }
        for (int b = 0; b < kBands; ++b) {
            Rgb ms = sum_s[size_t(b)] / float(n), mc = sum_c[size_t(b)] / float(n);
            Rgb es = standard_error(sum_s[size_t(b)], sum2_s[size_t(b)], float(n));
            Rgb ec = standard_error(sum_c[size_t(b)], sum2_c[size_t(b)], float(n));
            std::printf(
                "  θo %2.0f°, cos θi in [%.2f, %.2f): subsurface %.4f %.4f %.4f, "
                "coated %.4f %.4f %.4f\n",
                deg, float(b) / kBands, float(b + 1) / kBands, ms.x, ms.y, ms.z, mc.x, mc.y, mc.z);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(ms[k], mc[k], 4 * std::hypot(es[k], ec[k]) + 0.0025 * mc[k])
                    << "θo " << deg << " band " << b << " channel " << k;
        }
    }
}
