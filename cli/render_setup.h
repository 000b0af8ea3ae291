// Shared by commands that render a job: loading the job (a file or the built-in default from
// the data folder), the common overrides (--spp, --res, --seed, --threads, --mode, --force),
// and where the image goes. A command registers only the overrides it honours (add_to's
// `which`), so its generated help lists nothing it would refuse.
#pragma once
#include <string>
#include <vector>

#include "cli/args.h"
#include "renders/render_image.h"
#include "renders/render_output.h"
#include "scenes/job.h"
#include "scenes/scene.h"

namespace blanch::cli {

/// An option value meaning "not given" (INT_MIN: no user types it, unlike -1).
constexpr int kNotGiven = -2147483647 - 1;

struct JobOverrides {
    enum Which : unsigned {
        kSpp = 1u << 0,
        kRes = 1u << 1,
        kSeed = 1u << 2,
        kThreads = 1u << 3,
        kMode = 1u << 4,
        kForce = 1u << 5,
        kQuiet = 1u << 6,
        kAdaptive = 1u << 7,
        kDenoise = 1u << 8,
        kAll = 0x1ffu,
    };
    std::string job_path;         // empty: the built-in default job
    std::string output;           // empty: the job's "output", else derived from the job's name
    int spp = kNotGiven;          // kNotGiven: the job's
    std::string res;              // "WxH"
    int seed = kNotGiven;         // kNotGiven: the job's
    int threads = 0;              // 0: all cores
    double noise_threshold = -1;  // < 0: the job's
    int min_spp = kNotGiven;      // kNotGiven: the job's
    std::string noise_metric;     // "": the job's
    bool quiet = false;
    bool denoise = false;                               // --denoise: the job's render.denoise set
    std::string mode;                                   // skin mode override
    std::vector<std::string> forces;                    // "finger=newtons", repeatable
    std::string job_default = "the built-in hand job";  // for the JOB positional's help
    /// The JOB positional and the overrides in `which`.
    void add_to(ArgParser& p, unsigned which = kAll);
};

/// -o for commands that write one image (render, bench), with --bit-depth and --exposure.
struct ImageOutputArgs {
    OutputSettings settings;
    void add_to(ArgParser& p, JobOverrides& o);
};

/// -o DIR for commands that write a folder (cli/output_folder.h: replaced as a set, or resumed
/// if `resumable`); required unless `default_dir` is given.
void add_folder_output(ArgParser& p, std::string* dir, const std::string& what,
                       const std::string& default_dir = "", bool resumable = false);
/// Refuses a folder path that looks like an image file ("-o x.exr" for a command that writes
/// a folder of frames). Throws UsageError.
void check_folder_output(const std::string& command, const std::string& dir);

/// Render options (threads, quiet) from the command line.
RenderOptions render_options(const JobOverrides& o);

/// A job rendered and written: the scene stays alive for callers that measure it.
struct RenderedJob {
    Scene scene;
    RenderResult result;
    std::vector<std::string> written;  // the files written
};
/// Renders the job and writes job.output by its extension (renders/render_output.h).
RenderedJob render_and_write(const Job& job, const JobOverrides& o, const OutputSettings& out);
/// The same with render options of the caller's (time limit, cancel, per-round callback).
RenderedJob render_and_write(const Job& job, const RenderOptions& ro, const OutputSettings& out);

/// Loads the job (the file, or the data folder's jobs/default.json) and applies the
/// overrides. job.output is -o if given, else the job's "output", else "<job name>.exr" in the
/// working directory (default.exr for the built-in job). Throws InputError / UsageError.
Job load_job_with_overrides(const JobOverrides& o);

/// The output checked before any rendering (renders/render_output.h): a known extension, a
/// writable folder. Prints a note on stderr for each existing file it will replace (unless
/// quiet).
void prepare_output(const std::string& command, const Job& job, const OutputSettings& out,
                    bool quiet);

/// "14.2 s", "3 min 12 s": a duration for humans.
std::string format_duration(double seconds);

}  // namespace blanch::cli
