// `blanch turntable [JOB] -o DIR`: a camera orbit at fixed forces (renders/turntable.h).
#include <iostream>

#include "cli/commands.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "renders/turntable.h"

namespace blanch::cli {

int cmd_turntable(const Args& args) {
    JobOverrides o;
    TurntableOptions t;
    ArgParser p(
        "turntable",
        "Renders JOB (default: the built-in hand) from a camera orbiting a full circle about\n"
        "the job camera's up axis through its target, at the job's forces (--force to change\n"
        "them). Writes DIR/frame_0001.exr + .png ..., sheet.png and, once every frame is\n"
        "finished and ffmpeg is on PATH, turntable.mp4. Finished frames are skipped, so a\n"
        "killed run resumes and machines can render disjoint --frames ranges (docs/traces.md).");
    o.add_to(p);
    add_folder_output(p, &o.output,
                      "frame_NNNN.exr + .png + .json (settings) per frame, sheet.png, "
                      "turntable.mp4");
    p.option("--count", "N", "frames in the full circle (default 36)", &t.count);
    p.option("--frames", "A-B", "render only frames A to B (inclusive, from 1)", &t.frames);
    p.option("--fps", "FPS", "frame rate of the MP4 (default 12)", &t.fps);
    p.flag("--dry-run", "print the frames and which are finished; render nothing", &t.dry_run);
    std::string lights = "orbit";
    p.option("--lights", "MODE",
             "orbit (default): the lights travel with the camera; fixed: they stay put", &lights);
    if (!p.parse(args)) return 0;
    if (lights != "orbit" && lights != "fixed")
        throw UsageError("--lights must be orbit or fixed, not '" + lights + "'");
    t.lights_orbit = lights == "orbit";
    check_folder_output("turntable", o.output);
    t.dir = o.output;
    o.output.clear();
    t.render.threads = o.threads;
    t.render.quiet = o.quiet;
    Job job = load_job_with_overrides(o);
    std::ostream quiet_log(nullptr);
    std::ostream& log = t.dry_run ? std::cout : o.quiet ? quiet_log : std::cerr;
    SequenceReport r = render_turntable(job, t, log);
    if (!t.dry_run && !o.quiet) {
        std::cerr << sequence_summary(t.dir, t.count, r);
        if (!r.video_note.empty()) std::cerr << "  note: " << r.video_note << "\n";
    }
    return 0;
}

}  // namespace blanch::cli
