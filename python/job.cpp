// blanch.Job and blanch.load_job: a render job (scenes/job.h, docs/job-format.md) parsed and
// checked as `blanch render` does, from a file, a dict (the same JSON) or the built-in default.
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "python/bindings.h"
#include "scenes/data_dir.h"
#include "scenes/fingers.h"

namespace fs = std::filesystem;

namespace blanch::python {

std::string path_from(const py::handle& p) {
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
    py::object os = py::module_::import("os");
    py::object s = os.attr("fspath")(p);
    if (!py::isinstance<py::str>(s)) throw py::type_error("expected a str path");
    return s.cast<std::string>();
}

// The CLI's overrides (cli/render_setup.h's --spp, --res, --seed, --mode, --force), checked
// with the same limits, from keyword arguments.
void apply_overrides(Job& job, const py::object& spp, const py::object& resolution,
                     const py::object& seed, const py::object& mode, const py::object& forces) {
    if (!spp.is_none()) {
        const long n = spp.cast<long>();
        if (n < 1 || n > std::numeric_limits<int>::max())
            throw UsageError("spp must be >= 1, got " + std::to_string(n));
        job.render.spp = int(n);
    }
    if (!resolution.is_none()) {
        const auto wh = resolution.cast<std::pair<long, long>>();
        if (wh.first < 1 || wh.second < 1 || wh.first > 16384 || wh.second > 16384)
            throw UsageError("resolution: expected (width, height) with 1..16384, got (" +
                             std::to_string(wh.first) + ", " + std::to_string(wh.second) + ")");
        job.render.width = int(wh.first);
        job.render.height = int(wh.second);
    }
    if (!seed.is_none()) {
        const long long s = seed.cast<long long>();
        if (s < 0 || s > std::numeric_limits<uint32_t>::max())
            throw UsageError("seed must be in 0..4294967295, got " + std::to_string(s));
        job.render.seed = uint32_t(s);
    }
    if (!mode.is_none()) {
        const std::string m = mode.cast<std::string>();
        if (m != "naive" && m != "shader" && m != "subsurface")
            throw UsageError("mode: expected naive, shader or subsurface, got '" + m + "'");
        job.skin_mode_override = m;
    }
    if (!forces.is_none()) {
        for (const auto& [key, value] : forces.cast<py::dict>()) {
            const std::string name = py::str(key);
            const int f = finger_index(name);
            if (f < 0)
                throw UsageError(
                    "forces: expected finger names thumb, index, middle, ring, "
                    "pinky; got '" +
                    name + "'");
            const double n = value.cast<double>();
            if (!std::isfinite(n) || n < 0)
                throw UsageError("forces['" + name + "']: expected a finite force >= 0 newtons");
            set_finger_force(job, size_t(f), n);
        }
    }
}

Job job_from(const py::object& job, const py::object& base_dir) {
    if (job.is_none()) return default_job(module_data_dir());
    if (py::isinstance<Job>(job)) return job.cast<Job>();
    if (py::isinstance<py::dict>(job)) {
        // Indented, so that an error's line points at one key of the dict.
        py::object json = py::module_::import("json");
        std::string text = json.attr("dumps")(job, py::arg("indent") = 1).cast<std::string>();
        std::string base = base_dir.is_none() ? fs::current_path().string() : path_from(base_dir);
        return parse_job(text, "<dict>", base);
    }
    if (py::isinstance<py::str>(job) || py::hasattr(job, "__fspath__")) {
        const std::string path = path_from(job);
        std::error_code ec;
        if (!fs::exists(path, ec)) throw InputError(path, "no such job file");
        return load_job(path);
    }
    throw py::type_error("a job is a blanch.Job, a path, a dict or None, not " +
                         std::string(py::str(py::type::of(job).attr("__name__"))));
}

void bind_job(py::module_& m) {
    py::class_<Job>(m, "Job",
                    "A render job (docs/job-format.md): scene, camera, lights, materials, "
                    "forces and render settings.\nMade by blanch.load_job; blanch.render takes "
                    "it with per-call overrides.")
        .def_property_readonly(
            "path", [](const Job& j) { return j.source ? j.source->path : std::string(); },
            "the job file ('<dict>' for a dict)")
        .def_property_readonly(
            "resolution",
            [](const Job& j) { return py::make_tuple(j.render.width, j.render.height); },
            "(width, height) in pixels")
        .def_property_readonly(
            "spp", [](const Job& j) { return j.render.spp; }, "samples per pixel")
        .def_property_readonly(
            "seed", [](const Job& j) { return j.render.seed; }, "random seed")
        .def_property_readonly(
            "denoise", [](const Job& j) { return j.render.denoise; },
            "whether renders of the job are denoised (render.denoise)")
        .def_property_readonly(
            "output", [](const Job& j) { return j.output; },
            "the job's \"output\" (empty if it names none)")
        .def_property_readonly(
            "forces",
            [](const Job& j) {
                py::dict d;
                for (size_t f = 0; f < kFingers; ++f) d[kFingerNames[f]] = j.forces_n[f];
                return d;
            },
            "newtons per finger: {'thumb': 0.0, 'index': 8.0, ...}")
        .def("__repr__", [](const Job& j) {
            return "<blanch.Job " + (j.source ? j.source->path : std::string("?")) + " " +
                   std::to_string(j.render.width) + "x" + std::to_string(j.render.height) + ", " +
                   std::to_string(j.render.spp) + " spp>";
        });
    m.def("load_job", &job_from, py::arg("job") = py::none(), py::arg("base_dir") = py::none(),
          "load_job(job=None, base_dir=None) -> Job\n\n"
          "Loads and checks a job as `blanch render` does: `job` is a path to a job file\n"
          "(JSON, docs/job-format.md), a dict holding the same JSON (its relative paths\n"
          "resolve against `base_dir`, default the working directory), or None for the\n"
          "built-in default hand job (the data folder's jobs/default.json).\n"
          "Raises blanch.InputError (file, line, message) for bad input.");
    m.def("data_dir", &module_data_dir,
          "data_dir() -> str\n\n"
          "blanch's data folder (the hand, the default model, sample jobs, traces and\n"
          "scenarios): $BLANCH_DATA if set, else build/share/blanch in the build tree or\n"
          "PREFIX/share/blanch installed, as the blanch binary finds it.");
}

}  // namespace blanch::python
