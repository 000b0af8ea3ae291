// Lights: every sampler's returned pdf equals its pdf() for the same direction, pdfs
// integrate to one over the directions they cover, and the environment map's importance
// sampling is an unbiased estimator of the map's integral.
#include <gtest/gtest.h>

#include "core/environment_light.h"
#include "core/hash.h"
#include "core/moved_light.h"
#include "core/rect_light.h"
#include "core/sampling.h"
#include "core/sphere_light.h"
#include "core/spherical_rectangle.h"

using namespace blanch;

namespace {

/// Mean and standard error of a Monte Carlo estimator, for z-tests at 4 sigma.
struct Estimate {
    double sum = 0, sum2 = 0;
    int n = 0;
    void add(double x) {
        sum += x;
        sum2 += x * x;
        ++n;
    }
    double mean() const { return sum / n; }
    double stderr_() const { return std::sqrt(std::max(0.0, sum2 / n - mean() * mean()) / n); }
};

std::shared_ptr<Image> test_map() {
    // A dim sky with a bright small sun: importance sampling must find the sun.
    auto img = std::make_shared<Image>(64, 32, 3);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x) {
            float v = 0.1f + 0.05f * float(y) / 32.0f;
            if (x >= 40 && x < 43 && y >= 8 && y < 10) v = 400.0f;
            img->set_rgb(x, y, Rgb(v, 0.8f * v, 0.6f * v));
        }
    return img;
}

}  // namespace

TEST(Lights, LatLongMappingRoundTrips) {
    Pcg32 rng(1);
    for (int i = 0; i < 1000; ++i) {
        Vec3 d = sample_uniform_sphere({rng.next_float(), rng.next_float()});
        Vec3 back = EnvironmentLight::uv_to_direction(EnvironmentLight::direction_to_uv(d));
        EXPECT_NEAR(length(back - d), 0.0f, 1e-4f);
    }
}

TEST(Lights, EnvironmentMapSamplingMatchesPdfAndIsUnbiased) {
    EnvironmentLight env(test_map(), Rgb(1.0f));
    Pcg32 rng(2);
    // Sampled pdf equals pdf(wi).
    for (int i = 0; i < 2000; ++i) {
        auto s = env.sample(Vec3(0), {rng.next_float(), rng.next_float()});
        ASSERT_TRUE(s.has_value());
        EXPECT_NEAR(s->pdf, env.pdf(Vec3(0), s->wi), 1e-3f * s->pdf);
    }
    // ∫ pdf dω = 1 and the importance estimate of ∫ L dω matches uniform sampling's.
    const int n = 400000;
    Estimate pdf_integral, uniform_estimate, importance_estimate;
    for (int i = 0; i < n; ++i) {
        Vec3 d = sample_uniform_sphere({rng.next_float(), rng.next_float()});
        pdf_integral.add(env.pdf(Vec3(0), d) / kUniformSpherePdf);
        uniform_estimate.add(luminance(env.environment(d)) / kUniformSpherePdf);
        auto s = env.sample(Vec3(0), {rng.next_float(), rng.next_float()});
        importance_estimate.add(luminance(s->radiance) / s->pdf);
    }
    EXPECT_NEAR(pdf_integral.mean(), 1.0, 4 * pdf_integral.stderr_());
    double se = std::hypot(importance_estimate.stderr_(), uniform_estimate.stderr_());
    EXPECT_NEAR(importance_estimate.mean(), uniform_estimate.mean(), 4 * se);
    // Importance sampling must actually help: far lower variance than uniform sampling.
    EXPECT_LT(importance_estimate.stderr_(), 0.2 * uniform_estimate.stderr_());
}

