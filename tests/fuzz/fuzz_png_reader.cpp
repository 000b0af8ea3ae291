// Fuzz target: core/png_reader, the hand-written PNG decoder of the fit's photos (untrusted
// files). Any input: decoded, declined (nullopt, left to OpenImageIO) or refused with
// InputError. A decoded image must hold exactly width × height × channels samples.
// Each input is decoded as it is, then again with every chunk's CRC-32 made right: a mutation
// of a header field or a length otherwise dies at the CRC check, and the decoder behind it
// (sizes, IDAT gathering, inflate, unfiltering) would go unfuzzed.
#include <libdeflate.h>

#include <cstdlib>

#include "core/png_reader.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

uint32_t be32(const uint8_t* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

// Rewrites the CRC of every complete chunk after the signature; false if none changed.
bool fix_crcs(std::vector<uint8_t>& f) {
    bool changed = false;
    for (size_t pos = 8; pos + 12 <= f.size();) {
        const uint32_t len = be32(&f[pos]);
        if (len > f.size() - pos - 12) break;
        uint8_t* crc = &f[pos + 8 + len];
        const uint32_t c = libdeflate_crc32(0, &f[pos + 4], size_t(len) + 4);
        const uint8_t want[4] = {uint8_t(c >> 24), uint8_t(c >> 16), uint8_t(c >> 8), uint8_t(c)};
        for (int i = 0; i < 4; ++i) {
            changed |= crc[i] != want[i];
            crc[i] = want[i];
        }
        pos += size_t(len) + 12;
    }
    return changed;
}

void decode(std::vector<uint8_t> file) {
    blanch::fuzz::run([&] {
        std::optional<blanch::PngImage> png = blanch::decode_png(std::move(file), "fuzz.png");
        if (!png) return;
        const size_t n = png->bits == 8 ? png->u8.size() : png->u16.size();
        if (png->width <= 0 || png->height <= 0 || png->channels < 1 || png->channels > 4 ||
            n != png->sample_count())
            std::abort();
    });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> file(data, data + size);
    decode(file);
    if (fix_crcs(file)) decode(std::move(file));
    return 0;
}
