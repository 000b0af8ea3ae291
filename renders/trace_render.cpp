// Trace-driven image sequences: trace -> filter -> frames -> renders, plots; see trace_render.h.
#include "renders/trace_render.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/plot.h"
#include "scenes/finger_palette.h"
#include "scenes/scene.h"
#include "scenes/skin_resources.h"
#include "scenes/viscosity_filter.h"

namespace blanch {

namespace fs = std::filesystem;

namespace {

Rgb lighter(Rgb c) {
    return c * 0.4f + Rgb(0.6f);
}

/// Fingers with a non-zero force somewhere in the trace (all five if none).
std::vector<size_t> pressed_fingers(const ForceTrace& trace) {
    std::vector<size_t> out;
    for (size_t f = 0; f < 5; ++f)
        for (const TraceRecord& r : trace.records)
            if (r.forces_n[f] > 0) {
                out.push_back(f);
                break;
            }
    if (out.empty()) out = {0, 1, 2, 3, 4};
    return out;
}

std::string caption(const TraceFrame& f, const std::vector<size_t>& fingers) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2fs", f.time_s);
    std::string s = buf;
    for (size_t i : fingers) {
        std::snprintf(buf, sizeof buf, " %c%.1f", char(std::toupper(kFingerNames[i][0])),
                      f.forces_n[i]);
        s += buf;
    }
    return s;
}

std::string frames_csv(const std::vector<TraceFrame>& frames) {
    std::ostringstream s;
    s << "frame,time_s";
    for (const char* f : kFingerNames) s << "," << f;
    s << "\n";
    s.precision(9);
    for (const TraceFrame& f : frames) {
        s << f.number << "," << f.time_s;
        for (double v : f.forces_n) s << "," << v;
        s << "\n";
    }
    return s.str();
}

}  // namespace

PlotSpec trace_force_plot(const ForceTrace& trace, const std::vector<FingerForces>& filtered,
                          const std::vector<TraceFrame>& frames, const std::vector<size_t>& fingers,
                          bool filter) {
    PlotSpec p;
    p.title = filter ? "Force per finger: raw and viscosity-filtered (tau 0.195 s)"
                     : "Force per finger (filter off: raw)";
    p.x_label = "time (s); dashed: rendered frames";
    p.y_label = "force (N)";
    p.y_min = 0;
    p.width = 1000;
    for (size_t f : fingers) {
        PlotSeries raw{std::string(kFingerNames[f]) + " raw", {}, {}, lighter(finger_colour(f))};
        PlotSeries filt{
            std::string(kFingerNames[f]) + (filter ? " filtered" : ""), {}, {}, finger_colour(f)};
        for (size_t i = 0; i < trace.records.size(); ++i) {
            raw.x.push_back(trace.records[i].time_s);
            raw.y.push_back(trace.records[i].forces_n[f]);
            filt.x.push_back(trace.records[i].time_s);
            filt.y.push_back(filtered[i][f]);
        }
        if (filter) p.series.push_back(std::move(raw));
        p.series.push_back(std::move(filt));
    }
    for (const TraceFrame& fr : frames) p.x_markers.push_back(fr.time_s);
    return p;
}

std::vector<PlotSpec> trace_coefficient_plot(const fitting::FingertipModel& model,
                                             const std::vector<TraceFrame>& frames,
                                             const std::vector<size_t>& fingers) {
    std::vector<PlotSpec> panels;
    for (int k = 0; k < model.components; ++k) {
        PlotSpec p;
        p.title = "y" + std::to_string(k) + " (eigen-texture coefficient) per frame";
        p.x_label = "time (s)";
        p.y_label = "y" + std::to_string(k);
        p.width = 1000;
        p.height = 300;
        for (size_t f : fingers) {
            PlotSeries s{kFingerNames[f], {}, {}, finger_colour(f), PlotSeries::Style::LinePoints};
            for (const TraceFrame& fr : frames) {
                s.x.push_back(fr.time_s);
                s.y.push_back(model.coefficients(fr.contacts[f])[size_t(k)]);
            }
            p.series.push_back(std::move(s));
        }
        panels.push_back(std::move(p));
    }
    return panels;
}

