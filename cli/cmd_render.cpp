// `blanch render [JOB]`: render a job (or the built-in default) to an image chosen by the
// output's extension (renders/render_output.h): EXR with AOVs + PNG preview, PNG, TIFF, JPEG
// or HDR. --time-limit renders progressive rounds and rewrites the output after each; SIGINT
// and SIGTERM stop the render after the tiles in flight and write what was done.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "renders/render_image.h"

namespace blanch::cli {

namespace {
// The one piece of global state: a signal handler can reach nothing else.
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
    g_interrupted = true;
    // A second signal ends the process the ordinary way.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
}
}  // namespace

int cmd_render(const Args& args) {
    JobOverrides o;
    ImageOutputArgs out;
    double time_limit_s = 0;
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
    p.option("--time-limit", "S",
             "render progressive rounds until S seconds have passed (or --spp is reached), "
             "rewriting the output after every round; the EXR's samples layer says how many "
             "each pixel took",
             &time_limit_s);
    if (!p.parse(args)) return 0;
    if (!(time_limit_s >= 0 && time_limit_s <= 1e7))
        throw UsageError("--time-limit must be in [0, 1e7] seconds");
    Job job = load_job_with_overrides(o);
    prepare_output("render", job, out.settings, o.quiet);  // before rendering
    RenderOptions ro = render_options(o);
    ro.time_limit_s = time_limit_s;
    ro.cancel = &g_interrupted;
    if (time_limit_s > 0)
        ro.on_round = [&](const Image& film, int) {
            write_render_output(job.output, film, out.settings);
        };
    g_interrupted = false;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    RenderedJob rendered = render_and_write(job, ro, out.settings);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const RenderResult& r = rendered.result;
    if (!o.quiet) {
        // Seconds only (bench/*.sh parse "N threads, S s, R Mrays/s"), 3 significant digits.
        char timing[96];
        std::snprintf(timing, sizeof timing,
                      r.stats.seconds < 10 ? "%.2f s, %.3g Mrays/s" : "%.1f s, %.3g Mrays/s",
                      r.stats.seconds, double(r.stats.rays) / r.stats.seconds * 1e-6);
        std::cerr << "blanch render: " << job.render.width << "x" << job.render.height << " at ";
        if (r.stats.stopped_early || job.render.noise_threshold > 0) {
            char spp[64];
            std::snprintf(spp, sizeof spp, "%.1f spp (mean; at most %d)", r.stats.mean_spp(),
                          job.render.spp);
            std::cerr << spp;
        } else {
            std::cerr << job.render.spp << " spp";
        }
        std::cerr << ", " << r.stats.threads << " threads, " << timing;
        if (r.stats.invalid_samples)
            std::cerr << ", " << r.stats.invalid_samples << " non-finite samples dropped";
        if (r.stats.refused_rays)
            std::cerr << ", " << r.stats.refused_rays << " non-finite rays refused";
        std::cerr << "\n";
        for (const std::string& f : rendered.written) std::cerr << "  wrote " << f << "\n";
    }
    if (g_interrupted) {
        std::cerr << "blanch render: interrupted; the output holds the samples taken\n";
        return 130;
    }
    return 0;
}

}  // namespace blanch::cli
