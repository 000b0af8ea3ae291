// Fuzz target: fitting/model, model.json of a model folder. The input is model.json of a
// scratch folder that also holds valid 4x4 eigen.exr, mask.exr and base.exr, written once,
// so that a well-formed model.json goes on to the images and their sizes.
#include "core/image.h"
#include "fitting/model.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        const std::string d = blanch::fuzz::scratch().path().string();
        for (auto [name, channels] :
             {std::pair{"eigen.exr", 4}, {"mask.exr", 1}, {"base.exr", 3}}) {
            blanch::Image img(4, 4, channels);
            blanch::write_image(d + "/" + name, img);
        }
        return d;
    }();
    blanch::fuzz::scratch().write("model.json", data, size);
    return blanch::fuzz::run([&] { blanch::fitting::load_model(dir); });
}
