// `blanch trace JOB --log LOG -o DIR`: frames driven by a force trace (renders/trace_render.h).
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "renders/trace_render.h"
#include "scenes/camera_preset.h"

namespace blanch::cli {

int cmd_trace(const Args& args) {
    JobOverrides o;
    TraceRenderOptions t;
    bool no_filter = false;
    ArgParser p(
        "trace",
        "Renders an image sequence driven by a recorded force trace (docs/traces.md): CSV\n"
        "(time_s,thumb,index,middle,ring,pinky in newtons) or JSON Lines ({\"t\", \"forces\",\n"
        "\"contact\", \"joints\"}: CoP, spread and DIP per finger, and a pose of the hand).\n"
        "The skin model is evaluated at every record's contact state and its coefficients\n"
        "pass the viscosity filter (tau 0.195 s blanching, 0.67 s refill), then are\n"
        "resampled at --fps with the forces; poses are slerped. Writes\n"
        "DIR/frame_0001.exr + .png ..., forces.png, coefficients.png, frames.csv, sheet.png\n"
        "and, once every frame is finished and ffmpeg is on PATH, trace.mp4. Finished frames\n"
        "are skipped, so a killed run resumes and machines can render disjoint --frames\n"
        "ranges into one folder.");
    o.add_to(p, JobOverrides::kAll & ~JobOverrides::kForce);  // the log gives the forces
    add_folder_output(p, &o.output,
                      "frame_NNNN.exr + .png + .json (settings) per frame, forces.png, "
                      "coefficients.png, frames.csv, sheet.png, trace.mp4");
    p.option("--log", "LOG", "the force trace (.csv or .jsonl)", &t.log_path);
    p.require("--log");
    p.option("--fps", "FPS", "frames per second of the sequence (default 30)", &t.fps);
    p.option("--frames", "A-B", "render only frames A to B (inclusive, from 1)", &t.frames);
    p.flag("--no-filter", "render the model's coefficients unfiltered (no viscosity filter)",
           &no_filter);
    p.flag("--dry-run", "print the frames and which are finished; render nothing", &t.dry_run);
    std::string preset_name;
    p.option("--camera-preset", "NAME",
             "frame the grasp with a preset camera instead of the job's: grasp-nails (the "
             "fingertips and their nails) or grasp-side",
             &preset_name);
    double max_frames = double(kDefaultMaxTraceFrames);
    p.option("--max-frames", "N", "refuse a sequence of more than N frames (default 100000)",
             &max_frames);
    if (!p.parse(args)) return 0;
    if (!(max_frames >= 1 && max_frames <= 2147483647.0))
        throw UsageError("--max-frames must be 1..2147483647");
    t.max_frames = long(max_frames);
    check_folder_output("trace", o.output);
    t.dir = o.output;
    o.output.clear();
    t.filter = !no_filter;
    t.render.threads = o.threads;
    t.render.quiet = o.quiet;
    Job job = load_job_with_overrides(o);
    if (!preset_name.empty()) {
        job.camera_preset = camera_preset_from_name(preset_name);
        if (!job.camera_preset)
            throw UsageError("--camera-preset: expected grasp-nails or grasp-side, got '" +
                             preset_name + "'");
        job.camera.reset();
    }
    std::ostream quiet_log(nullptr);
    std::ostream& log = t.dry_run ? std::cout : o.quiet ? quiet_log : std::cerr;
    TraceRenderResult r = render_trace(job, t, log);
    if (!t.dry_run && !o.quiet) {
        std::cerr << sequence_summary(t.dir, int(r.frames.size()), r.sequence);
        for (const std::string& n : r.notes) std::cerr << "  note: " << n << "\n";
    }
    return 0;
}

}  // namespace blanch::cli
