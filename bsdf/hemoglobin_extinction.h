// Molar extinction ε(λ) of oxy- and deoxy-hemoglobin (cm⁻¹/M, decadic), Prahl's tabulation at
// 2 nm (bsdf/hemoglobin_extinction.cpp gives source and licence), linearly interpolated and
// held at the ends outside 360–830 nm. Whole blood's absorption coefficient follows from it
// (bsdf/skin_chromophores.h).
#pragma once

namespace blanch {

struct HemoglobinExtinction {
    double oxy_per_cm_molar = 0;    // HbO2
    double deoxy_per_cm_molar = 0;  // Hb
};

HemoglobinExtinction hemoglobin_molar_extinction(double lambda_nm);

}  // namespace blanch
