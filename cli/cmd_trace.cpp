// `blanch trace JOB --log LOG -o DIR`: frames driven by a force trace (renders/trace_render.h).
#include "cli/commands.h"
#include "cli/sequence_args.h"

namespace blanch::cli {

int cmd_trace(const Args& args) {
    const char* help =
        "Renders an image sequence driven by a recorded force trace (docs/traces.md): CSV\n"
        "(time_s,thumb,index,middle,ring,pinky in newtons) or JSON Lines ({\"t\", \"forces\",\n"
        "\"contact\", \"joints\"}: CoP, spread and DIP per finger, and a pose of the hand).\n"
        "The skin model is evaluated at every record's contact state and its coefficients\n"
        "pass the viscosity filter (tau 0.195 s blanching, 0.67 s refill), then are\n"
        "resampled at --fps with the forces; poses are slerped. Writes\n"
        "DIR/frame_0001.exr + .png ..., forces.png, coefficients.png, frames.csv, sheet.png\n"
        "and, once every frame is finished and ffmpeg is on PATH, trace.mp4. Finished frames\n"
        "are skipped, so a killed run resumes and machines can render disjoint --frames\n"
        "ranges into one folder (on Slurm: blanch farm submit, docs/farm.md).";
    return run_sequence_command<TraceArgs>(
        "trace", help, args, [](const Job& job, const TraceRenderOptions& t, std::ostream& log) {
            TraceRenderResult r = render_trace(job, t, log);
            std::string summary = sequence_summary(t.dir, int(r.frames.size()), r.sequence);
            for (const std::string& n : r.notes) summary += "  note: " + n + "\n";
            return summary;
        });
}

}  // namespace blanch::cli
