// Where a render goes, chosen by the output's extension as pbrt and oiiotool do:
//   .exr             the film, 32-bit float, every layer (beauty R,G,B,A + AOVs), plus an sRGB
//                    PNG preview beside it (same stem); the two are one set, written to
//                    temporaries and renamed only when both are complete;
//   .png .tif .tiff  the beauty, display-referred: scaled by 2^exposure, clamped to [0, 1],
//                    sRGB-encoded, RGB, 8- or 16-bit integers (bit_depth);
//   .jpg .jpeg       the same, 8-bit only;
//   .hdr             the beauty as Radiance RGBE (linear, scaled by 2^exposure).
// Anything else (or no extension) is a usage error, raised by check_output before rendering.
#pragma once
#include <string>
#include <vector>

#include "core/image.h"

namespace blanch {

enum class ImageFormat { Exr, Png, Tiff, Jpeg, Hdr };

struct OutputSettings {
    int bit_depth = 0;         // .png / .tif: 8 or 16; 0: not given (8)
    double exposure_ev = 0.0;  // previews and display-referred outputs: scale by 2^EV
};

/// The format for the path's extension (case-insensitive). Throws UsageError naming the
/// supported extensions.
ImageFormat image_format_for(const std::string& path);

/// The files a render to `path` writes: the image, and for .exr the PNG preview.
std::vector<std::string> output_files(const std::string& path);

/// Checks, before rendering, that a render can be written to `path`: a known extension, a bit
/// depth the format has, not a folder, and a folder that exists (or can be created) and is
/// writable. Creates the folder. Returns the files that exist and will be replaced. Throws
/// UsageError (bad extension, bit depth) or InputError (unwritable).
std::vector<std::string> check_output(const std::string& path, const OutputSettings& settings);

/// Writes the film by the extension of `path` (see the top of this file). Returns the files
/// written.
std::vector<std::string> write_render_output(const std::string& path, const Image& film,
                                             const OutputSettings& settings);

}  // namespace blanch
