// Fuzz target: core/png_reader, the hand-written PNG decoder of the fit's photos (untrusted
// files). Any input: decoded, declined (nullopt, left to OpenImageIO) or refused with
// InputError. A decoded image must hold exactly width × height × channels samples.
#include <cstdlib>

#include "core/png_reader.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return blanch::fuzz::run([&] {
        std::optional<blanch::PngImage> png =
            blanch::decode_png(std::vector<uint8_t>(data, data + size), "fuzz.png");
        if (!png) return;
        const size_t n = png->bits == 8 ? png->u8.size() : png->u16.size();
        if (png->width <= 0 || png->height <= 0 || png->channels < 1 || png->channels > 4 ||
            n != png->sample_count())
            std::abort();
    });
}
