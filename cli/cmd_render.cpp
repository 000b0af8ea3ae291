// `blanch render [JOB]`: render a job (or the built-in default) to an image chosen by the
// output's extension (renders/render_output.h): EXR with AOVs + PNG preview, PNG, TIFF, JPEG
// or HDR. --time-limit renders progressive rounds and rewrites the output after each; SIGINT
// and SIGTERM stop the render at the packets in flight and write what was done (exit 130 /
// 143). --checkpoint saves the render's state every --checkpoint-interval seconds and when it
// stops early; the same command run again resumes from it (renders/render_checkpoint.h) and
// the image is bit-identical to an uninterrupted render's; a checkpoint of another job is
// refused.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "cli/version.h"
#include "core/error.h"
#include "renders/render_checkpoint.h"
#include "renders/render_image.h"

namespace blanch::cli {

namespace {
// The one piece of global state: a signal handler can reach nothing else.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_interrupt(int sig) {
    g_signal = sig;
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
    std::string checkpoint;
    double checkpoint_interval_s = 60;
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
    p.option("--checkpoint", "FILE",
             "save the render's state to FILE every --checkpoint-interval seconds and when it "
             "stops early (SIGINT, SIGTERM, --time-limit); if FILE exists, resume from it: the "
             "image is bit-identical to an uninterrupted render's. A checkpoint written for a "
             "different job or settings is refused (exit 2); FILE is removed when the render "
             "completes",
             &checkpoint);
    p.option("--checkpoint-interval", "S", "seconds between checkpoints (default 60)",
             &checkpoint_interval_s);
    if (!p.parse(args)) return 0;
    if (!(time_limit_s >= 0 && time_limit_s <= 1e7))
        throw UsageError("--time-limit must be in [0, 1e7] seconds");
    if (!(checkpoint_interval_s >= 0.1 && checkpoint_interval_s <= 1e7))
        throw UsageError("--checkpoint-interval must be in [0.1, 1e7] seconds");
    // From here on a signal stops the render (at once if it comes while the job loads).
    g_interrupted = false;
    g_signal = 0;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    Job job = load_job_with_overrides(o);
    RenderOptions ro = render_options(o);
    CheckpointKey key;
    RenderState resumed;
    bool checkpoint_saved = false;
    if (!checkpoint.empty()) {
        check_checkpoint_path(checkpoint);
        key = checkpoint_key(job, ro.strategy);
        key.emplace_back("version", version_text());
        std::string forces;
        for (const std::string& f : o.forces) forces += (forces.empty() ? "" : " ") + f;
        key.emplace_back("force_overrides", forces.empty() ? "none" : forces);
        std::error_code ec;
        if (std::filesystem::exists(checkpoint, ec)) {
            resumed = read_checkpoint(checkpoint, key, job.render);
            ro.resume = &resumed;
            if (!o.quiet) {
                uint64_t taken = 0;
                for (const PixelSums& s : resumed.sums) taken += s.n;
                char line[160];
                std::snprintf(line, sizeof line, " (%.1f of %d spp taken)",
                              double(taken) / double(resumed.sums.size()), job.render.spp);
                std::cerr << "blanch render: resuming from " << checkpoint << line << "\n";
            }
        }
        ro.checkpoint_interval_s = checkpoint_interval_s;
        // A checkpoint that cannot be written (a full disk) is a warning: the render goes on.
        ro.on_checkpoint = [&](const RenderState& st) {
            try {
                write_checkpoint(checkpoint, key, st);
                checkpoint_saved = true;
            } catch (const std::exception& e) {
                checkpoint_saved = false;
                std::cerr << "blanch render: warning: " << checkpoint
                          << ": cannot write the checkpoint (" << e.what()
                          << "); the render goes on\n";
            }
        };
    }
    prepare_output("render", job, out.settings, o.quiet);  // before rendering
    ro.time_limit_s = time_limit_s;
    ro.cancel = &g_interrupted;
    if (time_limit_s > 0)
        ro.on_round = [&](const Image& film, int) {
            write_render_output(job.output, film, out.settings);
        };
    RenderedJob rendered = render_and_write(job, ro, out.settings);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    const RenderResult& r = rendered.result;
    if (!o.quiet) {
        // bench/*.sh and bench/equal_error.py parse "N threads, S s, R Mrays/s, C CPU-s";
        // 3 significant digits.
        char timing[128];
        std::snprintf(timing, sizeof timing,
                      r.stats.seconds < 10 ? "%.2f s, %.3g Mrays/s, %.3g CPU-s"
                                           : "%.1f s, %.3g Mrays/s, %.3g CPU-s",
                      r.stats.seconds, double(r.stats.rays) / r.stats.seconds * 1e-6,
                      r.stats.cpu_seconds);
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
    if (!checkpoint.empty()) {
        if (r.stats.stopped_early && checkpoint_saved) {
            std::cerr << "blanch render: saved " << checkpoint
                      << "; run the same command again to go on\n";
        } else if (r.stats.stopped_early) {
            std::cerr << "blanch render: the checkpoint " << checkpoint
                      << " could not be saved (above)\n";
        } else {
            std::error_code ec;
            std::filesystem::remove(checkpoint, ec);
            if (!o.quiet) std::cerr << "  removed " << checkpoint << " (the render is complete)\n";
        }
    }
    if (g_interrupted) {
        std::cerr << "blanch render: interrupted; the output holds the samples taken\n";
        return g_signal == SIGTERM ? 128 + SIGTERM : 128 + SIGINT;
    }
    return 0;
}

}  // namespace blanch::cli
