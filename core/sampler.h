// Padded Owen-scrambled Sobol sampler (pbrt-v4's PaddedSobolSampler idea; Burley 2020,
// "Practical Hash-based Owen Scrambling"). Each pair of dimensions is the 2D Sobol (0,2)-
// sequence (van der Corput + the second Sobol dimension, which need no direction table),
// with the sample index shuffled and the values Owen-scrambled by a hash of
// (pixel, dimension, seed). Samples are indexed by number, so an image is the same
// whatever the tile size or thread count.
#pragma once
#include <cstdint>

#include "core/hash.h"
#include "core/vec.h"

namespace blanch {

/// The second Sobol dimension with its bits reversed (generator = upper Pascal matrix mod 2,
/// column j reversed): scrambling works on reversed bits, so producing them reversed saves
/// two bit reversals per value.
inline uint32_t sobol_dimension1_reversed(uint32_t i) {
    uint32_t r = 0;
    for (uint32_t u = 1u; i; i >>= 1, u ^= u << 1)
        if (i & 1) r ^= u;
    return r;
}
inline uint32_t sobol_dimension1(uint32_t i) {
    return reverse_bits32(sobol_dimension1_reversed(i));
}

/// Laine-Karras style hash on a bit-reversed value: every bit is flipped depending only on the
/// bits below it, which is a nested uniform (Owen) scramble of the unreversed value, and a
/// bijection on the low k bits for every k.
inline uint32_t laine_karras_permutation(uint32_t v, uint32_t seed) {
    v ^= v * 0x3d20adeau;
    v += seed;
    v *= (seed >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return v;
}

/// Hash-based Owen scrambling of a 32-bit fixed-point value (Burley 2020).
inline uint32_t owen_scramble(uint32_t v, uint32_t seed) {
    return reverse_bits32(laine_karras_permutation(reverse_bits32(v), seed));
}

/// Kensler 2013 hash-based permutation of [0, n): element i of the permutation `seed`.
inline uint32_t permutation_element(uint32_t i, uint32_t n, uint32_t seed) {
    uint32_t w = n - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    do {
        i ^= seed;
        i *= 0xe170893du;
        i ^= seed >> 16;
        i ^= (i & w) >> 4;
        i ^= seed >> 8;
        i *= 0x0929eb3fu;
        i ^= seed >> 23;
        i ^= (i & w) >> 1;
        i *= 1 | seed >> 27;
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5;
    } while (i >= n);
    return (i + seed) % n;
}

/// Per-pixel, per-sample stream of well-stratified 1D and 2D values. A small value type:
/// start it with (pixel, sample index) and draw dimensions in a fixed order.
class Sampler {
  public:
    Sampler(uint32_t samples_per_pixel, uint32_t seed)
        : spp_(samples_per_pixel ? samples_per_pixel : 1), seed_(seed) {}

    /// Starts sample `sample_index` of pixel (px, py) at dimension `dimension` (0: the
    /// beginning; a caller that drew the camera dimensions earlier resumes after them).
    void start_pixel_sample(uint32_t px, uint32_t py, uint32_t sample_index,
                            uint32_t dimension = 0) {
        if (px != px_ || py != py_ || !pixel_hash_valid_) {
            px_ = px;
            py_ = py;
            pixel_hash_ = hash_ints(px, py, seed_);
            pixel_hash_valid_ = true;
        }
        index_ = sample_index;
        dim_ = dimension;
    }
    uint32_t dimension() const { return dim_; }
    float get_1d() {
        uint64_t h = dimension_hash();
        ++dim_;
        uint32_t i = shuffled_index(uint32_t(h));
        // van der Corput is reverse_bits(i): scramble i directly, reverse once.
        return to_unit_float(reverse_bits32(laine_karras_permutation(i, uint32_t(h >> 32))));
    }
    Vec2 get_2d() {
        uint64_t h = dimension_hash();
        dim_ += 2;
        uint32_t i = shuffled_index(uint32_t(h));
        uint64_t h2 = mix_bits(h);
        return {to_unit_float(reverse_bits32(laine_karras_permutation(i, uint32_t(h2)))),
                to_unit_float(reverse_bits32(
                    laine_karras_permutation(sobol_dimension1_reversed(i), uint32_t(h2 >> 32))))};
    }
    /// A 64-bit seed unique to (pixel, sample index, dimension, seed), for estimators that
    /// need an unbounded number of random numbers (the subsurface walk seeds a Pcg32).
    uint64_t get_seed() {
        uint64_t h = dimension_hash() ^ (uint64_t(index_) * 0xd6e8feb86659fd93ULL);
        ++dim_;
        return mix_bits(h);
    }
    uint32_t samples_per_pixel() const { return spp_; }

  private:
    /// The sample index shuffled within its block of spp samples (decorrelates dimension
    /// pairs). For power-of-two spp a nested scramble of the index bits (Burley 2020's
    /// shuffling) in which each bit's flip depends only on the bits above it, so the first
    /// 2^m samples map to an aligned block of 2^m Sobol indices: a pixel stopped early by
    /// adaptive or progressive sampling still has a stratified set. Otherwise Kensler's
    /// permutation.
    uint32_t shuffled_index(uint32_t seed) const {
        uint32_t block = index_ / spp_ * spp_, local = index_ % spp_;
        if ((spp_ & (spp_ - 1)) == 0) return block + (owen_scramble(local, seed) & (spp_ - 1));
        return block + permutation_element(local, spp_, seed);
    }
    /// One hash per pixel, one mix per dimension: the scrambles of (pixel, dimension, seed).
    uint64_t dimension_hash() const {
        return mix_bits(pixel_hash_ ^ (uint64_t(dim_ + 1) * 0x9e3779b97f4a7c15ULL));
    }
    uint32_t spp_, seed_;
    uint32_t px_ = 0, py_ = 0, index_ = 0, dim_ = 0;
    uint64_t pixel_hash_ = 0;
    bool pixel_hash_valid_ = false;
};

}  // namespace blanch
