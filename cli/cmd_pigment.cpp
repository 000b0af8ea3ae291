// `blanch pigment [--json OUT]`: the hemoglobin pigment σh predicted from skin physics
// (renders/pigment_prediction.h, docs/skin-physics.md), printed with its angles to the paper's
// σh and to the mean of the paper's three subjects.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/cie_1931_observer.h"
#include "core/error.h"
#include "core/progress.h"
#include "fitting/pigment.h"
#include "renders/pigment_prediction.h"

namespace blanch::cli {

namespace {

double parse_fraction(const std::string& text) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !(v >= 0 && v <= 1))
        throw UsageError("--blood-fraction " + text + ": expected a number in [0, 1]");
    return v;
}

nlohmann::json rgb_json(Rgb c) {
    return {c.x, c.y, c.z};
}

}  // namespace

int cmd_pigment(const Args& args) {
    PigmentPredictionSettings s;
    ChromophoreParams& p = s.params;
    std::string json_out;
    std::vector<std::string> fractions;
    int seed = 0;
    bool quiet = false;
    ArgParser ap(
        "pigment",
        "Predicts the hemoglobin pigment sigma_h from skin physics, with nothing fitted to the\n"
        "paper: a flat two-layer skin patch (epidermis with melanin over a dermis with blood;\n"
        "Prahl's hemoglobin spectra, published melanin, baseline and scattering fits) is\n"
        "rendered spectrally under D65 at several blood fractions by a Monte Carlo walk at\n"
        "every 5 nm; -ln of each patch's linear sRGB colour, centred on the most perfused one,\n"
        "gives sigma_h as its first principal direction (the paper's fit). Prints sigma_h and\n"
        "its angles to the paper's (0.19, 0.77, 0.61) and to the mean of its three subjects.\n"
        "Parameters and sources: docs/skin-physics.md.");
    ap.option("--json", "OUT", "also write sigma_h, the colours and the parameters as JSON",
              &json_out);
    ap.option("--blood-fraction", "F",
              "a dermal blood volume fraction (repeat; default 0.001 0.003 0.005 0.007 0.009)",
              &fractions);
    ap.option("--saturation", "S", "oxygen saturation of the blood (default 0.8)",
              &p.oxygen_saturation);
    ap.option("--melanin", "F", "melanosome volume fraction of the epidermis (default 0.013)",
              &p.melanin_fraction);
    ap.option("--epidermis-mm", "D", "epidermis thickness (default 0.1)", &p.epidermis_mm);
    ap.option("--photons", "N", "photons per wavelength (default 20000)",
              &s.photons_per_wavelength);
    ap.option("--seed", "N", "random seed (default 0)", &seed);
    ap.flag("-q,--quiet", "print only sigma_h and the two angles", &quiet);
    if (!ap.parse(args)) return 0;
    if (!fractions.empty()) {
        s.blood_fractions.clear();
        for (const std::string& f : fractions) s.blood_fractions.push_back(parse_fraction(f));
    }
    if (s.blood_fractions.size() < 2)
        throw UsageError("--blood-fraction: give at least two (sigma_h is their change)");
    if (!(p.oxygen_saturation >= 0 && p.oxygen_saturation <= 1))
        throw UsageError("--saturation: expected a number in [0, 1]");
    if (!(p.melanin_fraction >= 0 && p.melanin_fraction <= 1))
        throw UsageError("--melanin: expected a number in [0, 1]");
    if (!(p.epidermis_mm >= 0)) throw UsageError("--epidermis-mm: expected a number >= 0");
    if (s.photons_per_wavelength < 1) throw UsageError("--photons: expected at least 1");
    s.seed = uint32_t(seed);

    PigmentPrediction r;
    {
        Progress progress("pigment", kCieSamples, "wavelengths", quiet);
        r = predict_pigment(s, [&](int, int) { progress.advance(1, 1); });
        progress.finish();
    }
    const double to_paper = fitting::angle_degrees(r.sigma_h, paper_sigma_h());
    const double to_mean = fitting::angle_degrees(r.sigma_h, paper_subject_mean_sigma_h());
    if (!quiet)
        for (size_t i = 0; i < s.blood_fractions.size(); ++i)
            std::printf("blood %.4f: linear sRGB (%.4f, %.4f, %.4f), -ln (%.4f, %.4f, %.4f)\n",
                        s.blood_fractions[i], r.colours[i].x, r.colours[i].y, r.colours[i].z,
                        r.absorbance[i].x, r.absorbance[i].y, r.absorbance[i].z);
    std::printf("sigma_h (%.4f, %.4f, %.4f)\n", r.sigma_h.x, r.sigma_h.y, r.sigma_h.z);
    std::printf("angle to the paper's sigma_h (0.19, 0.77, 0.61): %.2f deg\n", to_paper);
    std::printf("angle to the mean of the paper's three subjects: %.2f deg\n", to_mean);
    if (!quiet)
        std::printf(
            "variance explained: %.5f; from sRGB-encoded colours: (%.4f, %.4f, %.4f), %.2f deg "
            "to the paper's\n",
            r.variance_explained, r.sigma_h_encoded.x, r.sigma_h_encoded.y, r.sigma_h_encoded.z,
            fitting::angle_degrees(r.sigma_h_encoded, paper_sigma_h()));
    if (!json_out.empty()) {
        nlohmann::json j;
        j["sigma_h"] = rgb_json(r.sigma_h);
        j["angle_to_paper_deg"] = to_paper;
        j["angle_to_subject_mean_deg"] = to_mean;
        j["variance_explained"] = r.variance_explained;
        j["sigma_h_from_encoded_srgb"] = rgb_json(r.sigma_h_encoded);
        j["blood_fractions"] = s.blood_fractions;
        for (size_t i = 0; i < r.colours.size(); ++i) {
            j["linear_srgb"].push_back(rgb_json(r.colours[i]));
            j["absorbance"].push_back(rgb_json(r.absorbance[i]));
        }
        j["parameters"] = {{"melanin_fraction", p.melanin_fraction},
                           {"eumelanin_share", p.eumelanin_share},
                           {"oxygen_saturation", p.oxygen_saturation},
                           {"hemoglobin_g_per_l", p.hemoglobin_g_per_l},
                           {"epidermis_mm", p.epidermis_mm},
                           {"ior", p.ior},
                           {"photons_per_wavelength", s.photons_per_wavelength},
                           {"seed", seed},
                           {"illuminant", "D65"},
                           {"sources", "docs/skin-physics.md"}};
        write_text_file(json_out, j.dump(2) + "\n");
        if (!quiet) std::printf("wrote %s\n", json_out.c_str());
    }
    return 0;
}

}  // namespace blanch::cli
