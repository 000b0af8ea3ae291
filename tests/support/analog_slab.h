// Brute-force slab transport for tests that need a reference independent of the random walk
// (tests/renders/test_random_walk.cpp, tests/bsdf/test_slab_calibration.cpp).
#pragma once
#include <cmath>
#include <cstdint>

#include "core/hash.h"

namespace blanch::testing {

// Brute-force reference for an index-matched, laterally infinite, homogeneous isotropic slab
// of optical thickness tau = σt h and single-scattering albedo a, lit diffusely from above:
// analog Monte Carlo in the depth coordinate alone (no mesh, no guiding, no MIS, no
// roulette: free flights −ln(u)/σt, scatter with probability a, absorb otherwise).
// Returns the reflected and transmitted fractions and their standard errors.
struct SlabReference {
    double R, T, sd_R, sd_T;
};
inline SlabReference analog_slab(double tau, double a, int n, uint64_t seed) {
    Pcg32 rng(seed);
    int reflected = 0, transmitted = 0;
    for (int i = 0; i < n; ++i) {
        double z = 0;                                           // optical depth below the top face
        double mu = std::sqrt(1.0 - double(rng.next_float()));  // cosine-weighted, downward
        for (;;) {
            z += mu * -std::log(1.0 - double(rng.next_float()));
            if (z <= 0) {
                ++reflected;
                break;
            }
            if (z >= tau) {
                ++transmitted;
                break;
            }
            if (double(rng.next_float()) >= a) break;  // absorbed
            mu = 2 * double(rng.next_float()) - 1;     // isotropic: μ uniform on [−1, 1]
        }
    }
    double R = double(reflected) / n, T = double(transmitted) / n;
    return {R, T, std::sqrt(R * (1 - R) / n), std::sqrt(T * (1 - T) / n)};
}

}  // namespace blanch::testing
