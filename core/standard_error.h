// The standard error of a Monte Carlo mean from running sums: √((E[x²] − E[x]²) / n), per
// channel, clamped at zero where rounding makes the variance slightly negative.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.h"

namespace blanch {

inline Rgb standard_error(Rgb sum, Rgb sum_sq, float n) {
    if (!(n > 1)) return Rgb(0.0f);
    Rgb out;
    for (int c = 0; c < 3; ++c) {
        float mean = sum[c] / n;
        out[c] = std::sqrt(std::max(0.0f, sum_sq[c] / n - mean * mean) / n);
    }
    return out;
}

}  // namespace blanch
