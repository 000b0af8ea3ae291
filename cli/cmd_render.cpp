// `blanch render [JOB]`: render a job (or the built-in default) to an image chosen by the
// output's extension (renders/render_output.h): EXR with AOVs + PNG preview, PNG, TIFF, JPEG
// or HDR. --time-limit renders progressive rounds and rewrites the output after each; every
// render is progressive, so SIGINT and SIGTERM stop it at the packets in flight once its first
// round (16 samples a pixel) is complete and write a whole image of what was done, its samples
// layer counting each pixel's (exit 130 / 143); a second signal ends the process at once.
// --checkpoint saves the render's state every --checkpoint-interval seconds and when it stops
// early; the same command run again resumes from it (renders/render_checkpoint.h) and the image is
// bit-identical to an uninterrupted render's; a checkpoint of another job is refused.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "cli/version.h"
#include "core/error.h"
#include "renders/image_tiles.h"
#include "renders/render_checkpoint.h"
#include "renders/render_image.h"

namespace fs = std::filesystem;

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

// The command line of `blanch render`.
struct RenderArgs {
    JobOverrides o;
    ImageOutputArgs out;
    double time_limit_s = 0;
    std::string checkpoint;
    double checkpoint_interval_s = 60;
    std::string tile, crop;
};

// False when --help was answered.
bool parse_render_args(const Args& args, RenderArgs& a) {
    ArgParser p(
        "render",
        "Renders a job file (docs/job-format.md; samples in the data folder's jobs/, scenes/jobs/\n"
        "in the source tree) with the path tracer. The output's extension picks the format:\n"
        ".exr writes every layer (beauty R,G,B,A plus albedo, N, Z and the skin's) as float with\n"
        "an sRGB PNG preview beside it; .png, .tif and .jpg write the beauty display-referred\n"
        "(sRGB); .hdr writes it as Radiance float. With no JOB, renders the built-in default\n"
        "hand job to ./default.exr. An existing output is replaced, with a note on stderr.");
    a.o.add_to(p);
    a.out.add_to(p, a.o);
    p.option("--time-limit", "S",
             "render progressive rounds until S seconds have passed (or --spp is reached), "
             "rewriting the output after every round; the EXR's samples layer says how many "
             "each pixel took",
             &a.time_limit_s);
    p.option("--checkpoint", "FILE",
             "save the render's state to FILE every --checkpoint-interval seconds and when it "
             "stops early (SIGINT, SIGTERM, --time-limit); if FILE exists, resume from it: the "
             "image is bit-identical to an uninterrupted render's. A checkpoint written for a "
             "different job or settings is refused (exit 2); FILE is removed when the render "
             "completes",
             &a.checkpoint);
    p.option("--checkpoint-interval", "S",
             "seconds between checkpoints (default 60; 0: after every camera packet, slow)",
             &a.checkpoint_interval_s);
    p.option("--tile", "K/N",
             "render only tile K of N (horizontal bands of whole rows, from 1) into OUT.exr, "
             "which records where the tile lies; blanch merge assembles the tiles, bit-identical "
             "to the whole render at a fixed --spp (docs/farm.md)",
             &a.tile);
    p.option("--crop", "X0,Y0,X1,Y1",
             "render only the pixels X0 <= x < X1, Y0 <= y < Y1, as --tile does", &a.crop);
    if (!p.parse(args)) return false;
    if (!(a.time_limit_s >= 0 && a.time_limit_s <= 1e7))
        throw UsageError("--time-limit must be in [0, 1e7] seconds");
    // 0: after every camera packet (each pass then writes the state: slow, for tests that need
    // a checkpoint on disk before the render can have finished).
    if (!(a.checkpoint_interval_s == 0 ||
          (a.checkpoint_interval_s >= 0.1 && a.checkpoint_interval_s <= 1e7)))
        throw UsageError("--checkpoint-interval must be 0 or in [0.1, 1e7] seconds");
    if (!a.tile.empty() && !a.crop.empty()) throw UsageError("give --tile or --crop, not both");
    if ((!a.tile.empty() || !a.crop.empty()) && (!a.checkpoint.empty() || a.time_limit_s > 0))
        throw UsageError(
            "--tile and --crop render a part whole: not with --checkpoint or --time-limit");
    return true;
}

// --tile / --crop: the rectangle the render is limited to, checked against the job's image.
void limit_to_tile(const RenderArgs& a, Job& job, RenderOptions& ro) {
    if (fs::path(job.output).extension() != ".exr")
        throw UsageError("-o " + job.output +
                         ": a tile is an EXR (every layer, and where it lies), e.g. -o "
                         "tile_1.exr");
    ro.crop = a.tile.empty() ? parse_crop(a.crop, job.render.width, job.render.height)
                             : parse_tile(a.tile, job.render.width, job.render.height);
    // The image metric's allocation needs the whole image's noise; a tile has its own
    // pixels only, and the pixel metric decides from those (docs/farm.md).
    if (job.render.noise_threshold > 0 && job.render.noise_metric == NoiseMetric::Image) {
        job.render.noise_metric = NoiseMetric::Pixel;
        if (!a.o.quiet)
            std::cerr << "blanch render: note: adaptive sampling of a tile uses the pixel "
                         "metric (--noise-metric pixel)\n";
    }
}

