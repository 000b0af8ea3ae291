// `blanch bake`: the stia and base textures of the hand's fingertips (paper section 5.1,
// scenes/bake.h, docs/bake.md) as float EXRs plus PNG previews.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/data_dir.h"
#include "cli/output_folder.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "fitting/model.h"
#include "scenes/bake.h"
#include "scenes/scene.h"

namespace fs = std::filesystem;

namespace blanch::cli {

namespace {

// The model a job's skin material names ("materials": {..: {"model": PATH}}), or "".
std::string model_from_job(const Job& job) {
    if (!job.materials) return "";
    for (const std::string& key : job.materials->keys()) {
        if (!job.materials->raw(key).is_object()) continue;
        Params m = job.materials->child(key);
        if (m.has("model")) return m.get_path("model", "");
    }
    return "";
}

}  // namespace

int cmd_bake(const Args& args) {
    auto t0 = std::chrono::steady_clock::now();
    std::string job_path, out, model_dir;
    BakeOptions o;
    double feather = o.feather;
    bool quiet = false;
    ArgParser p("bake",
                "Bakes the stia texture (s, t into the eigen textures, finger index, alpha; paper\n"
                "section 5.1) and the base colour texture of the job's hand on its UV atlas, from\n"
                "the skeleton: texels on the back of each distal phalanx are projected onto the\n"
                "finger's dorsal plane. Writes DIR/stia.exr (R,G,B,A = s, t, finger, alpha),\n"
                "DIR/base.exr (linear albedo), DIR/nail.exr (the nail plates, where the skin\n"
                "material puts the nail's glossier coat), DIR/height.exr (the skin's relief in\n"
                "mm: fingerprint ridges, joint creases, pores; the skin material bump-maps with\n"
                "it) and previews stia.png, alpha.png, base.png, nail.png, height.png and\n"
                "fingers.png (each fingertip seen from its back through the baked base).\n"
                "See docs/bake.md.");
    p.positional("JOB", "job file (JSON); default: the built-in hand job", &job_path, false);
    add_folder_output(p, &out, "stia.exr, base.exr, nail.exr, height.exr and PNG previews");
    p.option("--model", "MODEL",
             "fingertip model folder (blanch fit); default: the job's skin "
             "material's, else the data folder's models/default",
             &model_dir);
    p.option("--res,--resolution", "N",
             "texture size N x N (default 1024; --resolution: the old name)", &o.resolution);
    p.option("--height-res", "N",
             "height map size N x N (default: twice the texture size, at most 16384)",
             &o.height_resolution);
    p.option("--feather", "W", "alpha feather width in st units (default 0.2)", &feather);
    p.flag("-q,--quiet", "print nothing on success", &quiet);
    if (!p.parse(args)) return 0;
    check_folder_output("bake", out);
    const OutputFolder folder("bake", out, {"stia.exr"}, FolderUse::Replace, quiet);
    if (o.resolution < 8 || o.resolution > 16384) throw UsageError("--res must be 8..16384");
    if (o.height_resolution != 0 && (o.height_resolution < 8 || o.height_resolution > 16384))
        throw UsageError("--height-res must be 8..16384");
    if (!(feather > 0 && feather <= 0.5)) throw UsageError("--feather must be in (0, 0.5]");
    o.feather = float(feather);

    JobOverrides jo;
    jo.job_path = job_path;
    Job job = load_job_with_overrides(jo);
    if (model_dir.empty()) model_dir = model_from_job(job);
    if (model_dir.empty()) model_dir = data_path("models/default");
    if (model_dir.empty())
        throw UsageError(
            "no fingertip model: pass --model MODEL (a folder written by 'blanch fit'), or name "
            "one in the job's skin material (\"model\": PATH)");
    fitting::FingertipModel model = fitting::load_model(model_dir);
    GltfAsset asset = load_scene_asset(job);
    BakedTextures baked = bake_fingertips(asset, model, o);

    folder.prepare();
    const fs::path dir(out);
    write_exr((dir / "stia.exr").string(), baked.stia);
    write_exr((dir / "base.exr").string(), baked.base);
    write_exr((dir / "nail.exr").string(), baked.nail);
    write_png((dir / "nail.png").string(), baked.nail, false);
    write_exr((dir / "height.exr").string(), baked.height);
    // Grey 0.5 at the smooth surface, ±0.05 mm to black and white.
    Image relief = baked.height;
    for (float& v : relief.pixels) v = std::clamp(0.5f + v * 10.0f, 0.0f, 1.0f);
    write_png((dir / "height.png").string(), relief, false);
    write_png((dir / "stia.png").string(), stia_preview(baked.stia, baked.coverage), false);
    Image alpha(baked.stia.width, baked.stia.height, 1);
    for (size_t i = 0; i < alpha.pixels.size(); ++i) alpha.pixels[i] = baked.stia.pixels[i * 4 + 3];
    write_png((dir / "alpha.png").string(), alpha, false);
    write_png((dir / "base.png").string(), baked.base, true);
    write_png((dir / "fingers.png").string(), dorsal_views(asset, baked, 256), true);

    if (!quiet) {
        double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::array<long, kFingerCount> texels{};
        for (size_t i = 0; i < size_t(baked.stia.width) * baked.stia.height; ++i) {
            long f = std::lround(baked.stia.pixels[i * 4 + 2]);
            if (f >= 0 && f < kFingerCount && baked.stia.pixels[i * 4 + 3] > 0) ++texels[size_t(f)];
        }
        for (int f = 0; f < kFingerCount; ++f) {
            const FingerFrame& F = baked.fingers[size_t(f)];
            std::printf(
                "%-14s bone %.1f mm, tip %.1f mm past the distal joint, radius %.1f mm, "
                "frame %.1f mm, %ld texels with alpha > 0\n",
                kFingerJointPrefix[size_t(f)], 1000 * F.bone_length, 1000 * F.tip_length,
                1000 * F.radius, 1000 * F.frame_size, texels[size_t(f)]);
        }
        std::printf("skin colour match gain (%.3f, %.3f, %.3f); %dx%d written to %s in %.2f s\n",
                    baked.skin_gain.x, baked.skin_gain.y, baked.skin_gain.z, o.resolution,
                    o.resolution, out.c_str(), seconds);
    }
    return 0;
}

}  // namespace blanch::cli