TEST(Lights, AreaLightSamplesMatchTheirPdfAndIntegrateToOne) {
    RectLight rect(Vec3(0, 1, 0), Vec3(0.2f, -1, 0.1f), Vec2(0.5f, 0.3f), Rgb(5));
    RectLight rect_area(Vec3(0, 1, 0), Vec3(0.2f, -1, 0.1f), Vec2(0.5f, 0.3f), Rgb(5),
                        RectSampling::Area);
    SphereLight sphere(Vec3(0.5f, 0.8f, -0.2f), 0.25f, Rgb(3));
    const Light* lights[3] = {&rect, &rect_area, &sphere};
    Pcg32 rng(3);
    for (const Light* l : lights) {
        Vec3 p(0.1f, 0, 0.05f);
        for (int i = 0; i < 2000; ++i) {
            auto s = l->sample(p, {rng.next_float(), rng.next_float()});
            if (!s) continue;
            EXPECT_NEAR(s->pdf, l->pdf(p, s->wi), 2e-3f * s->pdf);
            float t;
            Rgb L;
            ASSERT_TRUE(l->intersect(Ray{p, s->wi}, &t, &L));
            EXPECT_NEAR(t, s->dist, 1e-3f * s->dist);
        }
        Estimate integral;
        for (int i = 0; i < 400000; ++i) {
            Vec3 d = sample_uniform_sphere({rng.next_float(), rng.next_float()});
            integral.add(l->pdf(p, d) / kUniformSpherePdf);
        }
        EXPECT_NEAR(integral.mean(), 1.0, 4 * integral.stderr_());
        EXPECT_LT(integral.stderr_(), 0.05);  // enough samples for the test to mean something
    }
}

// A one-sided rect light seen from below its emitting side gives irradiance E = ∫ L cos dω;
// the light-sampled estimate must match a cosine-hemisphere estimate of the same integral.
class RectLightIrradiance : public ::testing::TestWithParam<RectSampling> {};

TEST_P(RectLightIrradiance, AgreesBetweenEstimatorsAndWithTheClosedForm) {
    RectLight rect(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec2(1.0f, 1.0f), Rgb(2), GetParam());
    Pcg32 rng(4);
    Estimate by_light, by_cosine;
    for (int i = 0; i < 200000; ++i) {
        auto s = rect.sample(Vec3(0), {rng.next_float(), rng.next_float()});
        by_light.add(s ? s->radiance.x * std::max(0.0f, s->wi.y) / s->pdf : 0.0);
        Vec3 w = sample_cosine_hemisphere({rng.next_float(), rng.next_float()});
        Vec3 d(w.x, w.z, w.y);  // around +y
        float t;
        Rgb L;
        by_cosine.add(rect.intersect(Ray{Vec3(0), d}, &t, &L) ? L.x * kPi : 0.0);
    }
    EXPECT_NEAR(by_light.mean(), by_cosine.mean(),
                4 * std::hypot(by_light.stderr_(), by_cosine.stderr_()));
    // Analytic: a 1 m square at height 1 m centred above the point, L = 2: four corner
    // rectangles of X = Y = 0.5, each L/2 (2 X/sqrt(1+X²) atan(X/sqrt(1+X²))).
    double x = 0.5, q = x / std::sqrt(1 + x * x);
    double analytic = 4 * 2.0 / 2 * (2 * q * std::atan(q));
    EXPECT_NEAR(by_light.mean(), analytic, 4 * by_light.stderr_());
}

INSTANTIATE_TEST_SUITE_P(Lights, RectLightIrradiance,
                         ::testing::Values(RectSampling::SolidAngle, RectSampling::Area),
                         [](const auto& info) {
                             return info.param == RectSampling::Area ? "ByArea" : "BySolidAngle";
                         });

