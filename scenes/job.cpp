// Job file parsing (docs/job-format.md).
#include "scenes/job.h"

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/input_guard.h"
#include "scenes/contact_json.h"
#include "scenes/light_registry.h"

namespace blanch {

constexpr float kMaxCoordinateM = 1e6f;
constexpr double kMaxJobForceN = 1000;

static CameraParams parse_camera(const Params& p) {
    CameraParams c;
    // Positions within a million metres of the origin, so that differences and their lengths
    // stay finite in float (a camera at 1e20 m would pass a length check as inf).
    c.from = p.get_vec3("from", c.from, kMaxCoordinateM);
    c.at = p.get_vec3("at", c.at, kMaxCoordinateM);
    c.up = p.get_vec3("up", c.up, kMaxCoordinateM);
    c.fov_deg = p.get_float("fov_deg", c.fov_deg, 0.01f, 179.0f);
    c.aperture_radius_m = p.get_float("aperture_radius_m", 0.0f, 0.0f, 10.0f);
    c.focus_distance_m = p.get_float("focus_distance_m", 0.0f, 0.0f, 1e6f);
    if (!(length(c.at - c.from) > 0)) throw p.error("at", "must differ from 'from'");
    if (!(length(cross(normalize(c.at - c.from), c.up)) > 1e-6f * length(c.up)))
        throw p.error("up", "must not be parallel to the view direction");
    p.check_unused();
    return c;
}

Job parse_job(const std::string& text, const std::string& path, const std::string& base_dir) {
    auto src = std::make_shared<JsonSource>(JsonSource{path, text, base_dir});
    Job job;
    job.source = src;
    job.doc = std::make_shared<const nlohmann::json>(parse_json(*src));
    if (!job.doc->is_object()) throw InputError(path, 1, "a job file must be a JSON object");
    Params top(job.doc.get(), src, "");

    job.scene_path = top.get_path("scene", "");
    if (job.scene_path.empty()) throw top.error("scene", "missing: the glTF file to render");
    if (top.has("subdivision")) {
        Params s = top.child("subdivision");
        job.subdivision_scheme = s.get_string("scheme", "auto");
        if (job.subdivision_scheme != "auto" && job.subdivision_scheme != "loop" &&
            job.subdivision_scheme != "catmull-clark")
            throw s.error("scheme", "expected \"auto\", \"loop\" or \"catmull-clark\"");
        job.subdivision_level = s.get_int("level", 2, 0, 5);
        if (s.has("meshes")) {
            Params m = s.child("meshes");
            for (const std::string& name : m.keys())
                job.subdivision_mesh_levels[name] = m.get_int(name, 0, 0, 5);
            job.subdivision_meshes = m;
        }
        s.check_unused();
    }
    if (top.has("camera")) {
        Params c = top.child("camera");
        if (c.has("preset")) {
            std::string name = c.get_string("preset", "");
            job.camera_preset = camera_preset_from_name(name);
            if (!job.camera_preset)
                throw c.error("preset", "unknown camera preset '" + name + "' (expected " +
                                            enum_names(kCameraPresets, true) + ")");
            job.camera_preset_fov_deg = c.get_float("fov_deg", 30.0f, 0.01f, 179.0f);
            for (const char* k : {"from", "at", "up", "aperture_radius_m", "focus_distance_m"})
                if (c.has(k))
                    throw c.error(k,
                                  "a preset camera places itself; give either \"preset\" or "
                                  "from/at/up");
            c.check_unused();
        } else {
            job.camera = parse_camera(c);
        }
    }
    job.has_lights_key = top.has("lights");
    if (job.has_lights_key && top.raw("lights").is_string()) {
        const std::string preset = top.get_string("lights", "");
        if (preset != "studio")
            throw top.error("lights", "unknown light preset '" + preset +
                                          "' (expected \"studio\" or an array of lights)");
        job.studio_lights = true;
    } else {
        for (const Params& lp : top.array("lights")) job.lights.push_back(create_light(lp));
    }
    if (top.has("environment")) job.lights.push_back(create_environment(top.child("environment")));
    if (top.has("materials")) job.materials = top.child("materials");
    if (top.has("object")) {
        Params o = top.child("object");
        if (o.has("material")) job.object_material = o.child("material");
        o.check_unused();
    }
    if (top.has("render")) {
        Params r = top.child("render");
        job.render.width = r.get_int("width", 512, 1, 16384);
        job.render.height = r.get_int("height", 512, 1, 16384);
        job.render.spp = r.get_int("spp", 64, 1, 1 << 20);
        job.render.seed = uint32_t(r.get_int("seed", 0, 0));
        job.render.max_depth = r.get_int("max_depth", 8, 1, 1024);
        job.render.noise_threshold = r.get_float("noise_threshold", 0.0f, 0.0f, 1.0f);
        job.render.min_spp = r.get_int("min_spp", 16, 1, 1 << 20);
        job.render.denoise = r.get_bool("denoise", false);
        job.render.integrator.spectral = r.get_bool("spectral", false);
        if (r.has("noise_metric")) {
            std::string m = r.get_string("noise_metric", "image");
            auto metric = enum_value(kNoiseMetrics, m);
            if (!metric)
                throw r.error("noise_metric", "expected " + enum_names(kNoiseMetrics, true) +
                                                  ", got \"" + m + "\"");
            job.render.noise_metric = *metric;
        }
        r.check_unused();
    }
    if (top.has("integrator")) {
        bool spectral = job.render.integrator.spectral;
        job.render.integrator = parse_integrator_settings(top.child("integrator"));
        job.render.integrator.spectral = spectral;
    }
    if (top.has("forces")) {
        Params f = top.child("forces");
        for (const std::string& name : f.keys()) {
            int i = finger_index(name);
            if (i < 0) throw f.error(name, "unknown finger (expected " + finger_name_list() + ")");
            if (f.raw(name).is_object()) {
                job.contacts[size_t(i)] = parse_contact_json(
                    f.raw(name), name, kMaxJobForceN,
                    [&](const std::string& what) { return f.error(name, what); });
                job.forces_n[size_t(i)] = job.contacts[size_t(i)].force_n;
            } else {
                job.forces_n[size_t(i)] = f.get_float(name, 0.0f, 0.0f, float(kMaxJobForceN));
            }
            job.contacts[size_t(i)].force_n = job.forces_n[size_t(i)];
            job.contacts[size_t(i)].fields |= kContactForce;
        }
        f.check_unused();
    }
    // Unlike the job's inputs, the output is where the user runs blanch: relative to the
    // working directory, so a job shipped in a read-only data folder renders into the cwd.
    job.output = top.get_string("output", "");
    top.check_unused();
    return job;
}

static Job load_job_file(const std::string& path) {
    std::string text = read_text_file(path);
    std::string base = std::filesystem::path(path).parent_path().string();
    return parse_job(text, path, base);
}

void use_studio_lights(Job& job) {
    std::vector<std::shared_ptr<const Light>> kept;
    for (const auto& l : job.lights)
        if (l->is_infinite()) kept.push_back(l);
    job.lights = std::move(kept);
    job.has_lights_key = true;  // not the glTF file's lights either
    job.studio_lights = true;
}

Job load_job(const std::string& path) {
    return reading_input(path, [&] { return load_job_file(path); });
}

Job default_job(const std::string& data_dir) {
    return load_job((std::filesystem::path(data_dir) / "jobs" / "default.json").string());
}

}  // namespace blanch

namespace blanch {

void apply_force_override(Job& job, const std::string& spec) {
    auto eq = spec.find('=');
    std::string name = spec.substr(0, eq);
    int i = finger_index(name);
    if (eq == std::string::npos || i < 0)
        throw UsageError(
            "--force: expected FINGER=NEWTONS with FINGER one of thumb, index, middle, ring, "
            "pinky; got '" +
            spec + "'");
    std::string value = spec.substr(eq + 1);
    auto f = parse_force_n(value);
    if (!f)
        throw UsageError("--force " + name + ": expected a finite force >= 0 newtons, got '" +
                         value + "'");
    set_finger_force(job, size_t(i), *f);
}

void set_finger_force(Job& job, size_t finger, double force_n) {
    job.forces_n[finger] = force_n;
    job.contacts[finger] = ContactState{};
    job.contacts[finger].force_n = force_n;
    job.contacts[finger].fields = kContactForce;
}

}  // namespace blanch
