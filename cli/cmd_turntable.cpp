// `blanch turntable [JOB] -o DIR`: a camera orbit at fixed forces (renders/turntable.h).
#include "cli/commands.h"
#include "cli/sequence_args.h"

namespace blanch::cli {

int cmd_turntable(const Args& args) {
    const char* help =
        "Renders JOB (default: the built-in hand) from a camera orbiting a full circle about\n"
        "the job camera's up axis through its target, at the job's forces (--force to change\n"
        "them), under the studio preset's key, fill and rim lights with a sweep backdrop\n"
        "(--job-lights: the job's own lights instead). Writes DIR/frame_0001.exr + .png ...,\n"
        "sheet.png and, once every frame is finished and ffmpeg is on PATH, turntable.mp4.\n"
        "Finished frames are skipped, so a killed run resumes and machines can render\n"
        "disjoint --frames ranges (docs/traces.md; on Slurm: blanch farm submit-turntable,\n"
        "docs/farm.md).";
    return run_sequence_command<TurntableArgs>(
        "turntable", help, args, [](const Job& job, const TurntableOptions& t, std::ostream& log) {
            SequenceReport r = render_turntable(job, t, log);
            std::string summary = sequence_summary(t.dir, t.count, r);
            if (!r.video_note.empty()) summary += "  note: " + r.video_note + "\n";
            return summary;
        });
}

}  // namespace blanch::cli