// --checkpoint: the file, the key that ties it to this job and these settings, the state a
// resumed render starts from, and whether the last save succeeded. It outlives the render:
// the render's checkpoint callback refers to it.
struct CheckpointUse {
    std::string path;
    CheckpointKey key;
    RenderState resumed;
    bool saved = false;

    // Resumes from the file if it exists and has the render save to it.
    void attach(const RenderArgs& a, const Job& job, RenderOptions& ro) {
        check_checkpoint_path(path);
        key = checkpoint_key(job, ro.strategy);
        key.emplace_back("version", version_text());
        std::string forces;
        for (const std::string& f : a.o.forces) forces += (forces.empty() ? "" : " ") + f;
        key.emplace_back("force_overrides", forces.empty() ? "none" : forces);
        std::error_code ec;
        if (std::filesystem::exists(path, ec)) {
            resumed = read_checkpoint(path, key, job.render);
            ro.resume = &resumed;
            if (!a.o.quiet) {
                uint64_t taken = 0;
                for (const PixelSums& s : resumed.sums) taken += s.n;
                char line[160];
                std::snprintf(line, sizeof line, " (%.1f of %d spp taken)",
                              double(taken) / double(resumed.sums.size()), job.render.spp);
                std::cerr << "blanch render: resuming from " << path << line << "\n";
            }
        }
        ro.checkpoint_interval_s = a.checkpoint_interval_s;
        // A checkpoint that cannot be written (a full disk) is a warning: the render goes on.
        ro.on_checkpoint = [this](const RenderState& st) {
            try {
                write_checkpoint(path, key, st);
                saved = true;
            } catch (const std::exception& e) {
                saved = false;
                std::cerr << "blanch render: warning: " << path << ": cannot write the checkpoint ("
                          << e.what() << "); the render goes on\n";
            }
        };
    }

    // After the render: a render that stopped early keeps its checkpoint, a complete one
    // removes it.
    void finish(const RenderStats& stats, bool quiet) const {
        if (stats.stopped_early && saved) {
            std::cerr << "blanch render: saved " << path
                      << "; run the same command again to go on\n";
        } else if (stats.stopped_early) {
            std::cerr << "blanch render: the checkpoint " << path
                      << " could not be saved (above)\n";
        } else {
            std::error_code ec;
            std::filesystem::remove(path, ec);
            if (!quiet) std::cerr << "  removed " << path << " (the render is complete)\n";
        }
    }
};

// The summary line on stderr and the files written.
void print_render_summary(const Job& job, const RenderedJob& rendered) {
    const RenderResult& r = rendered.result;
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
    // bench/denoise_error.py parses "denoised in S s" (part of the seconds above).
    const bool tile = r.film.width != job.render.width || r.film.height != job.render.height;
    if (job.render.denoise && tile) {
        std::cerr << ", not denoised (blanch merge denoises the whole image)";
    } else if (job.render.denoise) {
        char d[48];
        std::snprintf(d, sizeof d, ", denoised in %.2f s", r.stats.denoise_seconds);
        std::cerr << d;
    }
    std::cerr << "\n";
    for (const std::string& f : rendered.written) std::cerr << "  wrote " << f << "\n";
}

}  // namespace

int cmd_render(const Args& args) {
    RenderArgs a;
    if (!parse_render_args(args, a)) return 0;
    // From here on a signal stops the render (at once if it comes while the job loads).
    g_interrupted = false;
    g_signal = 0;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    Job job = load_job_with_overrides(a.o);
    RenderOptions ro = render_options(a.o);
    if (!a.tile.empty() || !a.crop.empty()) limit_to_tile(a, job, ro);
    CheckpointUse checkpoint;
    checkpoint.path = a.checkpoint;
    if (!a.checkpoint.empty()) checkpoint.attach(a, job, ro);
    prepare_output("render", job, a.out.settings, a.o.quiet);  // before rendering
    ro.time_limit_s = a.time_limit_s;
    ro.cancel = &g_interrupted;
    if (a.time_limit_s > 0)
        ro.on_round = [&](const Image& film, int) {
            write_render_output(job.output, film, a.out.settings);
        };
    RenderedJob rendered = render_and_write(job, ro, a.out.settings);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!a.o.quiet) print_render_summary(job, rendered);
    if (!a.checkpoint.empty()) checkpoint.finish(rendered.result.stats, a.o.quiet);
    if (g_interrupted) {
        std::cerr << "blanch render: interrupted; the output holds the samples taken\n";
        return g_signal == SIGTERM ? 128 + SIGTERM : 128 + SIGINT;
    }
    return 0;
}

}  // namespace blanch::cli