// The spherical rectangle's solid angle against the closed form for a rectangle a × b centred
// at distance d, Ω = 4 asin(a b / sqrt((a² + 4d²)(b² + 4d²))), and against the sum of its four
// corner rectangles for an off-centre receiver (solid angles add); from a grazing receiver
// nearly in the plane it stays finite and non-negative; far away it is A / d².
TEST(SphericalRectangle, SolidAngleMatchesTheClosedForm) {
    auto centred = [](double a, double b, double d) {
        return 4 * std::asin(a * b / std::sqrt((a * a + 4 * d * d) * (b * b + 4 * d * d)));
    };
    const Vec3 o(0.1f, -0.2f, 0.3f);
    for (double d : {0.05, 0.5, 3.0}) {
        const float a = 0.4f, b = 0.9f;
        SphericalRectangle sr(o, o + Vec3(-a / 2, -b / 2, float(d)), Vec3(a, 0, 0), Vec3(0, b, 0));
        EXPECT_NEAR(sr.solid_angle(), centred(a, b, d), 1e-5 * centred(a, b, d)) << d;
    }
    // Off-centre: the receiver's foot point splits the rectangle [-0.1, 0.5] x [-0.3, 0.2]
    // at height 0.25 into four corner rectangles of the quadrant formula Ω(x, y) =
    // asin(x y / sqrt((x² + d²)(y² + d²))), the centred formula's quarter.
    auto corner = [](double x, double y, double d) {
        return std::asin(x * y / std::sqrt((x * x + d * d) * (y * y + d * d)));
    };
    SphericalRectangle sr(Vec3(0), Vec3(-0.1f, -0.3f, 0.25f), Vec3(0.6f, 0, 0), Vec3(0, 0.5f, 0));
    double sum = corner(0.1, 0.3, 0.25) + corner(0.5, 0.3, 0.25) + corner(0.1, 0.2, 0.25) +
                 corner(0.5, 0.2, 0.25);
    EXPECT_NEAR(sr.solid_angle(), sum, 1e-5 * sum);
    SphericalRectangle far(Vec3(0), Vec3(-0.05f, -0.05f, 100), Vec3(0.1f, 0, 0), Vec3(0, 0.1f, 0));
    EXPECT_NEAR(far.solid_angle(), 0.01 / 1e4, 1e-3 * 0.01 / 1e4);
    SphericalRectangle grazing(Vec3(0, 0, 0.999999f), Vec3(-1, -1, 1), Vec3(2, 0, 0),
                               Vec3(0, 2, 0));
    EXPECT_GE(grazing.solid_angle(), 0.0);
    EXPECT_TRUE(std::isfinite(grazing.solid_angle()));
}

// A light moved rigidly answers every query as the same light built at the moved pose: a
// sphere light moved by a rotation about a pivot, against one constructed there; pdfs, hits
// and radiance agree for random receivers and directions, and the moved light's samples hit
// the light built there with the pdf it reports.
TEST(MovedLight, EqualsTheLightBuiltAtTheMovedPose) {
    const Quat r = Quat::from_axis_angle(Vec3(0.3f, 1.0f, -0.2f), 2.1f);
    const RigidMotion m{r, Vec3(0.1f, 0.2f, -0.3f), Vec3(-0.5f, 0.4f, 0.2f)};
    const Vec3 c(1.0f, 2.0f, 0.5f);
    auto sphere = std::make_shared<SphereLight>(c, 0.3f, Rgb(1, 2, 3));
    SphereLight there(m.apply(c), 0.3f, Rgb(1, 2, 3));
    const MovedLight moved(sphere, m);
    Pcg32 rng(17);
    int hits = 0, both = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 p = m.apply(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float()));
        auto s = moved.sample(p, Vec2(rng.next_float(), rng.next_float()));
        ASSERT_TRUE(s.has_value());
        float t;
        Rgb L;
        ASSERT_TRUE(there.intersect(Ray{p, s->wi}, &t, &L)) << i;
        ++hits;
        EXPECT_NEAR(t, s->dist, 1e-3f * s->dist);
        EXPECT_NEAR(there.pdf(p, s->wi), s->pdf, 2e-3f * s->pdf);
        EXPECT_EQ(L, s->radiance);
        Vec3 w = normalize(m.apply(c) - p +
                           0.3f * sample_uniform_sphere({rng.next_float(), rng.next_float()}));
        EXPECT_NEAR(moved.pdf(p, w), there.pdf(p, w), 2e-3f * there.pdf(p, w) + 1e-6f);
        float t1 = 0, t2 = 0;
        Rgb L1, L2;
        bool h1 = moved.intersect(Ray{p, w}, &t1, &L1), h2 = there.intersect(Ray{p, w}, &t2, &L2);
        if (h1 && h2) {
            ++both;
            EXPECT_NEAR(t1, t2, 1e-3f * t2);
        }
    }
    EXPECT_EQ(hits, 2000);
    EXPECT_GT(both, 500);
    EXPECT_NEAR(moved.power(Vec3(0.0f), 1), there.power(Vec3(0.0f), 1), 1e-4f);
}

