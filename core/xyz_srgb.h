// CIE XYZ ↔ linear sRGB (IEC 61966-2-1:1999): Rec. 709 primaries, D65 white, the matrices
// as the standard prints them (four decimals). D65's XYZ with Y = 1 maps to (1, 1, 1) within
// 1e-4.
#pragma once
#include "core/vec.h"

namespace blanch {

constexpr Rgb xyz_to_linear_srgb(Vec3 xyz) {
    return {3.2406f * xyz.x - 1.5372f * xyz.y - 0.4986f * xyz.z,
            -0.9689f * xyz.x + 1.8758f * xyz.y + 0.0415f * xyz.z,
            0.0557f * xyz.x - 0.2040f * xyz.y + 1.0570f * xyz.z};
}

constexpr Vec3 linear_srgb_to_xyz(Rgb c) {
    return {0.4124f * c.x + 0.3576f * c.y + 0.1805f * c.z,
            0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z,
            0.0193f * c.x + 0.1192f * c.y + 0.9505f * c.z};
}

}  // namespace blanch
