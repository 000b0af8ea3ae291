// blanch.trace and blanch.compare: the render commands that write a folder (a frame sequence
// driven by a force trace, renders/trace_render.h; the three skin modes side by side,
// renders/compare.h), with blanch render's overrides, run without the GIL and cancelled by
// Ctrl-C at the tile in flight.
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/error.h"
#include "core/image.h"
#include "python/bindings.h"
#include "python/interruptible.h"
#include "renders/compare.h"
#include "renders/trace_render.h"
#include "scenes/camera_preset.h"

namespace fs = std::filesystem;

namespace blanch::python {

namespace {

py::object json_file(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return py::module_::import("json").attr("loads")(text.str());
}

py::object folder_arg(const py::object& dir, const std::string& command) {
    const std::string d = path_from(dir);
    for (const char* image : {".exr", ".png", ".tif", ".tiff", ".jpg", ".jpeg", ".hdr"})
        if (fs::path(d).extension() == image)
            throw UsageError(command + " writes a folder of files, not one image: out_dir " + d);
    return py::str(d);
}

}  // namespace

void bind_trace(py::module_& m) {
    m.def(
        "trace",
        [](const py::object& job, const py::object& log, const py::object& out_dir,
           const py::object& frames, double fps, bool filter, const py::object& camera_preset,
           const py::object& spp, const py::object& resolution, const py::object& seed,
           const py::object& mode, int threads, long max_frames, bool quiet) {
            TraceRenderOptions t;
            t.log_path = path_from(log);
            t.dir = folder_arg(out_dir, "trace").cast<std::string>();
            t.fps = fps;
            if (!frames.is_none()) {
                if (py::isinstance<py::tuple>(frames) || py::isinstance<py::list>(frames)) {
                    auto ab = frames.cast<std::pair<int, int>>();
                    t.frames = std::to_string(ab.first) + "-" + std::to_string(ab.second);
                } else {
                    t.frames = py::str(frames);
                }
            }
            t.filter = filter;
            if (threads < 0) throw UsageError("threads must be >= 0");
            if (max_frames < 1) throw UsageError("max_frames must be >= 1");
            t.max_frames = max_frames;
            t.render.threads = threads;
            t.render.quiet = quiet;
            Job j = job_from(job);
            apply_overrides(j, spp, resolution, seed, mode, py::none());
            if (!camera_preset.is_none()) {
                const std::string name = camera_preset.cast<std::string>();
                j.camera_preset = camera_preset_from_name(name);
                if (!j.camera_preset)
                    throw UsageError("camera_preset: expected grasp-nails or grasp-side, got '" +
                                     name + "'");
                j.camera.reset();
            }
            std::atomic<bool> cancel{false};
            t.render.abort = &cancel;
            std::function<TraceRenderResult()> work = [&] {
                std::ostream quiet_log(nullptr);
                return render_trace(j, t, quiet ? quiet_log : std::cerr);
            };
            TraceRenderResult r = run_interruptible(work, cancel, py::none());
            py::dict d;
            d["frames"] = int(r.frames.size());
            d["rendered"] = r.sequence.rendered;
            d["skipped"] = r.sequence.skipped;
            d["finished"] = r.sequence.finished;
            d["sheet"] = r.sequence.sheet_path;
            d["video"] = r.sequence.video_path;
            d["notes"] = r.notes;
            py::list times, forces;
            for (const TraceFrame& f : r.frames) {
                times.append(f.time_s);
                py::dict fd;
                for (size_t k = 0; k < kFingers; ++k) fd[kFingerNames[k]] = f.forces_n[k];
                forces.append(fd);
            }
            d["time_s"] = times;
            d["forces_n"] = forces;
            return d;
        },
        py::arg("job"), py::arg("log"), py::arg("out_dir"), py::kw_only(),
        py::arg("frames") = py::none(), py::arg("fps") = 30.0, py::arg("filter") = true,
        py::arg("camera_preset") = py::none(), py::arg("spp") = py::none(),
        py::arg("resolution") = py::none(), py::arg("seed") = py::none(),
        py::arg("mode") = py::none(), py::arg("threads") = 0,
        py::arg("max_frames") = long(kDefaultMaxTraceFrames), py::arg("quiet") = true,
        "trace(job, log, out_dir, *, frames=None, fps=30, filter=True, camera_preset=None,\n"
        "      spp=None, resolution=None, seed=None, mode=None, threads=0,\n"
        "      max_frames=100000, quiet=True) -> dict\n\n"
        "As `blanch trace`: renders an image sequence driven by a recorded force trace\n"
        "(docs/traces.md; CSV or JSON Lines, e.g. from blanch.simulate) into out_dir:\n"
        "frame_0001.exr + .png ..., forces.png, coefficients.png, frames.csv, sheet.png\n"
        "(and trace.mp4 with ffmpeg). The skin model's coefficients pass the viscosity\n"
        "filter unless filter=False. frames: (first, last) from 1, or 'A-B'; finished\n"
        "frames are skipped. camera_preset: 'grasp-nails' or 'grasp-side'. Returns the\n"
        "frame count, the frames rendered and skipped, the sheet and video paths, notes,\n"
        "and per frame its time and forces. quiet=False: the CLI's progress on stderr. Ctrl-C\n"
        "stops at the tiles in flight; frames finished on disk stay.");
    m.def(
        "compare",
        [](const py::object& job, const py::object& out_dir, const py::object& spp,
           const py::object& resolution, const py::object& seed, const py::object& forces,
           int threads, bool quiet) {
            const std::string dir = folder_arg(out_dir, "compare").cast<std::string>();
            Job j = job_from(job);
            apply_overrides(j, spp, resolution, seed, py::none(), forces);
            if (threads < 0) throw UsageError("threads must be >= 0");
            std::atomic<bool> cancel{false};
            RenderOptions ro;
            ro.threads = threads;
            ro.quiet = quiet;
            ro.label = "compare";
            ro.abort = &cancel;
            std::function<CompareResult()> work = [&] { return compare_modes(j, dir, ro); };
            CompareResult r = run_interruptible(work, cancel, py::none());
            py::object d = json_file(fs::path(dir) / "compare.json");
            const std::string warning = noise_warning(r.overall, j.render.spp);
            if (!warning.empty()) py::module_::import("warnings").attr("warn")(warning);
            return d;
        },
        py::arg("job") = py::none(), py::arg("out_dir") = "compare", py::kw_only(),
        py::arg("spp") = py::none(), py::arg("resolution") = py::none(),
        py::arg("seed") = py::none(), py::arg("forces") = py::none(), py::arg("threads") = 0,
        py::arg("quiet") = true,
        "compare(job=None, out_dir='compare', *, spp=None, resolution=None, seed=None,\n"
        "        forces=None, threads=0, quiet=True) -> dict\n\n"
        "As `blanch compare`: renders the naive, shader and subsurface skin modes of the job\n"
        "with the same seed into out_dir (the three images, error maps |a-b| x4,\n"
        "diff_A_B.exr, a contact sheet, compare.json) and returns compare.json: the RMSE of\n"
        "each pair over the skin pixels and the relative error RMSE(shader, subsurface) /\n"
        "RMSE(naive, subsurface), overall and per fingertip, the subsurface image's noise\n"
        "and, like oiiotool --diff, each pair's whole-beauty error and PSNR.");
}

}  // namespace blanch::python
