// Shared by commands that render a job: loading the job (a file or the built-in default),
// the common overrides (-o, --spp, --res, --seed), and where the source tree is.
#pragma once
#include <string>
#include <vector>

#include "cli/args.h"
#include "renders/render_image.h"
#include "scenes/job.h"
#include "scenes/scene.h"

namespace blanch::cli {

/// An option value meaning "not given" (INT_MIN: no user types it, unlike -1).
constexpr int kNotGiven = -2147483647 - 1;

struct JobOverrides {
    std::string job_path;  // empty: the built-in default job
    std::string output;
    int spp = kNotGiven;   // kNotGiven: the job's
    std::string res;       // "WxH"
    int seed = kNotGiven;  // kNotGiven: the job's
    int threads = 0;       // 0: all cores
    bool quiet = false;
    std::string mode;                 // skin mode override
    std::vector<std::string> forces;  // "finger=newtons", repeatable
    void add_to(ArgParser& p);
};

/// Render options (threads, quiet) from the command line.
RenderOptions render_options(const JobOverrides& o);

/// A job rendered and written (EXR + PNG): the scene stays alive for callers that measure it.
struct RenderedJob {
    Scene scene;
    RenderResult result;
};
RenderedJob render_and_write(const Job& job, const JobOverrides& o);

/// The source tree (for the built-in job's relative paths).
std::string source_dir();
/// Loads the job and applies the overrides. Throws InputError / UsageError.
Job load_job_with_overrides(const JobOverrides& o);

}  // namespace blanch::cli
