// A fast decoder for the common PNG (non-interlaced, 8- or 16-bit grey, grey+alpha, RGB or
// RGBA) with libdeflate; see png_reader.cpp. Everything else is left to OpenImageIO.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace blanch {

/// A decoded PNG's samples, row by row from the top, channels interleaved in file order
/// (grey, grey+alpha, RGB or RGBA), alpha unassociated as stored: what OpenImageIO's
/// read_image gives in the file's own type with "oiio:UnassociatedAlpha" set (and without it
/// for 1- and 3-channel files, whose samples OIIO does not touch).
struct PngImage {
    int width = 0;
    int height = 0;
    int channels = 0;           // 1 to 4
    int bits = 0;               // 8 or 16
    std::vector<uint8_t> u8;    // the samples when bits == 8
    std::vector<uint16_t> u16;  // the samples when bits == 16, in native byte order

    bool has_alpha() const { return channels == 2 || channels == 4; }
    size_t sample_count() const { return size_t(width) * height * channels; }
};

/// Decodes `path` if it is a PNG this decoder handles. Returns nullopt when the file cannot
/// be opened or is not a PNG (reading no further), or is a sound PNG it leaves to OpenImageIO
/// (interlaced, palette, bit depth below 8, a tRNS chunk). Throws InputError naming `path`
/// when the PNG, of any kind, is corrupt or truncated: bad chunk CRC, missing or malformed
/// IHDR, no IDAT, missing IEND, a palette image without PLTE, an unknown critical chunk, bad
/// zlib data, image data of the wrong size, or an unknown filter type.
std::optional<PngImage> read_png_fast(const std::string& path);

/// The same on a whole file already in memory (`path` names it in errors): nullopt when
/// `file` does not start with the PNG signature or is a PNG left to OpenImageIO.
std::optional<PngImage> decode_png(std::vector<uint8_t> file, const std::string& path);

}  // namespace blanch
