// The options of the two sequence commands, `blanch trace` and `blanch turntable`, in one
// place: those commands register them, and so do `blanch farm submit` and
// `blanch farm submit-turntable`, which hand them on to every task of the farm. For the farm
// the options a task's chunk decides (--frames, --threads, --dry-run, --quiet) are left out.
#pragma once
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/render_setup.h"
#include "renders/trace_render.h"
#include "renders/turntable.h"
#include "scenes/job.h"

namespace blanch::cli {

struct TraceArgs {
    JobOverrides o;
    TraceRenderOptions t;
    bool no_filter = false;
    std::string preset_name;
    double max_frames = double(kDefaultMaxTraceFrames);
    /// Registers the options; `for_farm`: without --frames, --threads, --dry-run and -q.
    void add_to(ArgParser& p, bool for_farm = false);
    /// Checks the values, fills t (dir, filter, threads, quiet, max frames) and loads the job
    /// with its overrides and camera preset. Throws UsageError / InputError.
    Job resolve();
};

struct TurntableArgs {
    JobOverrides o;
    TurntableOptions t;
    std::string lights = "orbit";
    bool job_lights = false;  // keep the job's lights instead of the studio preset
    void add_to(ArgParser& p, bool for_farm = false);
    Job resolve();
};

/// Runs a sequence command: registers and parses A's options, loads the job and calls
/// `render(job, a.t, log)`, which renders and returns the summary of what it wrote. Progress goes
/// to stdout for --dry-run (the plan is the command's output), nowhere under -q, stderr
/// otherwise; the summary is printed unless it is a dry run or -q.
template <class A, class Render>
int run_sequence_command(const char* name, const char* help, const std::vector<std::string>& args,
                         Render render) {
    A a;
    ArgParser p(name, help);
    a.add_to(p);
    if (!p.parse(args)) return 0;
    Job job = a.resolve();
    std::ostream silent(nullptr);
    std::ostream& log = a.t.dry_run ? std::cout : a.o.quiet ? silent : std::cerr;
    std::string summary = render(job, a.t, log);
    if (!a.t.dry_run && !a.o.quiet) std::cerr << summary;
    return 0;
}

}  // namespace blanch::cli
