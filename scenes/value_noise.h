// Deterministic 3D value noise for the bake's procedural skin (scenes/bake.cpp) and relief
// (scenes/skin_relief.cpp): a hash of the integer lattice point (splitmix64's finaliser), blended
// with the quintic fade of Perlin 2002. No state: the same point gives the same bits everywhere.
#pragma once
#include <cmath>
#include <cstdint>

#include "core/vec.h"

namespace blanch {

inline uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

/// A value in [-1, 1) for the lattice point (i, j, k) and a seed.
inline float lattice(uint64_t seed, int64_t i, int64_t j, int64_t k) {
    uint64_t h = mix64(seed ^ mix64(uint64_t(i) ^ mix64(uint64_t(j) ^ mix64(uint64_t(k)))));
    return float(double(h >> 11) * (2.0 / 9007199254740992.0) - 1.0);
}

/// Smooth value noise in [-1, 1] with unit lattice spacing.
inline float value_noise(uint64_t seed, Vec3 p) {
    float fx = std::floor(p.x), fy = std::floor(p.y), fz = std::floor(p.z);
    auto fade = [](float t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    float u = fade(p.x - fx), v = fade(p.y - fy), w = fade(p.z - fz);
    int64_t i = int64_t(fx), j = int64_t(fy), k = int64_t(fz);
    float r = 0;
    for (int c = 0; c < 8; ++c) {
        int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
        float wt = (di ? u : 1 - u) * (dj ? v : 1 - v) * (dk ? w : 1 - w);
        r += wt * lattice(seed, i + di, j + dj, k + dk);
    }
    return r;
}

}  // namespace blanch
