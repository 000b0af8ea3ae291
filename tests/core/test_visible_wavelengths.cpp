// The visible-wavelength sampling of spectral rendering (core/sampled_wavelengths.h) against
// its pdf: a chi-square test of each of the four hero lanes over 47 bins of 10 nm, the
// expected counts from integrating visible_wavelength_pdf by Simpson's rule (so a sampler
// that inverts a different density than the pdf reports fails), and ∫ pdf = 1.
// Catches (docs/testing.md): a pdf normalised over another range, a sampler centred or scaled
// differently from its pdf, companions not spread over the CDF (u + k/4) and so not
// distributed by the pdf.
#include <gtest/gtest.h>

#include <vector>

#include "core/hash.h"
#include "core/sampled_wavelengths.h"
#include "support/chi2.h"

using namespace blanch;

namespace {

double simpson_pdf(double a, double b) {
    const int n = 64;  // even; the pdf is smooth on 10 nm
    double h = (b - a) / n, s = visible_wavelength_pdf(float(a)) + visible_wavelength_pdf(float(b));
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * visible_wavelength_pdf(float(a + i * h));
    return s * h / 3;
}

}  // namespace

TEST(VisibleWavelengths, PdfIntegratesToOne) {
    EXPECT_NEAR(simpson_pdf(kLambdaMinNm, kLambdaMaxNm), 1.0, 1e-5);
    EXPECT_EQ(visible_wavelength_pdf(359.0f), 0.0f);
    EXPECT_EQ(visible_wavelength_pdf(831.0f), 0.0f);
}

TEST(VisibleWavelengths, EveryLaneFollowsThePdfChiSquare) {
    const int bins = 47, n = 200000;
    const double bin_nm = (kLambdaMaxNm - kLambdaMinNm) / bins;
    std::vector<double> expected(bins);
    for (int b = 0; b < bins; ++b)
        expected[b] = n * simpson_pdf(kLambdaMinNm + b * bin_nm, kLambdaMinNm + (b + 1) * bin_nm);
    Pcg32 rng(0x5eed, 7);
    std::vector<std::vector<double>> observed(kSpectrumLanes, std::vector<double>(bins, 0));
    for (int s = 0; s < n; ++s) {
        SampledWavelengths w = sample_visible_wavelengths(rng.next_float());
        for (int i = 0; i < kSpectrumLanes; ++i) {
            int b = std::min(int((w.lambda_nm[i] - kLambdaMinNm) / bin_nm), bins - 1);
            ASSERT_GE(b, 0);
            observed[i][b] += 1;
            ASSERT_NEAR(w.pdf[i], visible_wavelength_pdf(w.lambda_nm[i]), 1e-5f * w.pdf[i]);
        }
    }
    const double alpha = blanch::test::sidak_alpha(0.01, kSpectrumLanes);
    for (int i = 0; i < kSpectrumLanes; ++i) {
        double chi2 = 0;
        for (int b = 0; b < bins; ++b) {
            double d = observed[i][b] - expected[b];
            chi2 += d * d / expected[b];
        }
        double p = blanch::test::chi2_p_value(chi2, bins - 1);
        EXPECT_GT(p, alpha) << "lane " << i << ": chi2 " << chi2 << " over " << bins - 1
                            << " degrees of freedom";
    }
}

TEST(VisibleWavelengths, LanesAreAQuarterOfTheCdfApart) {
    // The companions of u are the hero wavelengths of u + k/4.
    for (float u : {0.0f, 0.1f, 0.3f, 0.8f}) {
        SampledWavelengths w = sample_visible_wavelengths(u);
        for (int k = 1; k < kSpectrumLanes; ++k) {
            float uk = u + float(k) / kSpectrumLanes;
            EXPECT_FLOAT_EQ(w.lambda_nm[k], visible_wavelength(uk >= 1 ? uk - 1 : uk));
        }
    }
}
