// Tristimulus values by quadrature, independent of the renderer's sampled estimator and of the
// Jakob–Hanika fit's 5 nm sums: X = ∫ S x̄ dλ / ∫ ȳ dλ (and Y, Z) by the trapezoid rule at
// 1 nm over 360–830 nm, on the observer's linear interpolation.
#pragma once
#include "core/cie_1931_observer.h"
#include "core/vec.h"

namespace blanch::test {

template <class Spectrum>
Vec3 xyz_by_quadrature(Spectrum s) {
    double x = 0, y = 0, z = 0, ybar = 0;
    for (int l = 360; l <= 830; ++l) {
        double w = (l == 360 || l == 830) ? 0.5 : 1.0;
        Vec3 c = cie_1931_xyz(float(l));
        double v = s(float(l));
        x += w * v * c.x;
        y += w * v * c.y;
        z += w * v * c.z;
        ybar += w * c.y;
    }
    return {float(x / ybar), float(y / ybar), float(z / ybar)};
}

}  // namespace blanch::test
