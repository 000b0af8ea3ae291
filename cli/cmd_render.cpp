// `blanch render [JOB]`: render a job (or the built-in default) to an image chosen by the
// output's extension (renders/render_output.h): EXR with AOVs + PNG preview, PNG, TIFF, JPEG
// or HDR.
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "renders/render_image.h"

namespace blanch::cli {

int cmd_render(const Args& args) {
    JobOverrides o;
    ImageOutputArgs out;
    ArgParser p(
        "render",
        "Renders a job file (docs/job-format.md; samples in the data folder's jobs/, scenes/jobs/\n"
        "in the source tree) with the path tracer. The output's extension picks the format:\n"
        ".exr writes every layer (beauty R,G,B,A plus albedo, N, Z and the skin's) as float with\n"
        "an sRGB PNG preview beside it; .png, .tif and .jpg write the beauty display-referred\n"
        "(sRGB); .hdr writes it as Radiance float. With no JOB, renders the built-in default\n"
        "hand job to ./default.exr. An existing output is replaced, with a note on stderr.");
    o.add_to(p);
    out.add_to(p, o);
    if (!p.parse(args)) return 0;
    Job job = load_job_with_overrides(o);
    prepare_output("render", job, out.settings, o.quiet);  // before rendering
    RenderedJob rendered = render_and_write(job, o, out.settings);
    const RenderResult& r = rendered.result;
    if (!o.quiet) {
        // Seconds only (bench/*.sh parse "N threads, S s, R Mrays/s"), 3 significant digits.
        char timing[96];
        std::snprintf(timing, sizeof timing,
                      r.stats.seconds < 10 ? "%.2f s, %.3g Mrays/s" : "%.1f s, %.3g Mrays/s",
                      r.stats.seconds, double(r.stats.rays) / r.stats.seconds * 1e-6);
        std::cerr << "blanch render: " << job.render.width << "x" << job.render.height << " at "
                  << job.render.spp << " spp, " << r.stats.threads << " threads, " << timing;
        if (r.stats.invalid_samples)
            std::cerr << ", " << r.stats.invalid_samples << " non-finite samples dropped";
        std::cerr << "\n";
        for (const std::string& f : rendered.written) std::cerr << "  wrote " << f << "\n";
    }
    return 0;
}

}  // namespace blanch::cli
