// The sampler: stratification of every 2D dimension pair ((0,2)-net property survives the
// scrambling and shuffling), uniformity of 1D values, decorrelation between pixels and
// dimensions, and determinism.
#include <gtest/gtest.h>

#include <set>

#include "core/hash.h"
#include "core/sampler.h"

using namespace blanch;

TEST(Sampler, BitReversalAndSobolDimensionOneAreExact) {
    EXPECT_EQ(reverse_bits32(1u), 0x80000000u);
    EXPECT_EQ(reverse_bits32(0x12345678u), 0x1E6A2C48u);
    // Sobol dimension 1 of indices 0..3: 0, 1/2, 3/4, 1/4.
    EXPECT_EQ(sobol_dimension1(0), 0u);
    EXPECT_EQ(sobol_dimension1(1), 0x80000000u);
    EXPECT_EQ(sobol_dimension1(2), 0xC0000000u);
    EXPECT_EQ(sobol_dimension1(3), 0x40000000u);
}

// 64 samples of a (0,2)-sequence put exactly one point in every elementary interval of
// area 1/64: 64x1, 32x2, ..., 1x64 boxes. Owen scrambling and index shuffling within the
// block must preserve that.
TEST(Sampler, EveryDimensionPairIsA02Net) {
    const uint32_t spp = 64;
    for (uint32_t seed : {0u, 7u}) {
        Sampler s(spp, seed);
        for (int pair = 0; pair < 6; ++pair) {
            std::vector<Vec2> pts;
            for (uint32_t i = 0; i < spp; ++i) {
                s.start_pixel_sample(3, 5, i);
                for (int k = 0; k < pair; ++k) s.get_2d();
                pts.push_back(s.get_2d());
            }
            for (int lx = 0; lx <= 6; ++lx) {
                int nx = 1 << lx, ny = 64 / nx;
                std::set<int> cells;
                for (Vec2 p : pts) cells.insert(int(p.x * nx) * ny + int(p.y * ny));
                EXPECT_EQ(cells.size(), 64u) << "pair " << pair << " boxes " << nx << "x" << ny;
            }
        }
    }
}

// Adaptive and progressive rendering stop a pixel after a power-of-two prefix of its samples
// (16, 32, ...) of a larger budget: every such prefix must itself be a (0,m,2)-net, which
// holds only if the index shuffle maps the prefix to an aligned block of Sobol indices
// (Burley 2020's nested scramble of the index, high bits deciding the low bits' flips).
TEST(Sampler, PowerOfTwoPrefixesOfTheBudgetAreNets) {
    const uint32_t spp = 256;
    for (uint32_t seed : {1u, 9u}) {
        Sampler s(spp, seed);
        for (uint32_t prefix : {4u, 16u, 64u}) {
            int m = 0;
            while ((1u << m) < prefix) ++m;
            for (int pair = 0; pair < 4; ++pair) {
                std::vector<Vec2> pts;
                for (uint32_t i = 0; i < prefix; ++i) {
                    s.start_pixel_sample(11, 2, i);
                    for (int k = 0; k < pair; ++k) s.get_2d();
                    pts.push_back(s.get_2d());
                }
                for (int lx = 0; lx <= m; ++lx) {
                    int nx = 1 << lx, ny = int(prefix) / nx;
                    std::set<int> cells;
                    for (Vec2 p : pts) cells.insert(int(p.x * nx) * ny + int(p.y * ny));
                    EXPECT_EQ(cells.size(), prefix)
                        << "prefix " << prefix << " pair " << pair << " boxes " << nx << "x" << ny;
                }
            }
        }
    }
}

TEST(Sampler, OneDimensionalValuesAreStratifiedForNonPowerOfTwoCounts) {
    const uint32_t spp = 48;
    Sampler s(spp, 1);
    std::vector<int> bins(48, 0);
    for (uint32_t i = 0; i < spp; ++i) {
        s.start_pixel_sample(0, 0, i);
        bins[size_t(s.get_1d() * 48)]++;
    }
    // Kensler-shuffled van der Corput: at most 2 per bin of 1/48 (a (0,1)-sequence prefix).
    for (int b : bins) EXPECT_LE(b, 2);
}

TEST(Sampler, PixelsAndDimensionsAreDecorrelated) {
    Sampler a(16, 0), b(16, 0);
    a.start_pixel_sample(10, 10, 0);
    b.start_pixel_sample(11, 10, 0);
    EXPECT_NE(a.get_1d(), b.get_1d());
    // Correlation between two 1D dimensions across many pixels is near zero.
    double sxy = 0, sx = 0, sy = 0, sxx = 0, syy = 0;
    int n = 0;
    for (uint32_t px = 0; px < 64; ++px)
        for (uint32_t i = 0; i < 16; ++i) {
            a.start_pixel_sample(px, 0, i);
            double x = a.get_1d(), y = a.get_1d();
            sx += x;
            sy += y;
            sxy += x * y;
            sxx += x * x;
            syy += y * y;
            ++n;
        }
    double cov = sxy / n - (sx / n) * (sy / n);
    double r = cov / std::sqrt((sxx / n - (sx / n) * (sx / n)) * (syy / n - (sy / n) * (sy / n)));
    EXPECT_LT(std::abs(r), 0.1);
}

TEST(Sampler, SameInputsGiveSameValues) {
    Sampler a(32, 9), b(32, 9);
    a.start_pixel_sample(4, 2, 17);
    b.start_pixel_sample(4, 2, 17);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(a.get_1d(), b.get_1d());
    Vec2 p = a.get_2d(), q = b.get_2d();
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(a.get_seed(), b.get_seed());
}
