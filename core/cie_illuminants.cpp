// CIE standard illuminants D65 (tabulated) and A (Planckian, by its defining formula).
//
// D65: CIE S 014-2/E:2006 and CIE 015:2004 Table T.1, relative spectral power at 5 nm from
// 360 to 830 nm (100 at 560 nm). Standard data published by the CIE for free use, carried
// here unchanged.
// A: CIE 015:2004 section 3.1, S_A(λ) = 100 (560/λ)^5 (e^(c2/(2848·560)) − 1) / (e^(c2/(2848·λ)) −
// 1), c2 = 1.435e7 nm·K, which is a Planckian radiator at 2856 K with today's c2.
#include "core/cie_illuminants.h"

#include <algorithm>
#include <cmath>

#include "core/cie_1931_observer.h"

namespace blanch {

namespace {

// D65 at 360, 365, ..., 830 nm.
constexpr float kD65[kCieSamples] = {
    46.638300f,   // 360 nm
    49.363700f,   // 365 nm
    52.089100f,   // 370 nm
    51.032300f,   // 375 nm
    49.975500f,   // 380 nm
    52.311800f,   // 385 nm
    54.648200f,   // 390 nm
    68.701500f,   // 395 nm
    82.754900f,   // 400 nm
    87.120400f,   // 405 nm
    91.486000f,   // 410 nm
    92.458900f,   // 415 nm
    93.431800f,   // 420 nm
    90.057000f,   // 425 nm
    86.682300f,   // 430 nm
    95.773600f,   // 435 nm
    104.865000f,  // 440 nm
    110.936000f,  // 445 nm
    117.008000f,  // 450 nm
    117.410000f,  // 455 nm
    117.812000f,  // 460 nm
    116.336000f,  // 465 nm
    114.861000f,  // 470 nm
    115.392000f,  // 475 nm
    115.923000f,  // 480 nm
    112.367000f,  // 485 nm
    108.811000f,  // 490 nm
    109.082000f,  // 495 nm
    109.354000f,  // 500 nm
    108.578000f,  // 505 nm
    107.802000f,  // 510 nm
    106.296000f,  // 515 nm
    104.790000f,  // 520 nm
    106.239000f,  // 525 nm
    107.689000f,  // 530 nm
    106.047000f,  // 535 nm
    104.405000f,  // 540 nm
    104.225000f,  // 545 nm
    104.046000f,  // 550 nm
    102.023000f,  // 555 nm
    100.000000f,  // 560 nm
    98.167100f,   // 565 nm
    96.334200f,   // 570 nm
    96.061100f,   // 575 nm
    95.788000f,   // 580 nm
    92.236800f,   // 585 nm
    88.685600f,   // 590 nm
    89.345900f,   // 595 nm
    90.006200f,   // 600 nm
    89.802600f,   // 605 nm
    89.599100f,   // 610 nm
    88.648900f,   // 615 nm
    87.698700f,   // 620 nm
    85.493600f,   // 625 nm
    83.288600f,   // 630 nm
    83.493900f,   // 635 nm
    83.699200f,   // 640 nm
    81.863000f,   // 645 nm
    80.026800f,   // 650 nm
    80.120700f,   // 655 nm
    80.214600f,   // 660 nm
    81.246200f,   // 665 nm
    82.277800f,   // 670 nm
    80.281000f,   // 675 nm
    78.284200f,   // 680 nm
    74.002700f,   // 685 nm
    69.721300f,   // 690 nm
    70.665200f,   // 695 nm
    71.609100f,   // 700 nm
    72.979000f,   // 705 nm
    74.349000f,   // 710 nm
    67.976500f,   // 715 nm
    61.604000f,   // 720 nm
    65.744800f,   // 725 nm
    69.885600f,   // 730 nm
    72.486300f,   // 735 nm
    75.087000f,   // 740 nm
    69.339800f,   // 745 nm
    63.592700f,   // 750 nm
    55.005400f,   // 755 nm
    46.418200f,   // 760 nm
    56.611800f,   // 765 nm
    66.805400f,   // 770 nm
    65.094100f,   // 775 nm
    63.382800f,   // 780 nm
    63.843400f,   // 785 nm
    64.304000f,   // 790 nm
    61.877900f,   // 795 nm
    59.451900f,   // 800 nm
    55.705400f,   // 805 nm
    51.959000f,   // 810 nm
    54.699800f,   // 815 nm
    57.440600f,   // 820 nm
    58.876500f,   // 825 nm
    60.312500f,   // 830 nm
};

/// ∫ ȳ dλ / ∫ S ȳ dλ on the observer's grid.
template <class Illuminant>
float unit_luminance_scale(Illuminant s) {
    double sum = 0;
    for (int i = 0; i < kCieSamples; ++i) {
        double w = (i == 0 || i == kCieSamples - 1) ? 0.5 : 1.0;
        sum += w * cie_1931_tabulated(i).y * s(kCieFirstNm + kCieStepNm * i);
    }
    return float(cie_1931_y_integral() / (sum * kCieStepNm));
}

}  // namespace

float cie_d65(float lambda_nm) {
    float x = (lambda_nm - kCieFirstNm) / kCieStepNm;
    if (!(x >= 0) || x > kCieSamples - 1) return 0;
    int i = std::min(int(x), kCieSamples - 2);
    float t = x - i;
    return kD65[i] * (1 - t) + kD65[i + 1] * t;
}

float cie_d65_tabulated(int i) {
    return kD65[i];
}

float cie_illuminant_a(float lambda_nm) {
    const double c2 = 1.435e7, t = 2848;
    double l = lambda_nm;
    return float(100 * std::pow(560 / l, 5) * std::expm1(c2 / (t * 560)) /
                 std::expm1(c2 / (t * l)));
}

float cie_d65_unit_luminance(float lambda_nm) {
    static const float scale = unit_luminance_scale(cie_d65);
    return cie_d65(lambda_nm) * scale;
}

float cie_illuminant_a_unit_luminance(float lambda_nm) {
    static const float scale = unit_luminance_scale(cie_illuminant_a);
    return cie_illuminant_a(lambda_nm) * scale;
}

}  // namespace blanch
