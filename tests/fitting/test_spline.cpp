// Polyharmonic spline (paper eq. 6 with affine term): exact at the examples, C1 and tame
// between them, linear data reproduced exactly, end values held outside the range.
#include <gtest/gtest.h>

#include <cmath>

#include "fitting/spline.h"

using blanch::fitting::PolyharmonicSpline;

namespace {

const std::vector<double> kForces = {0, 0.41, 1.15, 2.12, 3.26, 4.55, 5.99, 7.55, 9.22, 11};

std::vector<double> saturating(double scale) {
    std::vector<double> y;
    for (double f : kForces)
        y.push_back(f == 0 ? 0.0 : scale * (1 - std::exp(-f / 2.5)) + 0.1 * std::sin(f));
    return y;
}

}  // namespace

TEST(Spline, KernelIsZeroAtZeroAndRSquaredLogR) {
    EXPECT_EQ(blanch::fitting::polyharmonic_kernel(0.0), 0.0);
    EXPECT_NEAR(blanch::fitting::polyharmonic_kernel(2.0), 4.0 * std::log(2.0), 1e-15);
    EXPECT_LT(blanch::fitting::polyharmonic_kernel(0.5), 0.0);
}

TEST(Spline, ReproducesEveryExampleExactly) {
    std::vector<double> y = saturating(-3.0);
    PolyharmonicSpline s = PolyharmonicSpline::fit(kForces, y);
    for (size_t i = 0; i < kForces.size(); ++i) {
        EXPECT_NEAR(s.evaluate_unclamped(kForces[i]), y[i], 1e-10) << "at " << kForces[i] << " N";
        EXPECT_NEAR(s(kForces[i]), y[i], 1e-10);
    }
    EXPECT_EQ(s(kForces.front()), 0.0);  // the reference: exactly zero
    EXPECT_EQ(s(kForces.back()), y.back());
}

TEST(Spline, UnsortedCentresGiveTheSameSpline) {
    std::vector<double> y = saturating(2.0);
    std::vector<double> xs(kForces.rbegin(), kForces.rend()), ys(y.rbegin(), y.rend());
    PolyharmonicSpline a = PolyharmonicSpline::fit(kForces, y), b = PolyharmonicSpline::fit(xs, ys);
    for (double f = 0; f <= 11; f += 0.37) EXPECT_NEAR(a(f), b(f), 1e-10);
}

TEST(Spline, SmoothBetweenExamples) {
    std::vector<double> y = saturating(-3.0);
    PolyharmonicSpline s = PolyharmonicSpline::fit(kForces, y);
    double lo = *std::min_element(y.begin(), y.end()), hi = *std::max_element(y.begin(), y.end());
    double range = hi - lo;
    // No wild overshoot between neighbours, and the slope is continuous through each centre
    // (r² ln r is C1 at r = 0).
    for (size_t i = 0; i + 1 < kForces.size(); ++i) {
        double a = std::min(y[i], y[i + 1]), b = std::max(y[i], y[i + 1]);
        for (int k = 1; k < 50; ++k) {
            double f = kForces[i] + (kForces[i + 1] - kForces[i]) * k / 50.0;
            double v = s(f);
            EXPECT_GT(v, a - 0.1 * range) << f;
            EXPECT_LT(v, b + 0.1 * range) << f;
        }
    }
    const double h = 1e-6;
    for (size_t i = 1; i + 1 < kForces.size(); ++i) {
        double x = kForces[i];
        double left = (s.evaluate_unclamped(x) - s.evaluate_unclamped(x - h)) / h;
        double right = (s.evaluate_unclamped(x + h) - s.evaluate_unclamped(x)) / h;
        EXPECT_NEAR(left, right, 1e-3 * (1 + std::abs(left))) << "kink at " << x << " N";
    }
}

