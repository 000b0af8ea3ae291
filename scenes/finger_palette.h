// The one colour per finger that every picture uses (grip.png and pull.png of `blanch
// simulate`, forces.png and coefficients.png of `blanch trace`, contact sheets' overlays):
// Tableau-10 hues, indexed like kFingerNames (scenes/fingers.h).
#pragma once
#include <array>
#include <cstddef>

#include "core/vec.h"

namespace blanch {

inline constexpr std::array<Rgb, 5> kFingerPalette = {
    Rgb{0.58f, 0.40f, 0.74f},  // thumb: purple
    Rgb{0.84f, 0.15f, 0.16f},  // index: red
    Rgb{0.12f, 0.47f, 0.71f},  // middle: blue
    Rgb{0.17f, 0.63f, 0.17f},  // ring: green
    Rgb{1.00f, 0.50f, 0.05f},  // pinky: orange
};

/// The colour of finger f (0 thumb ... 4 pinky); grey for an index out of range.
inline Rgb finger_colour(size_t f) {
    return f < kFingerPalette.size() ? kFingerPalette[f] : Rgb{0.5f, 0.5f, 0.5f};
}

}  // namespace blanch
