// Render outputs by extension; see render_output.h.
#include "renders/render_output.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "renders/render_image.h"

namespace fs = std::filesystem;

namespace blanch {

namespace {

std::string lower_extension(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

}  // namespace

ImageFormat image_format_for(const std::string& path) {
    const std::string e = lower_extension(path);
    if (e == ".exr") return ImageFormat::Exr;
    if (e == ".png") return ImageFormat::Png;
    if (e == ".tif" || e == ".tiff") return ImageFormat::Tiff;
    if (e == ".jpg" || e == ".jpeg") return ImageFormat::Jpeg;
    if (e == ".hdr") return ImageFormat::Hdr;
    throw UsageError("-o " + path + ": " +
                     (e.empty() ? std::string("no extension") : "unknown extension '" + e + "'") +
                     "; the output's extension picks the format: .exr (float, all layers, with a "
                     ".png preview), .png, .tif, .jpg (sRGB), .hdr (Radiance)");
}

std::vector<std::string> output_files(const std::string& path) {
    if (image_format_for(path) == ImageFormat::Exr) return {path, preview_path_for(path)};
    return {path};
}

std::vector<std::string> check_output(const std::string& path, const OutputSettings& s) {
    const ImageFormat f = image_format_for(path);
    if (s.bit_depth != 0 && s.bit_depth != 8 && s.bit_depth != 16)
        throw UsageError("--bit-depth must be 8 or 16, not " + std::to_string(s.bit_depth));
    if (s.bit_depth != 0 && f != ImageFormat::Png && f != ImageFormat::Tiff &&
        !(f == ImageFormat::Jpeg && s.bit_depth == 8))
        throw UsageError("--bit-depth " + std::to_string(s.bit_depth) + " does not apply to " +
                         path +
                         ": .exr and .hdr are float, .jpg is 8-bit; .png and .tif take 8 "
                         "or 16");
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw InputError(path, "is a folder; -o takes an image file (e.g. " + path + "/out.exr)");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir, ec))
        throw InputError(path, "cannot create the folder " + dir.string());
    if (::access(dir.c_str(), W_OK) != 0)
        throw InputError(path, "the folder " + dir.string() + " is not writable");
    std::vector<std::string> existing;
    for (const std::string& p : output_files(path)) {
        if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0)
            throw InputError(p, "exists and is not writable");
        if (fs::exists(p, ec)) existing.push_back(p);
    }
    return existing;
}

std::vector<std::string> write_render_output(const std::string& path, const Image& film,
                                             const OutputSettings& s) {
    switch (image_format_for(path)) {
        case ImageFormat::Exr:
            write_render(path, film, s.exposure_ev);
            return {path, preview_path_for(path)};
        case ImageFormat::Png:
        case ImageFormat::Tiff:
        case ImageFormat::Jpeg:
            write_srgb_image(path, beauty_image(film, s.exposure_ev),
                             s.bit_depth == 0 ? 8 : s.bit_depth);
            return {path};
        case ImageFormat::Hdr:
            write_hdr(path, beauty_image(film, s.exposure_ev));
            return {path};
    }
    return {};
}

}  // namespace blanch
