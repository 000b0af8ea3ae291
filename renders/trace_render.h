// `blanch trace`: an image sequence driven by a recorded force trace (issue 5; DESIGN.md
// "Contracts: force traces" and "Viscosity"). Reads the log (scenes/force_trace.h), filters
// the forces with the paper's viscosity as a time constant (scenes/viscosity_filter.h),
// resamples forces and poses at the frame rate (scenes/trace_sampling.h) and renders the
// frames with the resume and range rules of renders/frame_sequence.h. Beside the frames:
// forces.png (raw and filtered force per finger against time, the frames marked),
// coefficients.png (the skin model's y_k of each pressed finger against time), each with an
// SVG twin, in the finger palette (scenes/finger_palette.h), and frames.csv (frame, time,
// filtered force per finger). A trace that carries a held object (a simulated grasp's header
// record and object_pose) renders it with the job's "object" material, and without a job
// camera is framed by the grasp-nails preset (scenes/camera_preset.h).
#pragma once
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/plot.h"
#include "fitting/model.h"
#include "renders/frame_sequence.h"
#include "scenes/force_trace.h"
#include "scenes/job.h"
#include "scenes/trace_sampling.h"

namespace blanch {

struct TraceRenderOptions {
    std::string log_path;  // the trace (CSV or JSON Lines)
    std::string dir;       // output folder
    double fps = 30;
    std::string frames;  // "A-B", "A", or "" for all
    bool filter = true;  // false: raw forces (--no-filter)
    bool dry_run = false;
    long max_frames = kDefaultMaxTraceFrames;  // --max-frames
    RenderOptions render;
};

struct TraceRenderResult {
    ForceTrace trace;
    std::vector<TraceFrame> frames;  // the whole sequence
    SequenceReport sequence;
    std::vector<std::string> notes;      // what was skipped and why (y plot, MP4)
    std::optional<CameraParams> camera;  // the grasp preset's camera, when one framed the run
};

/// The camera of a whole trace sequence when a grasp preset frames it: the job's
/// "camera": {"preset": ...}, or, when the job has no camera and the trace carries a held
/// object, "grasp-nails"; framed on the fingertips (and the object) of all frames, so it does
/// not move. None when the job's own camera (or the glTF's) applies.
std::optional<CameraParams> trace_camera(const Job& job, const GltfAsset& asset,
                                         const std::vector<TraceFrame>& frames,
                                         const ForceTrace& trace);

/// The model folder of the job's first skin material, if it has one.
std::optional<std::string> skin_model_dir(const Job& job);

/// forces.png: raw (lighter) and filtered force of each finger in `fingers` against time.
PlotSpec trace_force_plot(const ForceTrace& trace, const std::vector<FingerForces>& filtered,
                          const std::vector<TraceFrame>& frames, const std::vector<size_t>& fingers,
                          bool filter);

/// coefficients.png: one panel per component, y_k of each finger's contact state per frame.
std::vector<PlotSpec> trace_coefficient_plot(const fitting::FingertipModel& model,
                                             const std::vector<TraceFrame>& frames,
                                             const std::vector<size_t>& fingers);

/// Reads the trace (InputError with file and line for bad input), renders the frames of the
/// range that are not finished, writes the plots, frames.csv, sheet and MP4.
TraceRenderResult render_trace(const Job& job, const TraceRenderOptions& options,
                               std::ostream& log);

}  // namespace blanch