TEST(Spline, AffineDataIsReproducedEverywhere) {
    std::vector<double> y;
    for (double f : kForces) y.push_back(0.5 - 0.25 * f);
    PolyharmonicSpline s = PolyharmonicSpline::fit(kForces, y);
    for (double f = 0; f <= 11; f += 0.1) EXPECT_NEAR(s(f), 0.5 - 0.25 * f, 1e-9);
    for (double w : s.weights) EXPECT_NEAR(w, 0.0, 1e-9);
}

TEST(Spline, HoldsEndValuesOutsideTheForces) {
    std::vector<double> y = saturating(1.0);
    PolyharmonicSpline s = PolyharmonicSpline::fit(kForces, y);
    EXPECT_EQ(s(-5.0), y.front());
    EXPECT_EQ(s(11.5), y.back());
    EXPECT_EQ(s(1e9), y.back());
    EXPECT_EQ(s(std::nan("")), y.front());
}

TEST(Spline, RefusesRepeatedOrTooFewCentres) {
    EXPECT_THROW(PolyharmonicSpline::fit({1.0}, {2.0}), std::invalid_argument);
    EXPECT_THROW(PolyharmonicSpline::fit({0.0, 1.0, 1.0}, {0, 1, 2}), std::invalid_argument);
}

// An independent reference: three centres x = 0, 1, 3 solved by hand. The side conditions
// Σw = 0 and Σw·x = 0 leave w = c (2, −3, 1). With φ(1) = 0, φ(2) = 4 ln 2, φ(3) = 9 ln 3 the
// three interpolation equations are
//   y0 = 9c ln 3 + a,   y1 = 4c ln 2 + a + b,   y2 = c (18 ln 3 − 12 ln 2) + a + 3b,
// whence c = (2 y0 − 3 y1 + y2) / (12 ln(27/4)), a = y0 − 9c ln 3, b = y1 − y0 − c (4 ln 2 −
// 9 ln 3), and between the centres y(2) = 8c ln 2 + a + 2b. The centres are given unsorted.
// Catches: a wrong kernel (r ln r, log10, r² ln r²), a missing or wrong side condition
// (e.g. Σw·x² in place of Σw·x), an affine term dropped, weights returned in input order
// instead of sorted centre order.
TEST(Spline, MatchesAHandSolvedThreePointSystem) {
    const double y0 = 0.2, y1 = -1.0, y2 = -1.6;
    PolyharmonicSpline s = PolyharmonicSpline::fit({3.0, 0.0, 1.0}, {y2, y0, y1});
    const double l2 = std::log(2.0), l3 = std::log(3.0);
    const double c = (2 * y0 - 3 * y1 + y2) / (12 * std::log(27.0 / 4.0));
    const double a = y0 - 9 * c * l3, b = y1 - y0 - c * (4 * l2 - 9 * l3);
    ASSERT_EQ(s.centres, (std::vector<double>{0.0, 1.0, 3.0}));
    ASSERT_EQ(s.weights.size(), 3u);
    EXPECT_NEAR(s.weights[0], 2 * c, 1e-12);
    EXPECT_NEAR(s.weights[1], -3 * c, 1e-12);
    EXPECT_NEAR(s.weights[2], c, 1e-12);
    EXPECT_NEAR(s.a, a, 1e-12);
    EXPECT_NEAR(s.b, b, 1e-12);
    // The side conditions, on the fitted weights themselves.
    double sum_w = 0, sum_wx = 0;
    for (size_t j = 0; j < 3; ++j) {
        sum_w += s.weights[j];
        sum_wx += s.weights[j] * s.centres[j];
    }
    EXPECT_NEAR(sum_w, 0.0, 1e-12);
    EXPECT_NEAR(sum_wx, 0.0, 1e-12);
    // Exact at the centres, and the hand-computed value between them.
    EXPECT_NEAR(s(0.0), y0, 1e-12);
    EXPECT_NEAR(s.evaluate_unclamped(1.0), y1, 1e-12);
    EXPECT_NEAR(s.evaluate_unclamped(3.0), y2, 1e-12);
    EXPECT_NEAR(s(2.0), 8 * c * l2 + a + 2 * b, 1e-12);
}