std::optional<CameraParams> trace_camera(const Job& job, const GltfAsset& asset,
                                         const std::vector<TraceFrame>& frames,
                                         const ForceTrace& trace) {
    if (job.camera) return std::nullopt;
    std::optional<CameraPreset> preset = job.camera_preset;
    if (!preset && trace.object) preset = CameraPreset::GraspNails;
    if (!preset || frames.empty()) return std::nullopt;
    // At most 64 poses, evenly spread over the sequence (the bounds of a grasp change slowly).
    std::vector<Pose> poses;
    std::vector<HeldObject> objects;
    const size_t step = std::max<size_t>(1, frames.size() / 64);
    for (size_t i = 0; i < frames.size(); i += step) {
        poses.push_back(frames[i].pose);
        if (trace.object && frames[i].object_pose)
            objects.push_back({*trace.object, *frames[i].object_pose});
    }
    return grasp_camera(*preset, grasp_points(asset, poses, objects), job.render.width,
                        job.render.height, job.camera_preset_fov_deg);
}

std::optional<std::string> skin_model_dir(const Job& job) {
    if (!job.materials) return std::nullopt;
    for (const std::string& key : job.materials->keys()) {
        Params m = job.materials->child(key);
        if (m.get_string("type", "") == "skin") {
            std::string dir = m.get_path("model", "");
            if (!dir.empty()) return dir;
        }
    }
    return std::nullopt;
}

TraceRenderResult render_trace(const Job& job, const TraceRenderOptions& o, std::ostream& log) {
    TraceRenderResult result;
    if (!(o.fps > 0) || o.fps > 10000) throw UsageError("--fps must be in (0, 10000]");
    GltfAsset asset = load_scene_asset(job);
    result.trace = read_trace(o.log_path, joint_names(asset));
    const ForceTrace& trace = result.trace;
    std::vector<FingerForces> filtered = filter_forces(trace, o.filter);
    Pose rest;
    for (const std::string& j : trace_joint_names(trace)) rest[j] = joint_rest_rotation(asset, j);
    result.frames = sample_trace(trace, filtered, o.fps, rest, o.max_frames);
    std::vector<size_t> fingers = pressed_fingers(trace);

    std::vector<SequenceFrame> seq;
    for (const TraceFrame& f : result.frames) {
        SequenceFrame sf{f.number, f.forces_n, f.pose, std::nullopt, nullptr, caption(f, fingers)};
        if (trace.object && f.object_pose) sf.object = HeldObject{*trace.object, *f.object_pose};
        sf.contacts = f.contacts;
        seq.push_back(std::move(sf));
    }
    if (auto cam = trace_camera(job, asset, result.frames, trace)) {
        result.camera = cam;
        for (SequenceFrame& sf : seq) sf.camera = [c = *cam](const CameraParams&) { return c; };
    }
    SequenceOptions so;
    so.dir = o.dir;
    so.range = parse_frame_range(o.frames, int(seq.size()));
    so.dry_run = o.dry_run;
    so.fps = o.fps;
    so.video_name = "trace.mp4";
    so.render = o.render;
    if (o.dry_run) {
        log << trace.path << ": " << trace.records.size() << " records, "
            << trace.records.front().time_s << " to " << trace.records.back().time_s << " s; "
            << seq.size() << " frames at " << o.fps << " fps" << (o.filter ? "" : " (filter off)")
            << "\n";
        result.sequence = render_sequence(job, asset, seq, so, log);
        return result;
    }

    fs::create_directories(o.dir);
    write_plot((fs::path(o.dir) / "forces.png").string(),
               trace_force_plot(trace, filtered, result.frames, fingers, o.filter));
    if (auto model_dir = skin_model_dir(job)) {
        auto model = job.skin_resources->model(*model_dir);
        auto panels = trace_coefficient_plot(*model, result.frames, fingers);
        if (!panels.empty()) write_figure((fs::path(o.dir) / "coefficients.png").string(), panels);
    } else {
        result.notes.push_back("no coefficients.png: the job has no skin material");
    }
    write_text_file((fs::path(o.dir) / "frames.csv").string(), frames_csv(result.frames));

    result.sequence = render_sequence(job, asset, seq, so, log);
    if (!result.sequence.video_note.empty()) result.notes.push_back(result.sequence.video_note);
    return result;
}

}  // namespace blanch
