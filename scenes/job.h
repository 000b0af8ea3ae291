// A render job: what to render and how, parsed from a JSON job file (docs/job-format.md).
// Every key has a default; an unknown key is an error naming the file, line and key.
// Relative input paths resolve against the job file's folder; the output against the working
// directory.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/enum_names.h"
#include "core/light.h"
#include "domain/contact_state.h"
#include "scenes/camera_preset.h"
#include "scenes/fingers.h"
#include "scenes/integrator_settings.h"
#include "scenes/params.h"
#include "scenes/skin_resources.h"

namespace blanch {

/// What adaptive sampling equalises (renders/render_image.h). Image: the image's RMS error
/// relative to its mean brightness, with each pixel's samples in proportion to its noise
/// (Neyman allocation: the least error for the samples taken). Pixel: each pixel's own relative
/// error, as Cycles does (dark regions as clean as bright ones, at more samples).
enum class NoiseMetric { Image, Pixel };
inline constexpr EnumName<NoiseMetric> kNoiseMetrics[] = {{"image", NoiseMetric::Image},
                                                          {"pixel", NoiseMetric::Pixel}};

struct RenderSettings {
    int width = 512, height = 512;
    int spp = 64;
    uint32_t seed = 0;
    int max_depth = 8;
    float noise_threshold = 0;  // adaptive sampling's relative error target; 0: every pixel spp
    NoiseMetric noise_metric = NoiseMetric::Image;  // what the threshold measures
    int min_spp = 16;  // samples every pixel takes before adaptive sampling may stop it
    // Denoise the beauty (core/film_denoise.h): the film keeps the even and odd half buffers
    // as layers, R G B become the denoised beauty and noisy.R/G/B the raw one.
    bool denoise = false;
    IntegratorSettings integrator;  // the job's "integrator" block, and "spectral" from "render"
};

struct Job {
    std::shared_ptr<const JsonSource> source;   // the job file (for errors and relative paths)
    std::shared_ptr<const nlohmann::json> doc;  // parsed document; Params below point into it
    std::string scene_path;
    std::string subdivision_scheme = "auto";  // "auto" | "loop" | "catmull-clark"
    int subdivision_level = 2;                // of the skinned meshes (the hand)
    // "subdivision": {"meshes": {name: level}}: per glTF mesh or node name, a level in place of
    // the default (subdivision_level when skinned, 0 otherwise); checked against the asset's
    // names when the scene is built (geometry/render_mesh.h).
    std::map<std::string, int> subdivision_mesh_levels;
    std::optional<Params> subdivision_meshes;  // the block itself, for errors at its keys
    std::optional<CameraParams> camera;        // none: the glTF camera, else auto framing
    // "camera": {"preset": "grasp-nails" | "grasp-side", "fov_deg": 30} (scenes/camera_preset.h):
    // framed on the fingertips when the scene is built; `camera` is then none.
    std::optional<CameraPreset> camera_preset;
    float camera_preset_fov_deg = 30.0f;
    std::vector<std::shared_ptr<const Light>> lights;  // includes the environment, if any
    bool has_lights_key = false;  // "lights" given; else the glTF file's punctual lights are used
    // "lights": "studio": key, fill and rim lights and a sweep backdrop placed about the camera
    // at scene build (scenes/studio_preset.h), in place of a list of lights.
    bool studio_lights = false;
    std::optional<Params> materials;  // material name -> params; created with the scene
    // "object": {"material": {...}}: the surface of the held object a trace carries (any
    // material of the registry; default kDefaultObjectMaterial, a blue matte plastic).
    std::optional<Params> object_material;
    RenderSettings render;
    std::string output;       // "output": image path relative to the working directory; "": derived
                              // from the job file's name by the CLI (job.json -> job.exr)
    FingerForces forces_n{};  // "forces": newtons per finger (skin material)
    // Per finger the contact state from "forces" (a number, or the contact form
    // {"force_n", "cop_mm", "spread_mm", "dip_deg"}, scenes/contact_json.h); force_n always
    // equals forces_n.
    FingerContacts contacts{};
    // Per skin model folder (as the material's "model" resolves), coefficients to use instead
    // of the model's at the contact state: a trace's filtered PCA coordinates for one frame.
    // Empty for a job file (never parsed; renders/trace_render.h fills it per frame).
    std::map<std::string, FingerCoefficients> skin_coefficients;
    std::string skin_mode_override;  // --mode from the command line, or empty
    std::shared_ptr<SkinResources> skin_resources = std::make_shared<SkinResources>();
};

/// Parses "finger=newtons" (the --force option), shorthand for the contact form
/// {"force_n": newtons}: the finger's contact state becomes that force alone. Throws UsageError.
void apply_force_override(Job& job, const std::string& spec);
/// The contact state of `finger` (0 thumb .. 4 pinky) becomes `force_n` newtons alone, as
/// {"force_n": force_n} in the job would make it. The caller checks the force is finite, >= 0.
void set_finger_force(Job& job, size_t finger, double force_n);

/// Switches a job to the studio preset: its lights go (the environment stays), and the preset's
/// key, fill, rim and backdrop come at scene build.
void use_studio_lights(Job& job);

/// Parses a job file. Throws InputError (file, line, key) for bad input.
Job load_job(const std::string& path);
/// Parses job text as if it were the file `path` (base_dir for relative paths).
Job parse_job(const std::string& text, const std::string& path, const std::string& base_dir);
/// The built-in default job (the vendored right hand, 3/4 view of the back of the hand,
/// skin-shaded, index and middle pressed at 8 N): the file jobs/default.json of a data folder
/// (scenes/ in the source tree, share/blanch installed).
Job default_job(const std::string& data_dir);

}  // namespace blanch
