// The asymmetric viscosity filter on PCA coordinates: a step up from rest follows
// y*(1 − exp(−t/τ_blanch)) and a step down to rest y₀ exp(−t/τ_refill), at every record and
// at any record rate; refill is slower than blanching; a step between two pressed states is
// one exponential too (the state moves on the straight line between them with one τ), even
// where the coefficient vector's norm falls on the way to a target that blanches more.
#include <gtest/gtest.h>

#include <cmath>

#include "scenes/coefficient_filter.h"

using namespace blanch;

namespace {

/// Records at `rate_hz` over `duration_s`: the targets are `before` at t = 0 and `after` from
/// the first step on (finger 2, the middle).
std::vector<FingerModelCoefficients> step(double rate_hz, double duration_s,
                                          const std::array<double, kComponents>& before,
                                          const std::array<double, kComponents>& after,
                                          std::vector<double>* times) {
    std::vector<FingerModelCoefficients> targets;
    int n = int(std::lround(duration_s * rate_hz));
    for (int i = 0; i <= n; ++i) {
        FingerModelCoefficients t{};
        t[2] = i == 0 ? before : after;
        targets.push_back(t);
        times->push_back(i / rate_hz);
    }
    return targets;
}

const std::array<double, kComponents> kPressed = {2.5, -0.6, 0.2, 0.05};

}  // namespace

TEST(CoefficientFilter, StepUpIsTheBlanchingExponentialAtAnyRate) {
    for (double rate : {100.0, 1000.0, 37.0}) {
        std::vector<double> t;
        auto targets = step(rate, 2.0, {}, kPressed, &t);
        auto y = filter_coefficients(targets, t);
        for (size_t i = 0; i < t.size(); ++i)
            for (int k = 0; k < kComponents; ++k) {
                double expected = kPressed[k] * (1 - std::exp(-t[i] / kTauBlanchS));
                EXPECT_NEAR(y[i][2][k], expected, 1e-12) << rate << " Hz, t = " << t[i];
            }
        EXPECT_EQ(y.back()[1], (std::array<double, kComponents>{}));  // other fingers at rest
    }
}

TEST(CoefficientFilter, StepDownIsTheRefillExponentialAtAnyRate) {
    for (double rate : {100.0, 1000.0, 37.0}) {
        std::vector<double> t;
        auto targets = step(rate, 3.0, kPressed, {}, &t);
        auto y = filter_coefficients(targets, t);
        for (size_t i = 0; i < t.size(); ++i)
            for (int k = 0; k < kComponents; ++k) {
                double expected = kPressed[k] * std::exp(-t[i] / kTauRefillS);
                EXPECT_NEAR(y[i][2][k], expected, 1e-12) << rate << " Hz, t = " << t[i];
            }
    }
}

// The default filter's behaviour against the two physical facts it encodes, measured on its
// output: at 100 Hz one record of a step from rest moves 5 % of the way (the paper's blend
// y_t = 0.95 y_(t-1) + 0.05 x_t), and a released finger is back within e^-3 (5 %) of rest
// after the capillary refill time, 2 s, to the record; blanching is faster than refill.
TEST(CoefficientFilter, DefaultFilterBlendsFivePercentPerRecordAndRefillsInTwoSeconds) {
    std::vector<double> t;
    auto up = filter_coefficients(step(100.0, 1.0, {}, kPressed, &t), t);
    for (int k = 0; k < kComponents; ++k)
        EXPECT_NEAR(up[1][2][k] / kPressed[k], 0.05, 2e-4) << "component " << k;
    auto first_within = [&](const std::vector<FingerModelCoefficients>& y, double target_share,
                            const std::array<double, kComponents>& to) {
        for (size_t i = 0; i < t.size(); ++i)
            if (std::abs(y[i][2][0] - to[0]) <= target_share * std::abs(kPressed[0])) return t[i];
        return -1.0;
    };
    const double blanched_s = first_within(up, std::exp(-3.0), kPressed);
    t.clear();
    auto down = filter_coefficients(step(100.0, 3.0, kPressed, {}, &t), t);
    const double refilled_s = first_within(down, std::exp(-3.0), {});
    EXPECT_NEAR(refilled_s, 2.0, 0.015);  // within one 10 ms record
    EXPECT_GT(blanched_s, 0.0);
    EXPECT_LT(blanched_s, 0.5 * refilled_s) << blanched_s << " s against " << refilled_s << " s";
    // Custom settings are used as given.
    CoefficientFilterSettings s{0.1, 1.0};
    auto faster = coefficient_filter_step({}, kPressed, 0.1, s);
    EXPECT_NEAR(faster[0], kPressed[0] * (1 - std::exp(-1.0)), 1e-12);
    auto slower = coefficient_filter_step(kPressed, {}, 0.1, s);
    EXPECT_NEAR(slower[0], kPressed[0] * std::exp(-0.1), 1e-12);
}

namespace {

/// Checks that the middle finger's filtered coefficients are after + (before − after)
/// exp(−t/τ) at every record, at several rates.
void expect_one_exponential(const std::array<double, kComponents>& before,
                            const std::array<double, kComponents>& after, double tau_s) {
    for (double rate : {100.0, 37.0}) {
        std::vector<double> t;
        auto y = filter_coefficients(step(rate, 2.0, before, after, &t), t);
        for (size_t i = 0; i < t.size(); ++i)
            for (int k = 0; k < kComponents; ++k) {
                double expected = after[k] + (before[k] - after[k]) * std::exp(-t[i] / tau_s);
                EXPECT_NEAR(y[i][2][k], expected, 1e-12)
                    << rate << " Hz, t = " << t[i] << ", component " << k;
            }
    }
}

}  // namespace

TEST(CoefficientFilter, EveryStepBetweenPressedStatesIsOneExponential) {
    // Harder in the same pattern: blanching; lighter: refill.
    std::array<double, kComponents> lighter{}, harder{};
    for (int k = 0; k < kComponents; ++k)
        lighter[k] = 0.4 * kPressed[k], harder[k] = 1.6 * kPressed[k];
    expect_one_exponential(kPressed, harder, kTauBlanchS);
    expect_one_exponential(kPressed, lighter, kTauRefillS);
    // From mostly the second pattern (say, the sides whitened) to mostly the first (the distal
    // nail bed) with a smaller norm: the change to come still carries Δq further out along the
    // target's pattern, so it blanches, with one τ all the way (comparing the norms started it
    // as refill and switched to blanching midway, a kink in every component).
    const std::array<double, kComponents> side = {0.5, 2.4, 0.0, 0.0},
                                          distal = {2.0, 0.3, 0.1, 0.0};
    double n_side = 0, n_distal = 0;
    for (int k = 0; k < kComponents; ++k)
        n_side += side[k] * side[k], n_distal += distal[k] * distal[k];
    ASSERT_LT(n_distal, n_side);
    expect_one_exponential(side, distal, kTauBlanchS);
}
