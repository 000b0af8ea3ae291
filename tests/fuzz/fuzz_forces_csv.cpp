// Fuzz target: fitting/example_set's forces.csv (image,force_n[,cop_x,cop_y]). The input is
// forces.csv of a scratch example set whose folder also holds two empty images, ex00.png
// and ex01.png, so that rows naming them get past the existence check to the forces.
#include "fitting/example_set.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const blanch::fuzz::ScratchDir& s = blanch::fuzz::scratch();
        s.write("ex00.png", nullptr, 0);
        s.write("ex01.png", nullptr, 0);
        return s.path().string();
    }();
    blanch::fuzz::scratch().write("forces.csv", data, size);
    return blanch::fuzz::run(
        [&] { blanch::fitting::read_example_set(dir, blanch::fitting::ForceSource::Csv); });
}
