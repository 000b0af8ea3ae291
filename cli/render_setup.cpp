// Job loading and overrides shared by the rendering commands.
#include "cli/render_setup.h"

#include <filesystem>

#include "core/error.h"

#ifndef BLANCH_SOURCE_DIR
#define BLANCH_SOURCE_DIR "."
#endif

namespace blanch::cli {

void JobOverrides::add_to(ArgParser& p) {
    p.positional("JOB", "job file (JSON); default: the built-in hand job", &job_path, false);
    p.option("-o,--output", "OUT.exr", "output EXR (a PNG preview is written beside it)", &output);
    p.option("--spp", "N", "samples per pixel", &spp);
    p.option("--res", "WxH", "image resolution", &res);
    p.option("--seed", "S", "random seed", &seed);
    p.option("--threads", "N", "worker threads; 0 (the default) uses all cores", &threads);
    p.option("--mode", "MODE", "skin mode for every skin material: naive, shader or subsurface",
             &mode);
    p.option("--force", "FINGER=N", "force on a finger in newtons (repeatable), e.g. index=10",
             &forces);
    p.flag("-q,--quiet", "no progress output", &quiet);
}

std::string source_dir() {
    return BLANCH_SOURCE_DIR;
}

RenderOptions render_options(const JobOverrides& o) {
    RenderOptions ro;
    ro.threads = o.threads;
    ro.quiet = o.quiet;
    return ro;
}

RenderedJob render_and_write(const Job& job, const JobOverrides& o) {
    GltfAsset asset = load_scene_asset(job);
    RenderedJob r{build_scene(job, asset), {}};
    r.result = render_image(r.scene, job.render, render_options(o));
    write_render(job.output, r.result.film);
    return r;
}

Job load_job_with_overrides(const JobOverrides& o) {
    Job job = o.job_path.empty() ? default_job(source_dir()) : load_job(o.job_path);
    if (!o.output.empty()) job.output = o.output;
    if (!o.mode.empty() && o.mode != "naive" && o.mode != "shader" && o.mode != "subsurface")
        throw UsageError("--mode: expected naive, shader or subsurface, got '" + o.mode + "'");
    job.skin_mode_override = o.mode;
    for (const auto& f : o.forces) apply_force_override(job, f);
    // Sentinels are outside int's usable range so that "--spp -1" is refused, not ignored.
    if (o.spp != kNotGiven && o.spp < 1)
        throw UsageError("--spp must be >= 1, got " + std::to_string(o.spp));
    if (o.spp != kNotGiven) job.render.spp = o.spp;
    if (o.seed != kNotGiven && o.seed < 0)
        throw UsageError("--seed must be >= 0, got " + std::to_string(o.seed));
    if (o.seed != kNotGiven) job.render.seed = uint32_t(o.seed);
    if (o.threads < 0) throw UsageError("--threads must be >= 0");
    if (!o.res.empty()) {
        int w = 0, h = 0;
        char x = 0, extra = 0;
        if (std::sscanf(o.res.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
            (x != 'x' && x != 'X') || w <= 0 || h <= 0 || w > 16384 || h > 16384)
            throw UsageError("--res: expected WxH with 1..16384, e.g. 640x480, got '" + o.res +
                             "'");
        job.render.width = w;
        job.render.height = h;
    }
    return job;
}

}  // namespace blanch::cli
