// Build-time generator of the RGB → spectrum table (Jakob & Hanika 2019; the fits are in
// core/rgb_to_spectrum_fit.h): `rgb_to_spectrum_table RES OUT.cpp` writes a C++ source with
// the z nodes and the 3 × RES³ coefficient triples that core/rgb_to_spectrum.cpp interpolates.
// CMake runs it when the fit's sources change (core/CMakeLists.txt).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>

#include "core/rgb_to_spectrum_fit.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::cerr << "usage: rgb_to_spectrum_table RES OUT.cpp\n";
        return 2;
    }
    int res = std::atoi(argv[1]);
    if (res < 3 || res > 128) {
        std::cerr << "rgb_to_spectrum_table: RES must be in 3..128\n";
        return 2;
    }
    const std::string out = argv[2], tmp = out + ".tmp";
    blanch::RgbToSpectrumTableData t = blanch::build_rgb_to_spectrum_table(res);
    {
        std::ofstream f(tmp);
        f << "// Generated at build time by core/generator/rgb_to_spectrum_table_main.cpp: the\n"
          << "// Jakob & Hanika 2019 sigmoid-polynomial coefficients over the linear sRGB cube\n"
          << "// (core/rgb_to_spectrum_fit.h). Largest fit residual: " << t.worst_residual
          << ".\n#include \"core/rgb_to_spectrum_table.h\"\n\nnamespace blanch {\n\n"
          << "const int kRgbToSpectrumResolution = " << res << ";\n"
          << "const float kRgbToSpectrumZNodes[] = {\n";
        f << std::scientific << std::setprecision(8);
        for (float z : t.z_nodes) f << "    " << z << "f,\n";
        f << "};\nconst float kRgbToSpectrumCoefficients[] = {\n";
        for (size_t i = 0; i < t.coefficients.size(); i += 3)
            f << "    " << t.coefficients[i] << "f, " << t.coefficients[i + 1] << "f, "
              << t.coefficients[i + 2] << "f,\n";
        f << "};\n\n}  // namespace blanch\n";
        if (!f) {
            std::cerr << "rgb_to_spectrum_table: cannot write " << tmp << "\n";
            return 1;
        }
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0) {
        std::cerr << "rgb_to_spectrum_table: cannot rename " << tmp << "\n";
        return 1;
    }
    std::cout << "rgb_to_spectrum_table: " << res << "^3 x 3 fits, largest residual "
              << t.worst_residual << "\n";
    return 0;
}
