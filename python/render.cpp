// blanch.render and blanch.RenderResult: a job rendered as `blanch render` renders it
// (scenes/scene.h's build_scene, renders/render_image.h), the film handed to numpy without a
// copy, written by the CLI's output rules (renders/render_output.h). The render runs without
// the GIL on a worker thread (python/interruptible.h); Ctrl-C or a progress callable that
// raises stops it at once through RenderOptions::abort (the film is discarded: it raises).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/image.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "python/interruptible.h"
#include "renders/render_image.h"
#include "renders/render_output.h"
#include "scenes/fingers.h"
#include "scenes/scene.h"

namespace blanch::python {

namespace {

// The film's channel named `name` (renders/render_image.h's channel list).
bool has_channel(const Image& film, const std::string& name) {
    for (const std::string& c : film.channel_names)
        if (c == name) return true;
    return false;
}

int film_channel(const Image& film, const std::string& name) {
    for (size_t c = 0; c < film.channel_names.size(); ++c)
        if (film.channel_names[c] == name) return int(c);
    throw std::runtime_error("the film has no channel " + name);
}

py::dict stats_dict(const RenderStats& s) {
    py::dict d;
    d["seconds"] = s.seconds;
    d["cpu_seconds"] = s.cpu_seconds;
    d["samples"] = s.samples;
    d["rays"] = s.rays;
    d["invalid_samples"] = s.invalid_samples;
    d["refused_rays"] = s.refused_rays;
    d["threads"] = s.threads;
    d["rounds"] = s.rounds;
    d["stopped_early"] = s.stopped_early;
    d["mean_spp"] = s.mean_spp();
    d["denoise_seconds"] = s.denoise_seconds;
    return d;
}

OutputSettings output_settings(const py::object& bit_depth, double exposure_ev) {
    OutputSettings o;
    o.bit_depth = bit_depth.is_none() ? 0 : bit_depth.cast<int>();
    o.exposure_ev = exposure_ev;
    return o;
}

}  // namespace

RenderResult render_job(Job job, int threads, const py::object& progress, bool quiet) {
    if (threads < 0) throw UsageError("threads must be >= 0");
    std::atomic<bool> cancel{false};
    RenderOptions ro;
    ro.threads = threads;
    ro.quiet = quiet;
    ro.abort = &cancel;
    const uint64_t total =
        uint64_t(job.render.width) * uint64_t(job.render.height) * uint64_t(job.render.spp);
    std::atomic<uint64_t> done{0};
    ro.samples_done = &done;
    std::function<RenderResult()> work = [&] {
        GltfAsset asset = load_scene_asset(job);
        Scene scene = build_scene(job, asset);
        return render_image(scene, job.render, ro);
    };
    RenderResult r = run_interruptible(work, cancel, progress, [&] {
        return ProgressCount{done.load(), total};
    });
    return r;
}

void bind_render(py::module_& m) {
    py::class_<RenderResult>(m, "RenderResult",
                             "A rendered film: the beauty and its AOVs as numpy views (no copy; "
                             "each array keeps the result alive).")
        .def_property_readonly(
            "beauty",
            [](py::object self) {
                Image& f = self.cast<RenderResult&>().film;
                return image_view(self, f, 0, 3);
            },
            "(H, W, 3) float32, linear RGB radiance (a strided view of the film)")
        .def_property_readonly(
            "aovs",
            [](py::object self) {
                Image& f = self.cast<RenderResult&>().film;
                py::dict d;
                d["alpha"] = image_view(self, f, film_channel(f, "A"), 1);
                d["albedo"] = image_view(self, f, film_channel(f, "albedo.R"), 3);
                d["normal"] = image_view(self, f, film_channel(f, "N.X"), 3);
                d["depth"] = image_view(self, f, film_channel(f, "Z"), 1);
                d["shader"] = image_view(self, f, film_channel(f, "shader.R"), 3);
                d["dq"] = image_view(self, f, film_channel(f, "dq"), 1);
                d["finger"] = image_view(self, f, film_channel(f, "finger"), 1);
                d["id"] = image_view(self, f, film_channel(f, "id"), 1);
                d["samples"] = image_view(self, f, film_channel(f, "samples"), 1);
                if (has_channel(f, "noisy.R"))
                    d["noisy"] = image_view(self, f, film_channel(f, "noisy.R"), 3);
                return d;
            },
            "dict of float32 views: alpha, depth (metres; 0 where nothing was hit), dq\n"
            "(hemoglobin quantity change), finger (stia finger index, -1 off the fingertips),\n"
            "id (0 background, 1 hand, 2 held object), samples (H, W); albedo, normal,\n"
            "shader (the skin's Figure 10 albedo) (H, W, 3); denoised renders also noisy,\n"
            "the raw beauty (H, W, 3)")
        .def_property_readonly(
            "film",
            [](py::object self) {
                Image& f = self.cast<RenderResult&>().film;
                return image_view(self, f);
            },
            "(H, W, C) float32: every channel of the film, in `channels` order (a view)")
        .def_property_readonly(
            "channels", [](const RenderResult& r) { return r.film.channel_names; },
            "the film's channel names, as the EXR holds them")
        .def_property_readonly(
            "stats", [](const RenderResult& r) { return stats_dict(r.stats); },
            "seconds, cpu_seconds, samples, rays, threads, mean_spp, ... of the render")
        .def(
            "write",
            [](const RenderResult& r, const py::object& path, const py::object& bit_depth,
               double exposure) {
                const std::string p = path_from(path);
                OutputSettings o = output_settings(bit_depth, exposure);
                check_output(p, o);
                return write_render_output(p, r.film, o);
            },
            py::arg("path"), py::arg("bit_depth") = py::none(), py::arg("exposure") = 0.0,
            "write(path, bit_depth=None, exposure=0.0) -> list of files written\n\n"
            "As `blanch render -o`: the extension picks the format: .exr writes every layer\n"
            "(beauty R,G,B,A plus albedo, N, Z and the skin's) as float with an sRGB .png\n"
            "preview beside it; .png and .tif (bit_depth 8 or 16) and .jpg the beauty\n"
            "display-referred (sRGB); .hdr Radiance float. `exposure` scales the previews and\n"
            "display-referred outputs by 2**exposure. Written atomically.");
    m.def(
        "render",
        [](const py::object& job, const py::object& spp, const py::object& resolution,
           const py::object& seed, const py::object& mode, const py::object& forces,
           const py::object& denoise, int threads, const py::object& progress, bool quiet) {
            Job j = job_from(job);
            apply_overrides(j, spp, resolution, seed, mode, forces);
            if (!denoise.is_none()) {
                if (!py::isinstance<py::bool_>(denoise))
                    throw py::type_error("denoise: expected True, False or None");
                j.render.denoise = denoise.cast<bool>();
            }
            return render_job(std::move(j), threads, progress, quiet);
        },
        py::arg("job") = py::none(), py::kw_only(), py::arg("spp") = py::none(),
        py::arg("resolution") = py::none(), py::arg("seed") = py::none(),
        py::arg("mode") = py::none(), py::arg("forces") = py::none(),
        py::arg("denoise") = py::none(), py::arg("threads") = 0, py::arg("progress") = py::none(),
        py::arg("quiet") = true,
        "render(job=None, *, spp=None, resolution=None, seed=None, mode=None, forces=None,\n"
        "       denoise=None, threads=0, progress=None, quiet=True) -> RenderResult\n\n"
        "Renders a job (a Job, a path, a dict or None for the built-in default) with the\n"
        "path tracer, as `blanch render` does: the same pixels, bit for bit, for the same\n"
        "job and seed. Overrides: spp (samples per pixel), resolution=(width, height), seed,\n"
        "mode ('naive', 'shader' or 'subsurface' for every skin material),\n"
        "forces={'index': 8.0, ...} in newtons; threads=0 uses all cores.\n"
        "denoise: True denoises the beauty as `blanch render --denoise` (NFOR; the raw\n"
        "beauty stays as aovs['noisy'], the half buffers as even.*/odd.* channels), False\n"
        "renders raw, None (the default) follows the job's render.denoise.\n"
        "progress: callable(done, total) in samples, called with the GIL at most 10 times a\n"
        "second; if it raises, the render stops and the exception propagates. Ctrl-C\n"
        "(KeyboardInterrupt) stops the render at the tiles in flight. quiet=False draws\n"
        "the CLI's progress bar on stderr. The GIL is released while rendering.");
    m.def(
        "read_image",
        [](const py::object& path, bool linear, bool with_channels) -> py::object {
            Image img = read_image(path_from(path), linear);
            py::array_t<float> a = image_copy(img);
            if (!with_channels) return std::move(a);
            return py::make_tuple(a, img.channel_names);
        },
        py::arg("path"), py::arg("linear") = false, py::arg("with_channels") = false,
        "read_image(path, linear=False, with_channels=False) -> ndarray | (ndarray, names)\n\n"
        "Reads any image OpenImageIO reads as an (H, W, C) float32 array: integer files\n"
        "as their stored values over the type's maximum (8-bit 255 -> 1.0), decoded from\n"
        "sRGB to linear if `linear`; float files (EXR, HDR) as they are. with_channels:\n"
        "also the channel names, in the array's order.");
}

}  // namespace blanch::python