// A moved one-sided rect light: sampling, pdf and hits at the moved receiver are the
// original's at the original receiver, with directions rotated; its back still does not emit.
TEST(MovedLight, MovesARectLightWithItsFacing) {
    const Quat r = Quat::from_axis_angle(Vec3(1.0f, 0.2f, 0.4f), -1.3f);
    const RigidMotion m{r, Vec3(0.0f, 0.5f, 0.0f), Vec3(2.0f, -1.0f, 0.5f)};
    auto rect =
        std::make_shared<RectLight>(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec2(0.5f, 0.2f), Rgb(4.0f));
    const MovedLight moved(rect, m);
    Pcg32 rng(5);
    int samples = 0;
    for (int i = 0; i < 1000; ++i) {
        Vec3 p(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
        Vec2 u(rng.next_float(), rng.next_float());
        auto a = rect->sample(p, u), b = moved.sample(m.apply(p), u);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (!a) continue;
        ++samples;
        EXPECT_NEAR(length(b->wi - r.rotate(a->wi)), 0.0f, 1e-5f);
        EXPECT_NEAR(b->pdf, a->pdf, 1e-4f * a->pdf);
        EXPECT_NEAR(moved.pdf(m.apply(p), b->wi), a->pdf, 1e-3f * a->pdf);
        float t;
        Rgb L;
        EXPECT_TRUE(moved.intersect(Ray{m.apply(p), b->wi}, &t, &L));
        // From the far side (above the light, looking down through it) nothing is emitted.
        Vec3 above = m.apply(Vec3(p.x, 2.0f, p.z));
        EXPECT_FALSE(moved.intersect(Ray{above, r.rotate(Vec3(0, -1, 0))}, &t, &L));
    }
    EXPECT_GT(samples, 900);
}

// An environment map moved by a rotation: the radiance from direction d is the original's from
// r⁻¹ d, and the sampled directions come rotated with unchanged pdfs.
TEST(MovedLight, RotatesAnEnvironmentMap) {
    auto map = std::make_shared<Image>(16, 8, 3);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) map->set_rgb(x, y, Rgb(float(x), float(y), 1.0f));
    auto env = std::make_shared<EnvironmentLight>(map, Rgb(1.0f));
    const Quat r = Quat::from_axis_angle(Vec3(0, 1, 0), 0.7f);
    const MovedLight moved(env, RigidMotion{r, Vec3(0.0f), Vec3(0.0f)});
    EXPECT_TRUE(moved.is_infinite());
    Pcg32 rng(3);
    for (int i = 0; i < 200; ++i) {
        Vec3 d = sample_uniform_sphere({rng.next_float(), rng.next_float()});
        EXPECT_EQ(moved.environment(r.rotate(d)), env->environment(d));
        Vec2 u(rng.next_float(), rng.next_float());
        auto a = moved.sample(Vec3(0.0f), u), b = env->sample(Vec3(0.0f), u);
        ASSERT_EQ(a.has_value(), b.has_value());
        if (!a) continue;
        EXPECT_NEAR(length(a->wi - r.rotate(b->wi)), 0.0f, 1e-5f);
        EXPECT_FLOAT_EQ(a->pdf, b->pdf);
    }
}
